// The one place that includes tinygltf (its macros are set by CMake for the
// whole library: no image decoding, no external images).
#pragma once

#include <tiny_gltf.h>

namespace lightopt {

struct GltfDocument {
    tinygltf::Model model;
};

}  // namespace lightopt
