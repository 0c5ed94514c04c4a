// lightopt evaluate SCENE [--out radiance.csv]: the scene's own lights on its
// target, radiance per vertex.
#include <cstdio>
#include <sstream>

#include "commands.h"
#include "io/atomic_file.h"

namespace lightopt::cli {

namespace {

class EvaluateCommand : public Command {
public:
    void define(CLI::App &app) override {
        subcommand = app.add_subcommand("evaluate", "radiance and objective of a scene's own lights");
        subcommand->add_option("scene", scene_path_, "scene file (.gltf, .glb or .bsp)")->required();
        subcommand->add_option("--out", csv_path_, "write vertex,r,g,b radiance rows to this CSV");
        flags_.define(*subcommand);
    }

    int run(const Library &library) override {
        const SceneHandle scene = loadScene(library, scene_path_);
        flags_.setSceneDefaults(scene_path_);
        const Options options = flags_.build(library);
        const std::vector<lo_light> lights = fileLights(library, scene.get());
        size_t vertex_count = 0, triangle_count = 0;
        library.check(lo_scene_counts(scene.get(), &vertex_count, &triangle_count, nullptr));
        std::vector<float> radiance(csv_path_.empty() ? 0 : 3 * vertex_count);
        // First: planning traces what the evaluation then reuses.
        const nlohmann::json plan = scenePlan(library, scene.get(), options.get());
        lo_evaluation result{};
        library.check(lo_scene_evaluate(scene.get(), options.get(), lights.size(), lights.data(),
                                        radiance.empty() ? nullptr : radiance.data(), &result, nullptr));
        std::printf("scene: %s (%zu vertices, %zu triangles)\n", scene_path_.c_str(), vertex_count,
                    triangle_count);
        std::printf("lights: %zu\n", lights.size());
        std::printf("effects plan:\n");
        for (const auto &line : plan["lines"]) std::printf("  %s\n", line.get<std::string>().c_str());
        std::printf("objective: %.9g\n", result.objective);
        std::printf("dark objective: %.9g\n", result.dark_objective);
        std::printf("normalized objective: %.9g (%.4f%%)\n", result.normalized_objective,
                    100.0 * result.normalized_objective);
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

    std::string scene_path_, csv_path_;
    SolverFlags flags_;
};

}  // namespace

std::unique_ptr<Command> makeEvaluateCommand() { return std::make_unique<EvaluateCommand>(); }

}  // namespace lightopt::cli
