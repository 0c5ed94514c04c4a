// Quake 3 maps (IBSP version 46) as scenes: the static world's surfaces, with
// the light the map's compiler baked into the vertex colours as the target.
//
// Conventions (why each was chosen is in bsp.cpp):
//  - positions in metres, 1 Quake unit = 1 inch = 0.0254 m; z stays up (write
//    glTF with option up = z);
//  - target = the vertex colour, sRGB-encoded bytes decoded to linear RGB,
//    scale 1 (white = 1 W/(m^2 sr)); weight 1; albedo kBspAlbedo everywhere;
//  - polygons and meshes as they are, Bezier patches tessellated with
//    kBspPatchSegments segments per 3x3 sub-patch side, billboards dropped,
//    and surfaces the game never shows lit (sky, nodraw, fog) dropped;
//  - only the world model (models[0]), inside its bounds; no lights.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "io/gltf.h"

namespace lightopt {

inline constexpr double kBspMetresPerUnit = 0.0254;
// Segments along each side of a 3x3 sub-patch: a power of two, so that the
// sample parameters k/4 and 1 - k/4 are exact and patches that share an edge
// sample it at bit-identical points (see bezier() in bsp.cpp).
inline constexpr int kBspPatchSegments = 4;
inline constexpr float kBspAlbedo = 0.5f;
// What one map may become: far above any real map (the largest of
// openarena-081-maps becomes 51 k vertices), low enough that a malformed file
// whose faces all reuse one large patch cannot ask for gigabytes.
inline constexpr size_t kBspMaxVertices = size_t(1) << 22;
inline constexpr size_t kBspMaxTriangles = size_t(1) << 23;

SceneFile readBsp(const std::string &path);

// The same from bytes in memory (the fuzz target's entry); name is used in
// messages in place of the path.
SceneFile readBspBytes(const uint8_t *data, size_t size, const std::string &name);

}  // namespace lightopt
