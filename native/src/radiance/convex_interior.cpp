#include "radiance/convex_interior.h"

#include <cmath>
#include <sstream>

#include <glm/geometric.hpp>

namespace lightopt {

namespace {

// A convex room is a handful of planes however finely its walls are meshed;
// past this many the scene is not one worth the O(planes * vertices) test.
constexpr size_t kMaxPlanes = 64;

}  // namespace

double ConvexInterior::Plane::distance(const glm::dvec3 &p) const {
    return glm::dot(normal, p) - offset;
}

bool ConvexInterior::holds(const glm::dvec3 &p) const {
    for (const Plane &plane : planes_)
        if (!(plane.distance(p) >= light_margin_)) return false;
    return true;
}

std::optional<ConvexInterior> ConvexInterior::find(const Scene &scene, std::string *reason) {
    const auto &x = scene.positions();
    const auto &n = scene.normals();
    const double tolerance = 0.1 * scene.rayOffset();
    auto refuse = [&](const auto &...parts) {
        std::ostringstream text;
        text.precision(3);
        (text << ... << parts);
        if (reason) *reason = text.str();
        return std::nullopt;
    };
    ConvexInterior region;
    region.light_margin_ = scene.rayOffset();
    size_t last_match = 0;
    for (size_t t = 0; t < scene.triangleCount(); ++t) {
        const glm::uvec3 &tri = scene.triangles()[t];
        const glm::dvec3 a = x[tri.x], b = x[tri.y], c = x[tri.z];
        glm::dvec3 face = glm::cross(b - a, c - a);
        const double length = glm::length(face);
        if (!(length > 0.0)) continue;  // no area: blocks nothing
        face /= length;
        if (glm::dot(face, glm::dvec3(n[tri.x] + n[tri.y] + n[tri.z])) < 0.0) face = -face;
        // A triangle within the tolerance of a known plane, facing the same
        // way, adds nothing (the walls of a meshed room are many triangles).
        auto lies_in = [&](const Plane &plane) {
            return glm::dot(plane.normal, face) > 0.0 && std::abs(plane.distance(a)) <= tolerance &&
                   std::abs(plane.distance(b)) <= tolerance && std::abs(plane.distance(c)) <= tolerance;
        };
        if (!region.planes_.empty() && lies_in(region.planes_[last_match])) continue;
        bool known = false;
        for (size_t p = 0; p < region.planes_.size() && !known; ++p)
            if (lies_in(region.planes_[p])) known = true, last_match = p;
        if (known) continue;
        if (region.planes_.size() == kMaxPlanes)
            return refuse("more than ", kMaxPlanes, " distinct triangle planes");
        const Plane plane{face, glm::dot(face, a)};
        for (size_t v = 0; v < scene.vertexCount(); ++v) {
            const double d = plane.distance(x[v]);
            if (d < -tolerance)
                return refuse("vertex ", v, " lies ", -d, " m behind the plane of triangle ", t);
        }
        last_match = region.planes_.size();
        region.planes_.push_back(plane);
    }
    if (region.planes_.empty()) return refuse("no triangle has an area");
    return region;
}

}  // namespace lightopt
