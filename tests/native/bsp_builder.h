// Quake 3 BSP files (IBSP version 46) built in memory for the tests: the
// records the reader reads (textures, models, vertices, meshverts, faces),
// laid out as the game's compiler writes them, every other lump empty.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace lightopt::test {

using Rgba = std::array<uint8_t, 4>;
inline constexpr Rgba kWhite = {255, 255, 255, 255};

struct BspTexture {
    std::string name = "textures/test/wall";
    int32_t flags = 0;
    int32_t contents = 1;  // CONTENTS_SOLID
};

struct BspVertex {
    glm::vec3 position{0.0f};
    glm::vec3 normal{0.0f, 0.0f, 1.0f};
    Rgba color = kWhite;
};

struct BspFace {
    int32_t texture = 0, type = 1, first_vertex = 0, vertex_count = 0;
    int32_t first_meshvert = 0, meshvert_count = 0, patch_width = 0, patch_height = 0;
};

// Lump numbers and record sizes of the format, to corrupt built files.
inline constexpr int kBspTexturesLump = 1, kBspModelsLump = 7, kBspVerticesLump = 10,
                     kBspMeshVertsLump = 11, kBspFacesLump = 13;
inline constexpr size_t kBspHeaderSize = 144;

class BspBuilder {
public:
    std::vector<BspTexture> textures{BspTexture{}};
    std::vector<BspVertex> vertices;
    std::vector<int32_t> meshverts;
    std::vector<BspFace> faces;
    // models[0], the world: its bounds, and its faces (-1: all of them). The
    // faces after the world's go to a second model.
    glm::vec3 world_min{-10000.0f}, world_max{10000.0f};
    int32_t world_face_count = -1;

    // A convex polygon (type 1) from a loop of points, triangulated as a fan
    // in Quake's order: clockwise seen from the side `normal` points to when
    // the loop is counter-clockwise from there.
    size_t addPolygon(const std::vector<glm::vec3> &loop, glm::vec3 normal, Rgba color = kWhite,
                      int32_t texture = 0);
    // A mesh (type 3): the triangles as given, every vertex with `normal`.
    size_t addMesh(const std::vector<glm::vec3> &points, const std::vector<int32_t> &triangles,
                   glm::vec3 normal, int32_t texture = 0);
    // A Bezier patch (type 2) of width x height control points, row by row.
    size_t addPatch(int32_t width, int32_t height, const std::vector<glm::vec3> &controls,
                    glm::vec3 normal, int32_t texture = 0);
    // A billboard (type 4) at one point.
    size_t addBillboard(glm::vec3 position);

    std::vector<uint8_t> bytes() const;
};

// The (offset, length) entry of a lump in a built file.
int32_t lumpOffset(const std::vector<uint8_t> &bytes, int lump);
int32_t lumpLength(const std::vector<uint8_t> &bytes, int lump);
void putInt32(std::vector<uint8_t> &bytes, size_t at, int32_t value);
void putFloat(std::vector<uint8_t> &bytes, size_t at, float value);

}  // namespace lightopt::test
