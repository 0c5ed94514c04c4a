#include "radiance/vertex_lanes.h"

namespace lightopt {

namespace {

void transpose(const std::vector<glm::vec3> &values, size_t padded_count, std::array<std::vector<float>, 3> &out) {
    for (int k = 0; k < 3; ++k) {
        std::vector<float> &axis = out[size_t(k)];
        axis.assign(padded_count, 0.0f);
        for (size_t v = 0; v < values.size(); ++v) axis[v] = values[v][k];
    }
}

}  // namespace

VertexLanes::VertexLanes(const Geometry &geometry, size_t padded_count) {
    transpose(geometry.positions(), padded_count, position_);
    transpose(geometry.normals(), padded_count, normal_);
    transpose(geometry.albedo(), padded_count, albedo_);
}

}  // namespace lightopt
