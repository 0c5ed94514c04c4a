// lightopt convert IN OUT.gltf|OUT.glb: any scene file lo_scene_load reads,
// written as glTF with the file's own lights. A scene that is not glTF is
// turned from its up axis (option "up"; z for Quake 3 maps) to glTF's y-up.
#include <cstdio>

#include "commands.h"

namespace lightopt::cli {

namespace {

class ConvertCommand : public SceneCommand {
public:
    void define(CLI::App &app) override {
        defineSceneCommand(app, "convert", "write a scene file (.gltf, .glb or .bsp) as glTF",
                           "scene file (.gltf, .glb or .bsp)")
            .add_option("out", out_path_, "glTF to write (.gltf or .glb)")
            ->required();
    }

    int run(const Library &library) override {
        const OpenedScene opened = openScene(library);
        const std::vector<lo_light> lights = fileLights(library, opened.scene.get());
        library.check(lo_scene_write_gltf(opened.scene.get(), opened.options.get(), lights.size(), lights.data(),
                                          out_path_.c_str()));
        char up[8] = {};
        library.check(lo_options_get(opened.options.get(), "up", up, sizeof up));
        printScene(opened);
        std::printf("lights: %zu\n", lights.size());
        std::printf("wrote: %s (up axis %s)\n", out_path_.c_str(), up);
        return 0;
    }

private:
    std::string out_path_;
};

}  // namespace

std::unique_ptr<Command> makeConvertCommand() { return std::make_unique<ConvertCommand>(); }

}  // namespace lightopt::cli
