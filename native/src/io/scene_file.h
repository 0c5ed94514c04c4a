// Reads a scene file by its extension: .gltf and .glb.
#pragma once

#include <string>

#include "io/gltf.h"

namespace lightopt {

SceneFile readSceneFile(const std::string &path);

}  // namespace lightopt
