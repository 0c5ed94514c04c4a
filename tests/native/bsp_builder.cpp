#include "bsp_builder.h"

#include <algorithm>
#include <cstring>

namespace lightopt::test {

namespace {

constexpr int kLumpCount = 17;

template <typename T>
void put(std::vector<uint8_t> &out, const T &value) {
    const auto *bytes = reinterpret_cast<const uint8_t *>(&value);
    out.insert(out.end(), bytes, bytes + sizeof value);
}

void putVec3(std::vector<uint8_t> &out, glm::vec3 v) {
    for (int k = 0; k < 3; ++k) put(out, v[k]);
}

void putZeros(std::vector<uint8_t> &out, size_t count) { out.insert(out.end(), count, 0); }

std::vector<uint8_t> textureLump(const std::vector<BspTexture> &textures) {
    std::vector<uint8_t> out;
    for (const BspTexture &t : textures) {
        char name[64] = {};
        std::memcpy(name, t.name.data(), std::min(t.name.size(), sizeof name - 1));
        out.insert(out.end(), name, name + sizeof name);
        put(out, t.flags);
        put(out, t.contents);
    }
    return out;
}

void putModel(std::vector<uint8_t> &out, glm::vec3 lo, glm::vec3 hi, int32_t first, int32_t count) {
    putVec3(out, lo);
    putVec3(out, hi);
    for (const int32_t value : {first, count, 0, 0}) put(out, value);
}

std::vector<uint8_t> vertexLump(const std::vector<BspVertex> &vertices) {
    std::vector<uint8_t> out;
    for (const BspVertex &v : vertices) {
        putVec3(out, v.position);
        putZeros(out, 16);  // texture and lightmap coordinates
        putVec3(out, v.normal);
        out.insert(out.end(), v.color.begin(), v.color.end());
    }
    return out;
}

std::vector<uint8_t> faceLump(const std::vector<BspFace> &faces) {
    std::vector<uint8_t> out;
    for (const BspFace &f : faces) {
        for (const int32_t value : {f.texture, int32_t(-1), f.type, f.first_vertex, f.vertex_count,
                                    f.first_meshvert, f.meshvert_count, int32_t(-1)})
            put(out, value);
        putZeros(out, 4 * 4 + 12 * 4);  // lightmap start and size; origin, axes and normal
        put(out, f.patch_width);
        put(out, f.patch_height);
    }
    return out;
}

}  // namespace

size_t BspBuilder::addPolygon(const std::vector<glm::vec3> &loop, glm::vec3 normal, Rgba color,
                              int32_t texture) {
    BspFace face{texture, 1, int32_t(vertices.size()), int32_t(loop.size()), int32_t(meshverts.size())};
    for (const glm::vec3 &p : loop) vertices.push_back({p, normal, color});
    for (int32_t i = 1; i + 1 < int32_t(loop.size()); ++i) meshverts.insert(meshverts.end(), {0, i + 1, i});
    face.meshvert_count = int32_t(meshverts.size()) - face.first_meshvert;
    faces.push_back(face);
    return faces.size() - 1;
}

size_t BspBuilder::addMesh(const std::vector<glm::vec3> &points, const std::vector<int32_t> &triangles,
                           glm::vec3 normal, int32_t texture) {
    faces.push_back({texture, 3, int32_t(vertices.size()), int32_t(points.size()),
                     int32_t(meshverts.size()), int32_t(triangles.size())});
    for (const glm::vec3 &p : points) vertices.push_back({p, normal});
    meshverts.insert(meshverts.end(), triangles.begin(), triangles.end());
    return faces.size() - 1;
}

size_t BspBuilder::addPatch(int32_t width, int32_t height, const std::vector<glm::vec3> &controls,
                            glm::vec3 normal, int32_t texture) {
    faces.push_back({texture, 2, int32_t(vertices.size()), int32_t(controls.size()), 0, 0, width, height});
    for (const glm::vec3 &p : controls) vertices.push_back({p, normal});
    return faces.size() - 1;
}

size_t BspBuilder::addBillboard(glm::vec3 position) {
    faces.push_back({0, 4, int32_t(vertices.size()), 1});
    vertices.push_back({position});
    return faces.size() - 1;
}

std::vector<uint8_t> BspBuilder::bytes() const {
    const int32_t world_faces = world_face_count < 0 ? int32_t(faces.size()) : world_face_count;
    std::vector<uint8_t> models;
    putModel(models, world_min, world_max, 0, world_faces);
    if (world_faces < int32_t(faces.size()))
        putModel(models, world_min, world_max, world_faces, int32_t(faces.size()) - world_faces);
    std::vector<uint8_t> meshvert_lump;
    for (const int32_t m : meshverts) put(meshvert_lump, m);
    const std::string entities = "{\n\"classname\" \"worldspawn\"\n}\n";

    std::vector<std::vector<uint8_t>> lumps(kLumpCount);
    lumps[0].assign(entities.begin(), entities.end() + 1);  // with its NUL
    lumps[kBspTexturesLump] = textureLump(textures);
    lumps[kBspModelsLump] = models;
    lumps[kBspVerticesLump] = vertexLump(vertices);
    lumps[kBspMeshVertsLump] = meshvert_lump;
    lumps[kBspFacesLump] = faceLump(faces);

    std::vector<uint8_t> out = {'I', 'B', 'S', 'P'};
    put(out, int32_t(46));
    putZeros(out, 8 * kLumpCount);
    for (int i = 0; i < kLumpCount; ++i) {
        while (out.size() % 4) out.push_back(0);
        putInt32(out, 8 + 8 * size_t(i), int32_t(out.size()));
        putInt32(out, 12 + 8 * size_t(i), int32_t(lumps[size_t(i)].size()));
        out.insert(out.end(), lumps[size_t(i)].begin(), lumps[size_t(i)].end());
    }
    return out;
}

int32_t lumpOffset(const std::vector<uint8_t> &bytes, int lump) {
    int32_t value;
    std::memcpy(&value, bytes.data() + 8 + 8 * lump, 4);
    return value;
}

int32_t lumpLength(const std::vector<uint8_t> &bytes, int lump) {
    int32_t value;
    std::memcpy(&value, bytes.data() + 12 + 8 * lump, 4);
    return value;
}

void putInt32(std::vector<uint8_t> &bytes, size_t at, int32_t value) {
    std::memcpy(bytes.data() + at, &value, 4);
}

void putFloat(std::vector<uint8_t> &bytes, size_t at, float value) {
    std::memcpy(bytes.data() + at, &value, 4);
}

}  // namespace lightopt::test
