#include "io/scene_file.h"

#include <algorithm>
#include <cctype>
#include <iterator>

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

std::string vertexSource(const SceneFile &file, size_t vertex) {
    const auto after = std::upper_bound(file.sources.begin(), file.sources.end(), vertex,
                                        [](size_t v, const VertexSource &source) { return v < source.first_vertex; });
    if (after == file.sources.begin()) return "";
    const VertexSource &source = *std::prev(after);
    return source.element + ", its vertex " + std::to_string(vertex - source.first_vertex) + ": ";
}

}  // namespace

std::unique_ptr<Scene> sceneFromFile(const SceneFile &file, const std::string &name) {
    try {
        auto scene = std::make_unique<Scene>(file.arrays());
        for (const auto &profile : file.ies_profiles) scene->addIesProfile(profile);
        if (!file.mounting.empty() || !file.regions.empty())
            scene->setMounting(makeMountingGoal(scene->geometry(), file.mounting.empty() ? nullptr : file.mounting.data(),
                                                file.regions.size() / 6, file.regions.data()));
        return scene;
    } catch (const Error &error) {
        const std::string where = error.vertex() == kNoVertex ? "" : vertexSource(file, error.vertex());
        throw Error(error.status(), name + ": " + where + error.what(), error.vertex());
    }
}

SceneFile readSceneFile(const std::string &path) {
    const std::string extension = lowerExtension(path);
    if (extension == ".gltf" || extension == ".glb") return readGltf(path);
    if (extension == ".bsp") return readBsp(path);
    fail(LO_ERROR_IO, path, ": unknown scene format '", extension, "' (expected .gltf, .glb or .bsp)");
}

}  // namespace lightopt
