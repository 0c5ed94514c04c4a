// lightopt evaluate SCENE [--out radiance.csv]: the scene's own lights on its
// target, radiance per vertex.
#include <cstdio>
#include <sstream>

#include "commands.h"
#include "io/atomic_file.h"

namespace lightopt::cli {

namespace {

class EvaluateCommand : public SceneCommand {
public:
    void define(CLI::App &app) override {
        defineSceneCommand(app, "evaluate", "radiance and objective of a scene's own lights",
                           "scene file (.gltf, .glb or .bsp)")
            .add_option("--out", csv_path_, "write vertex,r,g,b radiance rows to this CSV");
    }

    int run(const Library &library) override {
        const OpenedScene opened = openScene(library);
        lo_scene *scene = opened.scene.get();
        const std::vector<lo_light> lights = fileLights(library, scene);
        std::vector<float> radiance(csv_path_.empty() ? 0 : 3 * opened.vertex_count);
        // First: planning traces what the evaluation then reuses.
        const nlohmann::json plan = scenePlan(library, scene, opened.options.get());
        lo_evaluation result{};
        library.check(lo_scene_evaluate(scene, opened.options.get(), lights.size(), lights.data(),
                                        radiance.empty() ? nullptr : radiance.data(), &result, nullptr));
        printScene(opened);
        std::printf("lights: %zu\n", lights.size());
        printPlan(plan);
        std::printf("objective: %.9g\n", result.objective);
        std::printf("dark objective: %.9g\n", result.dark_objective);
        if (opened.has_target)
            std::printf("normalized objective: %.9g (%.4f%%)\n", result.normalized_objective,
                        100.0 * result.normalized_objective);
        else
            std::printf("normalized objective: none (every vertex weighs 0: the scene has no target)\n");
        if (!csv_path_.empty()) writeCsv(radiance);
        return 0;
    }

private:
    void writeCsv(const std::vector<float> &radiance) const {
        std::ostringstream text;
        text.precision(9);
        text << "vertex,r,g,b\n";
        for (size_t v = 0; v < radiance.size() / 3; ++v)
            text << v << ',' << radiance[3 * v] << ',' << radiance[3 * v + 1] << ','
                 << radiance[3 * v + 2] << '\n';
        writeTextAtomically(csv_path_, text.str());
        std::printf("radiance: %s\n", csv_path_.c_str());
    }

    std::string csv_path_;
};

}  // namespace

std::unique_ptr<Command> makeEvaluateCommand() { return std::make_unique<EvaluateCommand>(); }

}  // namespace lightopt::cli
