// Where a light casts no shadow at all: the inside of a scene that bounds a
// convex region from within (a bare convex room, or a floor on its own).
//
// Criterion: every vertex of the scene lies on or in front of the plane of
// every triangle (front: the side the vertex normals point to). Then, for a
// light strictly in front of every such plane, a segment from any vertex x
// to the light p has every point but x strictly in front of every plane:
// (1 - s) n.(x - o) + s n.(p - o) > 0 for s in (0, 1], since the first term
// is >= 0 and the second > 0. A triangle lies in its plane, so none can touch
// the segment, and the shadow ray is known to be clear without tracing it.
// The room need not be closed, and the test is exact up to a tenth of the
// ray offset (the rounding of float vertex coordinates); lights must keep a
// ray offset in front of every plane.
//
// Furniture, pillars or any other geometry inside fail the test at once:
// some vertex of the room lies behind one of their faces.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "scene.h"

namespace lightopt {

class ConvexInterior {
public:
    // The region, or nothing with why not in *reason.
    static std::optional<ConvexInterior> find(const Scene &scene, std::string *reason);

    size_t planeCount() const { return planes_.size(); }
    // True when a light at p casts no shadow on any vertex.
    bool holds(const glm::dvec3 &p) const;

private:
    struct Plane {
        glm::dvec3 normal;  // unit, towards the front
        double offset;      // normal . x on the plane
        double distance(const glm::dvec3 &p) const;
    };

    std::vector<Plane> planes_;
    double light_margin_ = 0.0;
};

}  // namespace lightopt
