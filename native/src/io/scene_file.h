// Reads a scene file by its extension: .gltf and .glb (gltf.h), .bsp (bsp.h).
#pragma once

#include <memory>
#include <string>

#include "io/gltf.h"
#include "scene.h"

namespace lightopt {

SceneFile readSceneFile(const std::string &path);

// The scene of a file read from name. What its validation refuses is named
// by the file and, for a vertex, by the element it came from and its index
// there ("room.gltf: meshes[0].primitives[1], its vertex 12: target[486].r
// = -0.163 is negative").
std::unique_ptr<Scene> sceneFromFile(const SceneFile &file, const std::string &name);

}  // namespace lightopt
