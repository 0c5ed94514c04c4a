// lightopt convert IN OUT.gltf|OUT.glb: any scene file lo_scene_load reads,
// written as glTF with the file's own lights. A scene that is not glTF is
// turned from its up axis (option "up"; z for Quake 3 maps) to glTF's y-up.
#include <cstdio>

#include "commands.h"

namespace lightopt::cli {

namespace {

class ConvertCommand : public Command {
public:
    void define(CLI::App &app) override {
        subcommand = app.add_subcommand("convert", "write a scene file (.gltf, .glb or .bsp) as glTF");
        subcommand->add_option("scene", scene_path_, "scene file (.gltf, .glb or .bsp)")->required();
        subcommand->add_option("out", out_path_, "glTF to write (.gltf or .glb)")->required();
        flags_.define(*subcommand);
    }

    int run(const Library &library) override {
        const SceneHandle scene = loadScene(library, scene_path_);
        flags_.setSceneDefaults(scene_path_);
        const Options options = flags_.build(library);
        const std::vector<lo_light> lights = fileLights(library, scene.get());
        size_t vertex_count = 0, triangle_count = 0;
        library.check(lo_scene_counts(scene.get(), &vertex_count, &triangle_count, nullptr));
        library.check(lo_scene_write_gltf(scene.get(), options.get(), lights.size(), lights.data(),
                                          out_path_.c_str()));
        char up[8] = {};
        library.check(lo_options_get(options.get(), "up", up, sizeof up));
        std::printf("scene: %s (%zu vertices, %zu triangles)\n", scene_path_.c_str(), vertex_count,
                    triangle_count);
        std::printf("lights: %zu\n", lights.size());
        std::printf("wrote: %s (up axis %s)\n", out_path_.c_str(), up);
        return 0;
    }

private:
    std::string scene_path_, out_path_;
    SolverFlags flags_;
};

}  // namespace

std::unique_ptr<Command> makeConvertCommand() { return std::make_unique<ConvertCommand>(); }

}  // namespace lightopt::cli
