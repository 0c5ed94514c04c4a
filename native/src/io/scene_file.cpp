#include "io/scene_file.h"

#include <algorithm>
#include <cctype>

#include "error.h"
#include "io/bsp.h"

namespace lightopt {

namespace {

std::string lowerExtension(const std::string &path) {
    const size_t dot = path.find_last_of('.');
    if (dot == std::string::npos || path.find('/', dot) != std::string::npos) return "";
    std::string extension = path.substr(dot);
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return extension;
}

}  // namespace

SceneFile readSceneFile(const std::string &path) {
    const std::string extension = lowerExtension(path);
    if (extension == ".gltf" || extension == ".glb") return readGltf(path);
    if (extension == ".bsp") return readBsp(path);
    fail(LO_ERROR_IO, path, ": unknown scene format '", extension, "' (expected .gltf, .glb or .bsp)");
}

}  // namespace lightopt
