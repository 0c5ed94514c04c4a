// What one glTF file may ask of the reader. Each limit is far above any real
// scene and low enough that a small malformed file cannot make the reader
// recurse off its stack, visit nodes without end or allocate gigabytes.
#pragma once

#include <cstddef>
#include <cstdint>

namespace lightopt {

// tinygltf converts `extras` and `extensions` to Values by recursion, one
// stack frame per level: 20,000 levels overflowed the stack. glTF itself
// nests about 6 deep.
inline constexpr int kMaxJsonNesting = 128;
// Nodes visited while walking the scene: each node is visited once (glTF
// nodes form trees), so this bounds the walk even in a file with many nodes.
inline constexpr size_t kMaxNodes = size_t(1) << 20;
// Vertices and triangles one file may become, after instancing (several
// primitives or nodes may share one accessor): 2^24 vertices are about 0.9 GB
// of scene arrays.
inline constexpr size_t kMaxFileVertices = size_t(1) << 24;
inline constexpr size_t kMaxFileTriangles = size_t(1) << 25;
// One .gltf, .glb or external buffer file (glb's own length field is 32 bits).
inline constexpr uint64_t kMaxInputFileBytes = UINT32_MAX;

}  // namespace lightopt
