// Reads a scene file by its extension: .gltf and .glb (gltf.h), .bsp (bsp.h).
#pragma once

#include <string>

#include "io/gltf.h"

namespace lightopt {

SceneFile readSceneFile(const std::string &path);

}  // namespace lightopt
