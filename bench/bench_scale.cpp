// bench_scale: production scale (issue 17). One configuration per process,
// so that each one's peak memory is its own; bench/scale.py runs the
// series, writes the table to docs/RESULTS.md and the plot to docs/img.
//
//   bench_scale VERTICES direct|indirect|every_row LIGHTS[,LIGHTS...] [REPETITIONS]
//   bench_scale VERTICES run|run_direct MAX_LIGHTS [ITERATIONS [ADAM_ITERATIONS]]
//
// Prints one JSON object. The scene is bench::officeFloor(VERTICES); memory
// is the solver's (scene, BVH, transport, evaluations): the peak resident
// size above what the generated arrays hold, the kernel's high-water mark
// reset once they are made (/proc/self/clear_refs).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bench_support.h"
#include "dynamic/loop.h"
#include "floor_plan.h"
#include "objective.h"
#include "results_file.h"

namespace lightopt {
namespace {

using bench::secondsOf;

size_t residentBytes() {
    std::ifstream in("/proc/self/statm");
    size_t pages = 0, resident = 0;
    in >> pages >> resident;
    return resident * 4096;
}

void resetPeak() { std::ofstream("/proc/self/clear_refs") << "5"; }

std::vector<size_t> counts(const std::string &list) {
    std::vector<size_t> out;
    std::stringstream in(list);
    for (std::string item; std::getline(in, item, ',');) out.push_back(std::stoul(item));
    return out;
}

double median(std::vector<double> values) {
    std::sort(values.begin(), values.end());
    return values[values.size() / 2];
}

struct Output {
    std::ostringstream json;
    bool first = true;
    template <typename T>
    void field(const char *name, const T &value) {
        json << (first ? "{" : ", ") << '"' << name << "\": " << value;
        first = false;
    }
};

// Direct or indirect light, every light count on the same objective (the
// transport is traced once, when the first light is evaluated). every_row:
// indirect light with the gather traced for every vertex, as before issue 17.
void evaluations(Output &out, const Scene &scene, bool indirect, bool every_row, const std::vector<size_t> &lights,
                 int runs) {
    // The defaults (the plan picks the bounces and the shadow rays worth
    // tracing); direct light: indirect light off.
    const Settings settings = indirect ? Settings{} : bench::with({{"indirect", "off"}});
    Objective objective(scene, settings);
    out.field("plan_seconds", secondsOf([&] {
        if (every_row) transportFor(scene, settings, {}, true);
        objective.completePlan({});  // point lights only (bench::floorLights)
    }));
    if (const auto transport = transportFor(scene, settings)) {
        out.field("transport_bytes", transport->memoryBytes());
        out.field("transport_rays", transport->raysTraced());
    }
    out.field("bounces", objective.plan().bounces);
    std::ostringstream per_light;
    for (size_t i = 0; i < lights.size(); ++i) {
        const LightSet set = bench::floorLights(lights[i], 1234);
        std::vector<double> times;
        uint64_t rays = 0;
        for (int r = 0; r < runs; ++r) {
            const uint64_t before = objective.direct().shadowRaysTraced();
            times.push_back(secondsOf([&] { objective.evaluate(set, true); }));
            rays = objective.direct().shadowRaysTraced() - before;
        }
        per_light << (i ? ", " : "") << "{\"lights\": " << lights[i] << ", \"seconds\": " << median(times)
                  << ", \"shadow_rays\": " << rays << "}";
    }
    out.field("evaluations", "[" + per_light.str() + "]");
}

// A full ADAM Dynamic run from no light at the defaults but max_lights and,
// where given, the iterations (with indirect light at 1M vertices an
// evaluation takes tens of seconds, a default run most of a day);
// run_direct: indirect light off.
void fullRun(Output &out, const Scene &scene, bool indirect, const std::string &max_lights,
             const std::vector<std::string> &iterations) {
    Settings settings = bench::with({{"method", "dynamic"}});
    if (!indirect) setOption(settings, "indirect", "off");
    setOption(settings, "max_lights", max_lights);
    if (iterations.size() > 0) setOption(settings, "dynamic.iterations", iterations[0]);
    if (iterations.size() > 1) setOption(settings, "adam.iterations", iterations[1]);
    LightOptimization run(scene, settings, {});
    RunResult result;
    out.field("run_seconds", secondsOf([&] { result = run.run({}); }));
    out.field("effective_iterations", result.effective_iterations);
    out.field("evaluations", result.best.evaluation);
    out.field("evaluations_total", run.log().size());
    out.field("lights", result.best.lights.size());
    out.field("normalized", result.best.normalized);
    out.field("bounces", result.plan.bounces);
    out.field("indirect", result.plan.indirect.on ? "true" : "false");
}

int run(int argc, char **argv) {
    if (argc < 4) {
        std::fprintf(stderr, "usage: %s VERTICES direct|indirect|every_row LIGHTS[,...] [REPETITIONS]\n"
                     "       %s VERTICES run|run_direct MAX_LIGHTS [ITERATIONS [ADAM_ITERATIONS]]\n",
                     argv[0], argv[0]);
        return 2;
    }
    const std::string mode = argv[2];
    const test::Mesh mesh = bench::officeFloor(std::stoul(argv[1]));
    const MeshArrays arrays = mesh.arrays();
    size_t weighted = 0;
    for (const float w : mesh.weight) weighted += w > 0.0f;
    resetPeak();
    const size_t base = residentBytes();
    Output out;
    out.field("mode", '"' + mode + '"');
    out.field("vertices", mesh.vertexCount());
    out.field("triangles", mesh.triangles.size() / 3);
    out.field("weighted", weighted);
    std::unique_ptr<Scene> scene;
    out.field("scene_seconds", secondsOf([&] { scene = std::make_unique<Scene>(arrays); }));
    if (mode == "run" || mode == "run_direct")
        fullRun(out, *scene, mode == "run", argv[3], std::vector<std::string>(argv + 4, argv + argc));
    else
        evaluations(out, *scene, mode != "direct", mode == "every_row", counts(argv[3]),
                    argc > 4 ? std::atoi(argv[4]) : 3);
    const size_t peak = bench::peakResidentBytes();
    out.field("peak_bytes", peak > base ? peak - base : 0);
    out.field("load", '"' + bench::loadAverage() + '"');
    std::printf("%s}\n", out.json.str().c_str());
    return 0;
}

}  // namespace
}  // namespace lightopt

int main(int argc, char **argv) {
    try {
        return lightopt::run(argc, argv);
    } catch (const std::exception &error) {
        std::fprintf(stderr, "%s: %s\n", argv[0], error.what());
        return 1;
    }
}
