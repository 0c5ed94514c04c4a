// Procedural meshes for the native tests: planes, boxes and rooms built
// vertex by vertex, so every expected value can be computed by hand.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "scene.h"

namespace lightopt::test {

struct Mesh : MeshVectors {
    Scene scene() const { return Scene(arrays()); }

    // A grid of nx * ny quads spanning corner + [0,1] u + [0,1] v, facing
    // cross(u, v). Every vertex gets the given albedo, target and weight.
    void addGrid(glm::vec3 corner, glm::vec3 u, glm::vec3 v, int nx, int ny,
                 glm::vec3 albedo = glm::vec3(0.8f), glm::vec3 target = glm::vec3(0.0f),
                 float weight = 1.0f);
    // An axis-aligned box with faces pointing outward (or inward, for a room).
    void addBox(glm::vec3 lo, glm::vec3 hi, int subdivisions, bool inward,
                glm::vec3 albedo = glm::vec3(0.8f), glm::vec3 target = glm::vec3(0.0f),
                float weight = 0.0f);
    // Sets the target of every vertex inside [lo, hi] whose normal faces
    // `facing` (any normal when facing is zero), and its weight to 1.
    void paintTarget(glm::vec3 lo, glm::vec3 hi, glm::vec3 target, glm::vec3 facing = glm::vec3(0.0f));
    // Scales every position by s.
    void scale(float s);
};

}  // namespace lightopt::test
