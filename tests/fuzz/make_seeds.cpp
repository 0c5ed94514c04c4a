// Writes the fuzzers' seed corpora from small valid scenes, at build time, so
// that no binary seed is committed: a lit quad, a box and a 40 x 40 grid with
// a target as .gltf and .glb (for fuzz_gltf), the same encoded as fuzz_scene_create reads
// its input, and small Quake 3 maps with a polygon, a mesh and a patch (for
// fuzz_bsp).
//
//   make_fuzz_seeds <directory>   writes <directory>/{gltf,scene_create,bsp}/*
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "bsp_builder.h"
#include "error.h"
#include "io/gltf.h"
#include "scene.h"

namespace {

using namespace lightopt;

struct Arrays {
    std::vector<float> positions, normals, albedo, target, weight;
    std::vector<uint32_t> triangles;

    MeshArrays mesh() const {
        return {{positions.size() / 3, positions.data(), normals.empty() ? nullptr : normals.data(),
                 albedo.data(), triangles.size() / 3, triangles.data()},
                target.data(),
                weight.data()};
    }
};

Arrays quad() {
    Arrays a;
    a.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
    a.normals = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
    a.albedo.assign(12, 0.5f);
    a.target.assign(12, 0.1f);
    a.weight.assign(4, 1.0f);
    a.triangles = {0, 1, 2, 1, 3, 2};
    return a;
}

// A unit box seen from inside, floor painted: 8 shared corners, 12
// triangles, normals derived from the faces.
Arrays box() {
    Arrays a;
    for (int i = 0; i < 8; ++i) {
        const float p[3] = {float(i & 1), float((i >> 1) & 1), float((i >> 2) & 1)};
        a.positions.insert(a.positions.end(), p, p + 3);
        a.albedo.insert(a.albedo.end(), {0.6f, 0.6f, 0.6f});
        const float t = p[2] == 0.0f ? 0.2f : 0.0f;
        a.target.insert(a.target.end(), {t, t, t});
        a.weight.push_back(p[2] == 0.0f ? 1.0f : 0.0f);
    }
    a.triangles = {0, 1, 3, 0, 3, 2, 4, 6, 7, 4, 7, 5, 0, 4, 5, 0, 5, 1,
                   2, 3, 7, 2, 7, 6, 0, 2, 6, 0, 6, 4, 1, 5, 7, 1, 7, 3};
    return a;
}

// An n x n grid of quads with a target: at n = 40 a glTF of about 150 KB,
// so that the fuzzers start from inputs of the size real files have.
Arrays grid(int n) {
    Arrays a;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            a.positions.insert(a.positions.end(), {float(i) / float(n), float(j) / float(n), 0.0f});
            a.normals.insert(a.normals.end(), {0.0f, 0.0f, 1.0f});
            a.albedo.insert(a.albedo.end(), {0.5f, 0.6f, 0.7f});
            a.target.insert(a.target.end(), {0.1f, 0.1f, 0.1f});
            a.weight.push_back(1.0f);
        }
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const uint32_t v = uint32_t(j * (n + 1) + i), up = v + uint32_t(n + 1);
            a.triangles.insert(a.triangles.end(), {v, v + 1, up + 1, v, up + 1, up});
        }
    return a;
}

// The byte layout of fuzz_scene_create.cpp: counts, flags, then the arrays.
std::vector<uint8_t> encode(const Arrays &a) {
    const bool with_normals = !a.normals.empty();
    std::vector<uint8_t> out = {uint8_t(a.positions.size() / 3), uint8_t(a.triangles.size() / 3),
                                uint8_t((with_normals ? 1 : 0) | 2)};
    auto append = [&out](const auto &values) {
        const auto *bytes = reinterpret_cast<const uint8_t *>(values.data());
        out.insert(out.end(), bytes, bytes + values.size() * sizeof(values[0]));
    };
    append(a.positions);
    if (with_normals) append(a.normals);
    append(a.albedo);
    append(a.target);
    append(a.weight);
    append(a.triangles);
    return out;
}

// A 64-unit room of six polygons, a two-triangle mesh on its floor and a
// 3 x 3 patch under its ceiling: each kind of face the reader turns into
// triangles.
std::vector<uint8_t> bspRoom() {
    test::BspBuilder map;
    const float s = 64.0f;
    const glm::vec3 c[8] = {{0, 0, 0}, {s, 0, 0}, {0, s, 0}, {s, s, 0}, {0, 0, s}, {s, 0, s}, {0, s, s}, {s, s, s}};
    map.addPolygon({c[0], c[1], c[3], c[2]}, {0, 0, 1});
    map.addPolygon({c[4], c[6], c[7], c[5]}, {0, 0, -1});
    map.addPolygon({c[0], c[4], c[5], c[1]}, {0, 1, 0});
    map.addPolygon({c[2], c[3], c[7], c[6]}, {0, -1, 0});
    map.addPolygon({c[0], c[2], c[6], c[4]}, {1, 0, 0});
    map.addPolygon({c[1], c[5], c[7], c[3]}, {-1, 0, 0});
    map.addMesh({{8, 8, 1}, {24, 8, 1}, {8, 24, 1}, {24, 24, 1}}, {0, 1, 2, 1, 3, 2}, {0, 0, 1});
    std::vector<glm::vec3> controls;
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) controls.push_back({16.0f + 8.0f * i, 16.0f + 8.0f * j, 60.0f - 2.0f * (i == 1)});
    map.addPatch(3, 3, controls, {0, 0, -1});
    return map.bytes();
}

void writeBytes(const std::filesystem::path &path, const std::vector<uint8_t> &bytes) {
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char *>(bytes.data()), std::streamsize(bytes.size()));
}

}  // namespace

int main(int argc, char **argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: make_fuzz_seeds <directory>\n");
        return 2;
    }
    const std::filesystem::path root = argv[1];
    try {
        std::filesystem::create_directories(root / "gltf");
        std::filesystem::create_directories(root / "scene_create");
        std::filesystem::create_directories(root / "bsp");
        writeBytes(root / "bsp" / "room.bsp", bspRoom());
        Settings settings;
        settings.up = Axis::Z;
        const LightSet lights = {Light{{0.5, 0.5, 0.8}, 10.0, {1.0, 0.9, 0.8}}};
        const struct {
            const char *name;
            Arrays arrays;
        } scenes[] = {{"quad", quad()}, {"box", box()}, {"grid", grid(40)}};
        for (const auto &s : scenes) {
            const Scene scene(s.arrays.mesh());
            for (const char *extension : {".gltf", ".glb"})
                writeGltf((root / "gltf" / (std::string(s.name) + extension)).string(), scene, nullptr,
                          settings, lights);
            // fuzz_scene_create's counts are one byte each.
            if (s.arrays.positions.size() / 3 <= 255 && s.arrays.triangles.size() / 3 <= 255)
                writeBytes(root / "scene_create" / s.name, encode(s.arrays));
        }
    } catch (const std::exception &error) {
        std::fprintf(stderr, "make_fuzz_seeds: %s\n", error.what());
        return 1;
    }
    return 0;
}
