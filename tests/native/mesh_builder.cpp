#include "mesh_builder.h"

#include <glm/geometric.hpp>
#include <glm/vector_relational.hpp>

namespace lightopt::test {

MeshArrays Mesh::arrays() const {
    MeshArrays mesh;
    mesh.vertex_count = vertexCount();
    mesh.positions = positions.data();
    mesh.normals = normals.empty() ? nullptr : normals.data();
    mesh.albedo = albedo.data();
    mesh.target = target.data();
    mesh.weight = weight.data();
    mesh.triangle_count = triangles.size() / 3;
    mesh.triangles = triangles.data();
    return mesh;
}

void Mesh::addGrid(glm::vec3 corner, glm::vec3 u, glm::vec3 v, int nx, int ny, glm::vec3 rho,
                   glm::vec3 t, float w) {
    const uint32_t first = uint32_t(vertexCount());
    const glm::vec3 n = glm::normalize(glm::cross(u, v));
    for (int j = 0; j <= ny; ++j)
        for (int i = 0; i <= nx; ++i) {
            const glm::vec3 p = corner + u * (float(i) / float(nx)) + v * (float(j) / float(ny));
            positions.insert(positions.end(), {p.x, p.y, p.z});
            normals.insert(normals.end(), {n.x, n.y, n.z});
            albedo.insert(albedo.end(), {rho.x, rho.y, rho.z});
            target.insert(target.end(), {t.x, t.y, t.z});
            weight.push_back(w);
        }
    auto index = [&](int i, int j) { return first + uint32_t(j * (nx + 1) + i); };
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            triangles.insert(triangles.end(), {index(i, j), index(i + 1, j), index(i + 1, j + 1)});
            triangles.insert(triangles.end(), {index(i, j), index(i + 1, j + 1), index(i, j + 1)});
        }
}

void Mesh::addBox(glm::vec3 lo, glm::vec3 hi, int s, bool inward, glm::vec3 rho, glm::vec3 t, float w) {
    const glm::vec3 size = hi - lo;
    const glm::vec3 ex(size.x, 0, 0), ey(0, size.y, 0), ez(0, 0, size.z);
    // Each face as (corner, u, v) with cross(u, v) pointing outward.
    const struct {
        glm::vec3 corner, u, v;
    } faces[6] = {
        {lo, ey, ex},           {lo + ez, ex, ey},  // -z, +z
        {lo, ex, ez},           {lo + ey, ez, ex},  // -y, +y
        {lo, ez, ey},           {lo + ex, ey, ez},  // -x, +x
    };
    for (const auto &face : faces) {
        if (inward)
            addGrid(face.corner, face.v, face.u, s, s, rho, t, w);
        else
            addGrid(face.corner, face.u, face.v, s, s, rho, t, w);
    }
}

void Mesh::paintTarget(glm::vec3 lo, glm::vec3 hi, glm::vec3 t) {
    for (size_t i = 0; i < vertexCount(); ++i) {
        const glm::vec3 p(positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]);
        if (glm::all(glm::greaterThanEqual(p, lo)) && glm::all(glm::lessThanEqual(p, hi))) {
            target[3 * i] = t.x;
            target[3 * i + 1] = t.y;
            target[3 * i + 2] = t.z;
            weight[i] = 1.0f;
        }
    }
}

void Mesh::scale(float s) {
    for (float &p : positions) p *= s;
}

}  // namespace lightopt::test
