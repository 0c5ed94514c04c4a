// The receivers' positions, normals and albedo as structure of arrays,
// padded to whole visibility words, for the direct light's lane loops
// (direct_lanes.h).
//
// Why: a vertex's kernel is a short chain of a division and a square root.
// Vertex by vertex (glm::vec3 after glm::vec3) each vertex's chain and its
// "facing the light?" branch waited for the one before, and that, not
// Embree, was most of an evaluation's time beyond its rays. With x, y and z
// apart the vertices of a packet are contiguous, and the compiler computes
// several of them at once in SIMD registers, without a branch.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "geometry.h"

namespace lightopt {

class VertexLanes {
public:
    // padded_count: a multiple of the lanes a loop reads at once; the padding
    // vertices sit at the origin with zero normals, so they face no light.
    VertexLanes(const Geometry &geometry, size_t padded_count);

    const float *position(int axis) const { return position_[size_t(axis)].data(); }
    const float *normal(int axis) const { return normal_[size_t(axis)].data(); }
    const float *albedo(int channel) const { return albedo_[size_t(channel)].data(); }

private:
    std::array<std::vector<float>, 3> position_, normal_, albedo_;
};

}  // namespace lightopt
