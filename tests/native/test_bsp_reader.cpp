// The Quake 3 BSP reader on small maps built in memory: what becomes
// triangles, units, colours, winding, patch tessellation, and a named error
// for every kind of malformed file.
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "bsp_builder.h"
#include "error.h"
#include "io/bsp.h"

namespace lightopt {
namespace {

using test::BspBuilder;
using test::Rgba;

constexpr int L = kBspPatchSegments;
constexpr size_t kPatchVertices = size_t(L + 1) * (L + 1);  // one 3x3 sub-patch
constexpr size_t kPatchTriangles = size_t(2 * L * L);

SceneFile read(const std::vector<uint8_t> &bytes) {
    return readBspBytes(bytes.data(), bytes.size(), "test.bsp");
}

SceneFile read(const BspBuilder &map) { return read(map.bytes()); }

// The message of the error reading the bytes gives; every one is an I/O error.
std::string errorOf(const std::vector<uint8_t> &bytes) {
    try {
        read(bytes);
    } catch (const Error &error) {
        EXPECT_EQ(error.status(), LO_ERROR_IO);
        return error.what();
    }
    ADD_FAILURE() << "the file was read without an error";
    return "";
}

std::string errorOf(const BspBuilder &map) { return errorOf(map.bytes()); }

glm::vec3 at(const std::vector<float> &array, size_t vertex) {
    return {array[3 * vertex], array[3 * vertex + 1], array[3 * vertex + 2]};
}

size_t triangleCount(const SceneFile &scene) { return scene.triangles.size() / 3; }

// A unit-square floor at height z, seen from above, in Quake units.
std::vector<glm::vec3> floorLoop(float z = 0.0f) {
    return {{0, 0, z}, {64, 0, z}, {64, 64, z}, {0, 64, z}};
}

// A 3x3 patch bulging up over [x0, x0 + 64] x [0, 64].
std::vector<glm::vec3> dome(float x0) {
    std::vector<glm::vec3> controls;
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i)
            controls.push_back({x0 + 32.0f * i, 32.0f * j, (i == 1 ? 16.0f : 0.0f) + (j == 1 ? 16.0f : 0.0f)});
    return controls;
}

BspBuilder oneOfEachFaceType() {
    BspBuilder map;
    map.addPolygon(floorLoop(), {0, 0, 1});
    map.addMesh({{0, 0, 100}, {0, 64, 100}, {64, 0, 100}}, {0, 1, 2}, {0, 0, -1});
    map.addPatch(3, 3, dome(100.0f), {0, 0, 1});
    map.addBillboard({10, 10, 10});
    return map;
}

// ---- what becomes triangles -------------------------------------------------

TEST(BspReader, ReadsPolygonsMeshesAndPatchesAndDropsBillboards) {
    const SceneFile scene = read(oneOfEachFaceType());
    EXPECT_EQ(scene.vertexCount(), 4 + 3 + kPatchVertices);
    EXPECT_EQ(triangleCount(scene), 2 + 1 + kPatchTriangles);
    EXPECT_EQ(scene.normals.size(), scene.positions.size());
    EXPECT_EQ(scene.target.size(), scene.positions.size());
    EXPECT_EQ(scene.weight, std::vector<float>(scene.vertexCount(), 1.0f));
    EXPECT_EQ(scene.albedo, std::vector<float>(scene.positions.size(), kBspAlbedo));
    EXPECT_TRUE(scene.lights.empty());
    EXPECT_EQ(scene.document, nullptr);
    for (const uint32_t index : scene.triangles) EXPECT_LT(index, scene.vertexCount());
}

TEST(BspReader, DropsSkyNoDrawAndFogSurfacesButKeepsFoggedLava) {
    BspBuilder map;
    map.textures = {{"textures/test/wall"},
                    {"textures/skies/test", 0x4 /* SURF_SKY */, 1},
                    {"textures/common/clip", 0x80 /* SURF_NODRAW */, 1},
                    {"textures/sfx/fog", 0, 0x40 /* CONTENTS_FOG */},
                    {"textures/liquids/lava", 0, 0x40 | 0x8 /* FOG | LAVA */}};
    for (int32_t texture = 0; texture < 5; ++texture)
        map.addPolygon(floorLoop(float(texture)), {0, 0, 1}, test::kWhite, texture);
    const SceneFile scene = read(map);
    ASSERT_EQ(scene.vertexCount(), 8u);  // the wall and the lava
    EXPECT_FLOAT_EQ(at(scene.positions, 0).z, 0.0f);
    EXPECT_FLOAT_EQ(at(scene.positions, 4).z, float(4 * kBspMetresPerUnit));
}

TEST(BspReader, ReadsOnlyTheWorldModelInsideItsBounds) {
    BspBuilder map;
    map.world_min = {-1, -1, -1};
    map.world_max = {65, 65, 65};
    map.addPolygon(floorLoop(0.0f), {0, 0, 1});
    map.addPolygon(floorLoop(64.0f), {0, 0, 1});
    map.addPolygon(floorLoop(66.5f), {0, 0, 1});  // above the world's bounds and margin
    map.addPolygon(floorLoop(32.0f), {0, 0, 1});  // a mover: the second model
    map.world_face_count = 3;
    const SceneFile scene = read(map);
    ASSERT_EQ(scene.vertexCount(), 8u);
    EXPECT_FLOAT_EQ(at(scene.positions, 4).z, float(64 * kBspMetresPerUnit));
}

// ---- units, axes, colours -----------------------------------------------------

TEST(BspReader, ConvertsUnitsToMetresAndKeepsZUpAndTheNormals) {
    BspBuilder map;
    const glm::vec3 tilted = glm::normalize(glm::vec3(1, 2, 3));
    map.addPolygon({{100, -50, 25}, {200, -50, 25}, {100, 50, 25}}, tilted);
    const SceneFile scene = read(map);
    EXPECT_EQ(at(scene.positions, 0), glm::vec3(float(100 * 0.0254), float(-50 * 0.0254), float(25 * 0.0254)));
    EXPECT_EQ(at(scene.positions, 1), glm::vec3(float(200 * 0.0254), float(-50 * 0.0254), float(25 * 0.0254)));
    for (size_t v = 0; v < 3; ++v)
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(at(scene.normals, v)[k], tilted[k], 1e-6f);
}

TEST(BspReader, DecodesSrgbColoursToLinearRadianceWithWeightOne) {
    BspBuilder map;
    map.addPolygon(floorLoop(), {0, 0, 1}, Rgba{255, 128, 0, 255});
    map.vertices[1].color = {188, 60, 10, 0};  // alpha is not a weight
    const SceneFile scene = read(map);
    // Reference values of the sRGB transfer function (IEC 61966-2-1).
    EXPECT_NEAR(scene.target[0], 1.0f, 1e-6f);
    EXPECT_NEAR(scene.target[1], 0.2158605f, 1e-6f);
    EXPECT_NEAR(scene.target[2], 0.0f, 1e-9f);
    EXPECT_NEAR(scene.target[3], 0.5028865f, 1e-6f);
    EXPECT_NEAR(scene.target[4], 0.0451862f, 1e-6f);
    EXPECT_NEAR(scene.target[5], 0.0030353f, 1e-6f);  // the linear toe
    EXPECT_EQ(scene.weight[1], 1.0f);
}

// ---- winding -------------------------------------------------------------------

void expectCounterClockwiseAboutTheNormals(const SceneFile &scene) {
    for (size_t t = 0; t < triangleCount(scene); ++t) {
        const uint32_t *v = &scene.triangles[3 * t];
        const glm::vec3 a = at(scene.positions, v[0]);
        const glm::vec3 face = glm::cross(at(scene.positions, v[1]) - a, at(scene.positions, v[2]) - a);
        const glm::vec3 normals = at(scene.normals, v[0]) + at(scene.normals, v[1]) + at(scene.normals, v[2]);
        EXPECT_GT(glm::dot(face, normals), 0.0f) << "triangle " << t;
    }
}

TEST(BspReader, WindsEveryTriangleCounterClockwiseAboutItsNormals) {
    BspBuilder map;
    map.addPolygon(floorLoop(0.0f), {0, 0, 1});  // Quake's clockwise order
    map.addPolygon({{0, 0, 90}, {0, 64, 90}, {64, 64, 90}, {64, 0, 90}}, {0, 0, -1});  // a ceiling
    // A wall listed counter-clockwise already (meshes come in either order).
    map.addMesh({{0, 0, 0}, {0, 64, 0}, {0, 64, 64}, {0, 0, 64}}, {0, 1, 2, 0, 2, 3}, {-1, 0, 0});
    map.addMesh({{9, 0, 0}, {9, 64, 0}, {9, 64, 64}, {9, 0, 64}}, {0, 2, 1, 0, 3, 2}, {-1, 0, 0});
    map.addPatch(3, 3, dome(100.0f), {0, 0, 1});
    map.addPatch(3, 3, dome(200.0f), {0, 0, -1});  // the same shape seen from below
    const SceneFile scene = read(map);
    ASSERT_EQ(triangleCount(scene), 8 + 2 * kPatchTriangles);
    expectCounterClockwiseAboutTheNormals(scene);
}

TEST(BspReader, TakesQuakesClockwiseOrderWhereNormalsAreZero) {
    BspBuilder map;
    map.addPolygon(floorLoop(), {0, 0, 0});
    const SceneFile scene = read(map);
    const uint32_t *v = scene.triangles.data();
    const glm::vec3 a = at(scene.positions, v[0]);
    const glm::vec3 face = glm::cross(at(scene.positions, v[1]) - a, at(scene.positions, v[2]) - a);
    EXPECT_GT(face.z, 0.0f);  // counter-clockwise seen from above, the side the loop faces
}

// ---- patches -------------------------------------------------------------------

TEST(BspReader, AFlatPatchTessellatesToPointsOnItsPlane) {
    // A 5 x 3 patch (two sub-patches) with irregular control points on the
    // plane n.p = d, tilted against every axis.
    const glm::vec3 n = glm::normalize(glm::vec3(0.3f, -0.5f, 0.8f));
    const float d = 17.0f;
    std::vector<glm::vec3> controls;
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 5; ++i) {
            const float x = 40.0f * i + 7.0f * float(j * j), y = 30.0f * j + 5.0f * float(i % 2);
            controls.push_back({x, y, (d - n.x * x - n.y * y) / n.z});
        }
    BspBuilder map;
    map.addPatch(5, 3, controls, n);
    const SceneFile scene = read(map);
    ASSERT_EQ(scene.vertexCount(), size_t(2 * L + 1) * (L + 1));
    ASSERT_EQ(triangleCount(scene), size_t(2 * 2 * L * L));
    float spread = 0.0f;
    for (size_t v = 0; v < scene.vertexCount(); ++v) {
        const glm::vec3 p = at(scene.positions, v);
        EXPECT_NEAR(glm::dot(n, p), d * kBspMetresPerUnit, 1e-5) << "grid point " << v;
        spread = std::max(spread, glm::length(p - at(scene.positions, 0)));
    }
    EXPECT_GT(spread, 150.0f * kBspMetresPerUnit);  // the points cover the patch
    expectCounterClockwiseAboutTheNormals(scene);
}

TEST(BspReader, ACurvedPatchPassesThroughItsCornersAndTheBezierCentre) {
    const std::vector<glm::vec3> controls = dome(0.0f);
    BspBuilder map;
    map.addPatch(3, 3, controls, {0, 0, 1});
    const SceneFile scene = read(map);
    const auto metres = [](glm::vec3 p) { return glm::vec3(glm::dvec3(p) * kBspMetresPerUnit); };
    EXPECT_EQ(at(scene.positions, 0), metres(controls[0]));
    EXPECT_EQ(at(scene.positions, L), metres(controls[2]));
    EXPECT_EQ(at(scene.positions, kPatchVertices - 1), metres(controls[8]));
    // At (1/2, 1/2) the Bernstein weights are (1 2 1) x (1 2 1) / 16: the
    // bulge of 16 + 16 units at the centre control point shows as 8 + 8.
    const glm::vec3 centre = at(scene.positions, (L / 2) * (L + 1) + L / 2);
    EXPECT_NEAR(centre.x, 32 * kBspMetresPerUnit, 1e-6);
    EXPECT_NEAR(centre.y, 32 * kBspMetresPerUnit, 1e-6);
    EXPECT_NEAR(centre.z, 16 * kBspMetresPerUnit, 1e-6);
}

TEST(BspReader, NeighbouringPatchesShareTheirEdgePositionsExactly) {
    // Patch A (3 x 3) and patch B (3 x 5, two sub-patches tall) meet along a
    // curved edge: A's last column is B's last row, run the other way, so B
    // samples the edge at 1 - t where A samples it at t. A tessellation that
    // depended on the patch's size or on the direction would leave cracks.
    const glm::vec3 e0(13.7f, 0.1f, 3.3f), e1(17.9f, 31.3f, 11.1f), e2(13.3f, 64.7f, 2.9f);
    const std::vector<glm::vec3> a = {{0.3f, 0.1f, 1.7f}, {7.1f, 0.3f, 2.9f}, e0,
                                      {0.7f, 30.9f, 9.3f}, {6.9f, 33.3f, 4.1f}, e1,
                                      {0.1f, 64.3f, 1.3f}, {7.7f, 63.1f, 6.7f}, e2};
    std::vector<glm::vec3> b;
    for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 3; ++i) b.push_back({60.1f - 9.3f * j, 64.1f - 31.7f * i, 0.7f * i + 1.9f * j});
    b.insert(b.end(), {e2, e1, e0});
    BspBuilder map;
    map.addPatch(3, 3, a, {0, 0, 1});
    map.addPatch(3, 5, b, {0, 0, 1});
    const SceneFile scene = read(map);
    const size_t first_b = kPatchVertices, last_row_b = first_b + size_t(2 * L) * (L + 1);
    ASSERT_EQ(scene.vertexCount(), kPatchVertices + size_t(2 * L + 1) * (L + 1));
    for (int k = 0; k <= L; ++k) {
        const glm::vec3 on_a = at(scene.positions, size_t(k) * (L + 1) + L);  // A's last column
        const glm::vec3 on_b = at(scene.positions, last_row_b + size_t(L - k));  // B's last row, reversed
        EXPECT_EQ(on_a, on_b) << "edge point " << k;
    }
    // The shared points are on the edge's curve, not merely equal.
    const glm::vec3 middle = at(scene.positions, size_t(L / 2) * (L + 1) + L);
    const glm::dvec3 expected = (glm::dvec3(e0) + 2.0 * glm::dvec3(e1) + glm::dvec3(e2)) / 4.0;
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(middle[k], expected[k] * kBspMetresPerUnit, 1e-6);
}

// ---- errors ----------------------------------------------------------------------

TEST(BspReaderErrors, NamesABadMagic) {
    std::vector<uint8_t> bytes = oneOfEachFaceType().bytes();
    bytes[3] = 'Q';
    EXPECT_EQ(errorOf(bytes), "test.bsp: not a Quake 3 BSP map: the magic is 'IBSQ', expected 'IBSP'");
    bytes[0] = 0x89;
    EXPECT_EQ(errorOf(bytes), "test.bsp: not a Quake 3 BSP map: the magic is '?BSQ', expected 'IBSP'");
}

TEST(BspReaderErrors, NamesAWrongVersion) {
    std::vector<uint8_t> bytes = oneOfEachFaceType().bytes();
    test::putInt32(bytes, 4, 47);
    EXPECT_EQ(errorOf(bytes), "test.bsp: BSP version 47 is not supported (expected 46, Quake 3)");
}

TEST(BspReaderErrors, NamesAFileShorterThanTheHeader) {
    std::vector<uint8_t> bytes = oneOfEachFaceType().bytes();
    bytes.resize(100);
    EXPECT_EQ(errorOf(bytes), "test.bsp: the file is 100 bytes, shorter than the 144-byte BSP header");
    EXPECT_EQ(errorOf(std::vector<uint8_t>{}),
              "test.bsp: the file is 0 bytes, shorter than the 144-byte BSP header");
}

TEST(BspReaderErrors, NamesTheLumpATruncatedFileCutsShort) {
    std::vector<uint8_t> bytes = oneOfEachFaceType().bytes();
    const int32_t offset = test::lumpOffset(bytes, test::kBspFacesLump);
    const int32_t length = test::lumpLength(bytes, test::kBspFacesLump);
    bytes.resize(size_t(offset) + 50);
    EXPECT_EQ(errorOf(bytes), "test.bsp: lump 13 (faces) at offset " + std::to_string(offset) + " with " +
                                  std::to_string(length) + " bytes runs past the end of the file (" +
                                  std::to_string(offset + 50) + " bytes)");
}

TEST(BspReaderErrors, NamesALumpPastTheEnd) {
    std::vector<uint8_t> bytes = oneOfEachFaceType().bytes();
    const int32_t offset = test::lumpOffset(bytes, test::kBspVerticesLump);
    test::putInt32(bytes, 12 + 8 * test::kBspVerticesLump, 1000000);
    EXPECT_EQ(errorOf(bytes), "test.bsp: lump 10 (vertices) at offset " + std::to_string(offset) +
                                  " with 1000000 bytes runs past the end of the file (" +
                                  std::to_string(bytes.size()) + " bytes)");
    test::putInt32(bytes, 8 + 8 * test::kBspVerticesLump, INT32_MAX);  // no overflow either
    EXPECT_NE(errorOf(bytes).find("lump 10 (vertices) at offset 2147483647"), std::string::npos);
    test::putInt32(bytes, 8 + 8 * test::kBspVerticesLump, -4);
    EXPECT_EQ(errorOf(bytes), "test.bsp: lump 10 (vertices) has a negative offset -4");
}

TEST(BspReaderErrors, NamesALumpThatIsNotWholeRecords) {
    std::vector<uint8_t> bytes = oneOfEachFaceType().bytes();
    const int32_t length = test::lumpLength(bytes, test::kBspFacesLump);
    test::putInt32(bytes, 12 + 8 * test::kBspFacesLump, length - 1);
    EXPECT_EQ(errorOf(bytes), "test.bsp: lump 13 (faces) is " + std::to_string(length - 1) +
                                  " bytes, not a multiple of its 104-byte records");
}

TEST(BspReaderErrors, NamesAMeshvertOutOfRange) {
    BspBuilder map;
    map.addPolygon(floorLoop(), {0, 0, 1});
    map.meshverts[4] = 7;
    EXPECT_EQ(errorOf(map), "test.bsp: faces[0].meshverts[4] = 7 is out of range (the face has 4 vertices)");
    map.meshverts[4] = -1;
    EXPECT_EQ(errorOf(map), "test.bsp: faces[0].meshverts[4] = -1 is out of range (the face has 4 vertices)");
}

TEST(BspReaderErrors, NamesFaceRangesOutsideTheirLumps) {
    BspBuilder map;
    map.addPolygon(floorLoop(), {0, 0, 1});
    map.faces[0].meshvert_count = 9;
    EXPECT_EQ(errorOf(map), "test.bsp: faces[0]: meshverts 0 + 9 run past the meshverts lump (6 meshverts)");
    map.faces[0].meshvert_count = 5;
    map.meshverts.resize(5);
    EXPECT_EQ(errorOf(map), "test.bsp: faces[0].meshvert count 5 is not a multiple of 3");
    map.addPolygon(floorLoop(), {0, 0, 1});
    map.faces = {map.faces[1]};
    map.faces[0].first_vertex = 5;
    EXPECT_EQ(errorOf(map), "test.bsp: faces[0]: vertices 5 + 4 run past the vertices lump (8 vertices)");
    map.faces[0].first_vertex = -1;
    EXPECT_EQ(errorOf(map), "test.bsp: faces[0]: vertices -1 + 4 run past the vertices lump (8 vertices)");
}

TEST(BspReaderErrors, NamesATextureOrFaceTypeOutOfRange) {
    BspBuilder map;
    map.addPolygon(floorLoop(), {0, 0, 1});
    map.faces[0].texture = 3;
    EXPECT_EQ(errorOf(map), "test.bsp: faces[0].texture = 3 is out of range (1 textures)");
    map.faces[0].texture = 0;
    map.faces[0].type = 5;
    EXPECT_EQ(errorOf(map), "test.bsp: faces[0].type = 5 is unknown (1 polygon, 2 patch, 3 mesh, 4 billboard)");
}

TEST(BspReaderErrors, NamesABadPatchSize) {
    BspBuilder map;
    map.addPatch(3, 3, dome(0.0f), {0, 0, 1});
    const auto sized = [&](int32_t width, int32_t height) {
        map.faces[0].patch_width = width;
        map.faces[0].patch_height = height;
        return errorOf(map);
    };
    EXPECT_EQ(sized(4, 3), "test.bsp: faces[0]: patch size 4 x 3 is not odd sides from 3 to 31");
    EXPECT_EQ(sized(3, 1), "test.bsp: faces[0]: patch size 3 x 1 is not odd sides from 3 to 31");
    EXPECT_EQ(sized(33, 3), "test.bsp: faces[0]: patch size 33 x 3 is not odd sides from 3 to 31");
    EXPECT_EQ(sized(-3, 3), "test.bsp: faces[0]: patch size -3 x 3 is not odd sides from 3 to 31");
    EXPECT_EQ(sized(3, 5), "test.bsp: faces[0]: a 3 x 5 patch needs 15 control points, the face has 9");
}

TEST(BspReaderErrors, NamesANonFiniteVertex) {
    BspBuilder map;
    map.addPolygon(floorLoop(), {0, 0, 1});
    map.vertices[2].position.y = std::numeric_limits<float>::quiet_NaN();
    EXPECT_EQ(errorOf(map), "test.bsp: vertices[2].position.y is NaN");
    map.vertices[2].position.y = 0.0f;
    map.vertices[3].normal.z = -std::numeric_limits<float>::infinity();
    EXPECT_EQ(errorOf(map), "test.bsp: vertices[3].normal.z is infinite");
}

TEST(BspReaderErrors, NamesAMissingOrBrokenWorldModel) {
    BspBuilder map;
    map.addPolygon(floorLoop(), {0, 0, 1});
    std::vector<uint8_t> bytes = map.bytes();
    const size_t world = size_t(test::lumpOffset(bytes, test::kBspModelsLump));
    test::putInt32(bytes, world + 28, 2);  // face count
    EXPECT_EQ(errorOf(bytes), "test.bsp: models[0] (the world): faces 0 + 2 run past the faces lump (1 faces)");
    test::putInt32(bytes, world + 28, 1);
    test::putFloat(bytes, world + 16, std::numeric_limits<float>::infinity());
    EXPECT_EQ(errorOf(bytes), "test.bsp: models[0] (the world) has non-finite bounds");
    test::putInt32(bytes, 12 + 8 * test::kBspModelsLump, 0);
    EXPECT_EQ(errorOf(bytes), "test.bsp: lump 7 (models) is empty: the map has no world model");
}

TEST(BspReaderErrors, NamesAWorldWithNothingToDraw) {
    BspBuilder map;
    map.addBillboard({0, 0, 0});
    EXPECT_EQ(errorOf(map), "test.bsp: the world model has no drawn triangles");
}

TEST(BspReaderErrors, RefusesToTessellateBeyondItsLimitBeforeAllocating) {
    // Faces that all reuse one 31 x 31 patch: each would become 61 x 61
    // points, so 1128 of them pass kBspMaxVertices.
    std::vector<glm::vec3> controls;
    for (int j = 0; j < 31; ++j)
        for (int i = 0; i < 31; ++i) controls.push_back({float(i), float(j), 0.0f});
    BspBuilder map;
    map.addPatch(31, 31, controls, {0, 0, 1});
    const test::BspFace patch = map.faces[0];
    map.faces.assign(2000, patch);
    const size_t per_face = size_t(15 * L + 1) * (15 * L + 1);
    const size_t first_too_many = kBspMaxVertices / per_face;
    EXPECT_EQ(errorOf(map), "test.bsp: the world would have more than 4194304 vertices or 8388608 "
                            "triangles (at faces[" + std::to_string(first_too_many) + "])");
}

// Any corruption of a valid file ends in a map or a named I/O error, never in
// a crash (run under ASan/UBSan to see out-of-bounds reads).
TEST(BspReaderErrors, SurvivesRandomCorruption) {
    const std::vector<uint8_t> valid = oneOfEachFaceType().bytes();
    std::mt19937 random(7);
    int errors = 0;
    for (int trial = 0; trial < 2000; ++trial) {
        std::vector<uint8_t> bytes = valid;
        const int flips = 1 + int(random() % 8);
        for (int f = 0; f < flips; ++f) bytes[random() % bytes.size()] = uint8_t(random());
        if (trial % 10 == 0) bytes.resize(random() % bytes.size());
        try {
            read(bytes);
        } catch (const Error &error) {
            EXPECT_EQ(error.status(), LO_ERROR_IO) << error.what();
            ++errors;
        }
    }
    EXPECT_GT(errors, 500);  // the corruption did reach the checks
    EXPECT_LT(errors, 2000);  // and some corrupted files were still maps
}

}  // namespace
}  // namespace lightopt
