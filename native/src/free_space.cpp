#include "free_space.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/geometric.hpp>
#include <tbb/parallel_for.h>

#include "setting_units.h"

namespace lightopt {

namespace {

// The 26 directions from a cube's centre to its faces, edges and corners.
const std::array<glm::vec3, 26> &probeDirections() {
    static const std::array<glm::vec3, 26> directions = [] {
        std::array<glm::vec3, 26> out{};
        size_t n = 0;
        for (int x = -1; x <= 1; ++x)
            for (int y = -1; y <= 1; ++y)
                for (int z = -1; z <= 1; ++z)
                    if (x || y || z) out[n++] = glm::normalize(glm::vec3(float(x), float(y), float(z)));
        return out;
    }();
    return directions;
}

// The normal, then 8 directions 45 degrees from it and 8 at 80 degrees
// (grazing: what reaches a face through a narrow gap beside it).
std::vector<glm::dvec3> hemisphere(const glm::dvec3 &n) {
    const glm::dvec3 helper = std::abs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    const glm::dvec3 a = glm::normalize(glm::cross(n, helper)), b = glm::cross(n, a);
    std::vector<glm::dvec3> out{n};
    for (const double elevation : {M_PI / 4.0, 80.0 * M_PI / 180.0})
        for (int k = 0; k < 8; ++k) {
            const double azimuth = 2.0 * M_PI * k / 8.0;
            out.push_back(std::cos(elevation) * n +
                          std::sin(elevation) * (std::cos(azimuth) * a + std::sin(azimuth) * b));
        }
    return out;
}

// Nearer than this a light's light on a surface is a matter of float
// rounding (of the scene's size, or of the ray offset).
double leastClearance(const Scene &scene) {
    return std::max(1e-3 * scene.lengthScale(), 4.0 * scene.rayOffset());
}

// lights.clearance, but no more than the hang distance where lights hang off
// marked ceilings and walls: a luminaire hangs where the artist said.
double runClearance(const Scene &scene, const Settings &settings) {
    const Settings resolved = resolveUnits(scene, settings);
    const bool hanging = scene.mounting().surfaceCount() > 0;
    return std::max(leastClearance(scene), hanging ? std::min(resolved.light_clearance, resolved.mounting_hang)
                                                   : resolved.light_clearance);
}

}  // namespace

FreeSpace::FreeSpace(const Scene &scene) : scene_(scene), clearance_(leastClearance(scene)) {}

FreeSpace::FreeSpace(const Scene &scene, const Settings &settings)
    : scene_(scene), clearance_(runClearance(scene, settings)) {}

size_t UnlitTargets::count() const {
    return size_t(std::count_if(reason.begin(), reason.end(), [](Unlit r) { return r != Unlit::Lightable; }));
}

Bounds FreeSpace::enclosure() const {
    const Bounds &box = scene_.bounds();
    const double margin = kEnclosureMargin * scene_.lengthScale();
    Bounds out = box;
    for (int k = 0; k < 3; ++k) {
        const bool flat = box.max[k] - box.min[k] <= 1e-3 * scene_.lengthScale();
        const double reach = flat ? scene_.lengthScale() : margin;
        out.min[k] -= reach;
        out.max[k] += reach;
    }
    return out;
}

std::unique_ptr<Scene> withoutTargets(const Scene &scene, const UnlitTargets &unlit) {
    std::vector<float> weight = scene.weight();
    for (size_t v = 0; v < weight.size(); ++v)
        if (unlit.reason[v] != Unlit::Lightable) weight[v] = 0.0f;
    // The same geometry: its BVH and transport are not built again.
    auto out = std::make_unique<Scene>(scene.sharedGeometry(), &scene.target()[0].x, weight.data());
    out->setMounting(scene.mounting());
    return out;
}

std::unique_ptr<Scene> reachableGoal(const Scene &scene, const Settings &settings) {
    if (settings.keep_unlit_targets) return nullptr;
    const UnlitTargets unlit = FreeSpace(scene, settings).unlitTargets();
    return unlit.count() == 0 ? nullptr : withoutTargets(scene, unlit);
}

bool FreeSpace::insideEnclosure(const glm::dvec3 &p) const {
    const Bounds box = enclosure();
    for (int k = 0; k < 3; ++k)
        if (!(p[k] >= box.min[k] && p[k] <= box.max[k])) return false;
    return true;
}

double FreeSpace::leaveEnclosure(const glm::dvec3 &from, const glm::dvec3 &direction, double length) const {
    if (!insideEnclosure(from)) return length;
    const Bounds box = enclosure();
    double t = length;
    for (int k = 0; k < 3; ++k) {
        if (direction[k] > 0.0) t = std::min(t, (box.max[k] - from[k]) / direction[k]);
        if (direction[k] < 0.0) t = std::min(t, (box.min[k] - from[k]) / direction[k]);
    }
    return std::max(0.0, t);
}

FreeSpace::Ray FreeSpace::walk(const glm::dvec3 &p, const glm::vec3 &direction) const {
    constexpr int kMostCrossings = 32;
    const float far = std::numeric_limits<float>::infinity();
    int depth = 0;  // closed meshes entered along the ray and not yet left
    float t = 0.0f;
    for (int crossing = 0; crossing < kMostCrossings; ++crossing) {
        const Hit hit = scene_.rays().intersect(glm::vec3(p), direction, t, far);
        if (!hit.found) return crossing == 0 ? Ray::Escapes : Ray::Free;
        const float facing = glm::dot(scene_.rays().faceNormal(hit.triangle), direction);
        // A face without area (facing 0) is passed over.
        if (facing > 0.0f && depth-- == 0) return Ray::Solid;  // left a mesh it never entered
        if (facing < 0.0f) ++depth;
        t = std::nextafter(hit.distance, far);
    }
    return Ray::Free;
}

bool FreeSpace::contains(const glm::dvec3 &p) const {
    if (!insideEnclosure(p)) return false;
    int solid = 0, free = 0;
    for (const glm::vec3 &direction : probeDirections()) {
        const Ray ray = walk(p, direction);
        if (ray == Ray::Solid) ++solid;
        else if (ray == Ray::Free) ++free;
    }
    return solid <= free;
}

glm::dvec3 FreeSpace::stopAtSurface(const glm::dvec3 &from, const glm::dvec3 &to) const {
    const glm::dvec3 step = to - from;
    const double length = glm::length(step);
    if (!(length > 0.0) || !std::isfinite(length)) return to;
    const glm::dvec3 direction = step / length;
    const double inside = leaveEnclosure(from, direction, length);
    const Hit hit = scene_.rays().intersect(glm::vec3(from), glm::vec3(direction), 0.0f, float(length));
    if (!hit.found && inside >= length && clear(to)) return to;
    double stop = inside - scene_.rayOffset();
    if (hit.found && hit.distance <= inside) {
        // The clearance from the surface's plane, not along the step: a step
        // that grazes the floor stops as high above it as one straight down.
        const double facing = std::abs(glm::dot(glm::dvec3(scene_.rays().faceNormal(hit.triangle)), direction));
        const double margin = std::max(clearance_, scene_.rayOffset());
        stop = facing > 0.0 ? double(hit.distance) - margin / facing : 0.0;
    }
    return keepClear(from, from + direction * std::max(0.0, std::min(stop, length)));
}

glm::dvec3 FreeSpace::keepClear(const glm::dvec3 &from, const glm::dvec3 &to) const {
    // A step that passes beside a surface (a table leg) may end nearer it
    // than the clearance: the farthest clear point of the step, by halving.
    constexpr int kHalvings = 8;
    if (clear(to) || !clear(from)) return to;
    glm::dvec3 good = from, bad = to;
    for (int k = 0; k < kHalvings; ++k) {
        const glm::dvec3 middle = 0.5 * (good + bad);
        (clear(middle) ? good : bad) = middle;
    }
    return good;
}

bool FreeSpace::clear(const glm::dvec3 &p) const {
    // Each probe starts a little behind p: the ray tracer passes over the
    // back of a surface next to a ray's origin (ray_tracer.h), so probes
    // from a point on the floor or just under it would not see the floor,
    // and a light there would light the room through it. From behind, a
    // surface that near p is met like any other. The probe reaches the
    // clearance past p, less one ray offset: a point the clearance from a
    // plane is clear.
    const double behind = 2.0 * scene_.nearDistance();
    const float reach = float(behind + clearance_ - scene_.rayOffset());
    for (const glm::vec3 &direction : probeDirections()) {
        const glm::vec3 origin(p - behind * glm::dvec3(direction));
        if (scene_.rays().intersect(origin, direction, 0.0f, reach).found) return false;
    }
    return true;
}

bool FreeSpace::lights(const glm::dvec3 &p, uint32_t v) const {
    const glm::dvec3 n(scene_.normals()[v]);
    const glm::dvec3 origin = glm::dvec3(scene_.positions()[v]) + scene_.rayOffset() * n;
    const glm::dvec3 toward = p - origin;
    const double distance = glm::length(toward);
    if (!(glm::dot(n, toward) > 0.0) || !(distance > scene_.rayOffset())) return false;
    return !scene_.rays()
                .intersect(glm::vec3(origin), glm::vec3(toward / distance), 0.0f,
                           float(distance - scene_.rayOffset()))
                .found;
}

bool FreeSpace::lightsAnyTarget(const glm::dvec3 &p) const {
    for (size_t v = 0; v < scene_.vertexCount(); ++v)
        if (scene_.weight()[v] > 0.0f && lights(p, uint32_t(v))) return true;
    return false;
}

double FreeSpace::faceGap(uint32_t v) const {
    // From just behind the vertex, so that a surface flush with its face (a
    // sofa's bottom on the floor) is met at 0; the face itself, seen from
    // behind that near, is passed over by the ray tracer (ray_tracer.h).
    const glm::dvec3 n(scene_.normals()[v]);
    const double offset = scene_.rayOffset();
    const glm::dvec3 behind = glm::dvec3(scene_.positions()[v]) - offset * n;
    const Hit hit = scene_.rays().intersect(glm::vec3(behind), glm::vec3(n), 0.0f,
                                            float(scene_.lengthScale()));
    return hit.found ? std::max(0.0, double(hit.distance) - offset) : scene_.lengthScale();
}

Unlit FreeSpace::judgeVertex(uint32_t v, float &gap) const {
    const glm::dvec3 n(scene_.normals()[v]);
    if (n == glm::dvec3(0.0)) return Unlit::Lightable;  // nothing to judge by: keep it
    const glm::dvec3 origin = glm::dvec3(scene_.positions()[v]) + scene_.rayOffset() * n;
    const double reach = scene_.lengthScale();
    for (const glm::dvec3 &direction : hemisphere(n)) {
        const Hit hit = scene_.rays().intersect(glm::vec3(origin), glm::vec3(direction), 0.0f, float(reach));
        const double open = hit.found ? double(hit.distance) : reach;
        const glm::dvec3 light = origin + 0.5 * open * direction;
        if (0.5 * open >= clearance_ && contains(light) && clear(light)) return Unlit::Lightable;
    }
    gap = float(faceGap(v));
    return gap < 2.0 * clearance_ ? Unlit::TooClose : Unlit::Enclosed;
}

UnlitTargets FreeSpace::unlitTargets() const {
    const size_t n = scene_.vertexCount();
    UnlitTargets out{std::vector<Unlit>(n, Unlit::Lightable), std::vector<float>(n, 0.0f)};
    tbb::parallel_for(size_t(0), n, [&](size_t v) {
        if (!(scene_.weight()[v] > 0.0f)) return;
        float gap = 0.0f;
        out.reason[v] = judgeVertex(uint32_t(v), gap);
        if (out.reason[v] != Unlit::TooClose) gap = 0.0f;
        out.gap[v] = gap;
    });
    return out;
}

}  // namespace lightopt
