// Rooms for the optimiser tests, in metres with z up: closed boxes seen from
// inside, tables as boxes, and a target painted on the table tops.
#pragma once

#include "mesh_builder.h"

namespace lightopt::test {

// 500 lx on a surface of albedo 0.7 is L = rho E / pi with E = 500 / 683 W/m^2.
inline constexpr float kTableTarget = 0.7f * (500.0f / 683.0f) / 3.14159265f;

// Adds a table top (a slab) and paints its upper face with the target.
inline void addTable(Mesh &mesh, glm::vec3 lo, glm::vec3 hi, float target = kTableTarget) {
    mesh.addBox(lo, hi, 8, false, glm::vec3(0.7f));
    mesh.paintTarget({lo.x, lo.y, hi.z - 1e-4f}, {hi.x, hi.y, hi.z + 1e-4f}, glm::vec3(target), {0, 0, 1});
}

// A 6 x 4 x 3 m room with one table in the middle.
inline Mesh roomWithOneTable() {
    Mesh mesh;
    mesh.addBox({0, 0, 0}, {6, 4, 3}, 12, true, glm::vec3(0.6f));
    addTable(mesh, {2.4f, 1.5f, 0.70f}, {3.6f, 2.5f, 0.75f});
    return mesh;
}

// Two 4 x 4 x 3 m rooms side by side along x, joined by a door in the wall
// between them (x = 4, 1.5 < y < 2.5, z < 2.2), each with a table.
inline Mesh twoRoomsWithADoor() {
    Mesh mesh;
    const glm::vec3 rho(0.6f);
    mesh.addGrid({0, 0, 0}, {8, 0, 0}, {0, 4, 0}, 16, 8, rho, glm::vec3(0), 0);    // floor
    mesh.addGrid({0, 4, 3}, {8, 0, 0}, {0, -4, 0}, 16, 8, rho, glm::vec3(0), 0);   // ceiling
    mesh.addGrid({0, 0, 0}, {0, 0, 3}, {8, 0, 0}, 6, 16, rho, glm::vec3(0), 0);    // y = 0
    mesh.addGrid({0, 4, 0}, {8, 0, 0}, {0, 0, 3}, 16, 6, rho, glm::vec3(0), 0);    // y = 4
    mesh.addGrid({0, 0, 0}, {0, 4, 0}, {0, 0, 3}, 8, 6, rho, glm::vec3(0), 0);     // x = 0
    mesh.addGrid({8, 0, 0}, {0, 0, 3}, {0, 4, 0}, 6, 8, rho, glm::vec3(0), 0);     // x = 8
    // The wall between the rooms, both faces, with the door left open.
    for (const float side : {-1.0f, 1.0f}) {
        const glm::vec3 x(4.0f + 0.05f * side, 0, 0);
        auto wall = [&](glm::vec3 corner, glm::vec3 u, glm::vec3 v) {
            if (side < 0) mesh.addGrid(corner, u, v, 4, 4, rho, glm::vec3(0), 0);
            else mesh.addGrid(corner, v, u, 4, 4, rho, glm::vec3(0), 0);
        };
        wall(x + glm::vec3(0, 0, 0), {0, 0, 3}, {0, 1.5f, 0});
        wall(x + glm::vec3(0, 2.5f, 0), {0, 0, 3}, {0, 1.5f, 0});
        wall(x + glm::vec3(0, 1.5f, 2.2f), {0, 0, 0.8f}, {0, 1.0f, 0});
    }
    addTable(mesh, {1.4f, 1.5f, 0.70f}, {2.6f, 2.5f, 0.75f});
    addTable(mesh, {5.4f, 1.5f, 0.70f}, {6.6f, 2.5f, 0.75f});
    return mesh;
}

// A 6 x 4 x 3 m room with two tables whose tops and the floor carry the
// radiance that two 30 W lamps at (1.6, 2, 2.5) and (4.4, 2, 2.5) give them:
// a target that a few lights match exactly.
Mesh roomLitByTwoLamps();

}  // namespace lightopt::test
