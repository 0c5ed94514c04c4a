#include "mesh_builder.h"

#include "objective.h"
#include "scenes.h"

#include <glm/geometric.hpp>
#include <glm/vector_relational.hpp>

namespace lightopt::test {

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

void Mesh::paintTarget(glm::vec3 lo, glm::vec3 hi, glm::vec3 t, glm::vec3 facing) {
    for (size_t i = 0; i < vertexCount(); ++i) {
        const glm::vec3 p(positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]);
        const glm::vec3 n(normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]);
        const bool faces = facing == glm::vec3(0.0f) || glm::dot(n, facing) > 0.99f;
        if (faces && glm::all(glm::greaterThanEqual(p, lo)) && glm::all(glm::lessThanEqual(p, hi))) {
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

Mesh roomLitByTwoLamps() {
    Mesh mesh;
    mesh.addBox({0, 0, 0}, {6, 4, 3}, 12, true, glm::vec3(0.6f));
    addTable(mesh, {1.0f, 1.5f, 0.70f}, {2.2f, 2.5f, 0.75f});
    addTable(mesh, {3.8f, 1.5f, 0.70f}, {5.0f, 2.5f, 0.75f});
    const Scene unlit = mesh.scene();
    Objective objective(unlit, Settings{});
    const LightSet lamps = {Light{{1.6, 2.0, 2.5}, 30.0, {1, 1, 1}}, Light{{4.4, 2.0, 2.5}, 30.0, {1, 1, 1}}};
    const Evaluation lit = objective.evaluate(lamps, false, true);
    for (size_t i = 0; i < mesh.vertexCount(); ++i) {
        const bool floor = mesh.positions[3 * i + 2] == 0.0f && mesh.normals[3 * i + 2] > 0.9f;
        if (!floor && mesh.weight[i] == 0.0f) continue;
        mesh.weight[i] = 1.0f;
        for (int k = 0; k < 3; ++k) mesh.target[3 * i + k] = float(lit.radiance[i][k]);
    }
    return mesh;
}

}  // namespace lightopt::test
