// bench_reuse: what a second press on an unchanged scene saves (issue 17).
//
//   build/bench/bench_reuse [docs/RESULTS.md] [--quick]
//
// A press is what the add-on does for Find Candidates or Optimise: the
// scene from its arrays, then the work. The first press makes a new
// geometry (validation, normals, areas, the BVH) and traces the transport
// when its first light is evaluated; a second press on unchanged meshes puts
// its goal on the kept geometry and traces nothing. The two alternate, so
// both see the same load on a shared machine; the figures are medians.
#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include <tbb/info.h>

#include "bench_support.h"
#include "dynamic/candidates.h"
#include "dynamic/loop.h"
#include "objective.h"
#include "random.h"
#include "results_file.h"

namespace lightopt {
namespace {

using bench::fixed;
using bench::Report;
using bench::secondsOf;

struct Press {
    enum class Button { FindCandidates, Optimise };
    const char *name;
    Button button;
    Settings settings;
    LightSet lights;  // the lamps in the scene
    // The work on a scene (the geometry is made or reused before it).
    void work(const Scene &scene) const {
        if (button == Button::FindCandidates) {
            Objective objective(scene, settings);
            const Evaluation evaluation = objective.evaluate(lights, false);
            Random random(settings.seed);
            findCandidates(scene, evaluation.radiance, settings, random);
            return;
        }
        LightOptimization(scene, settings, lights).run({});
    }
};

double median(std::vector<double> times) {
    std::sort(times.begin(), times.end());
    return times[times.size() / 2];
}

void benchPress(Report &report, const test::Mesh &mesh, const Press &press, int runs) {
    const MeshArrays arrays = mesh.arrays();
    std::vector<double> first, second;
    std::shared_ptr<const Geometry> kept;
    for (int run = 0; run < runs; ++run) {
        first.push_back(secondsOf([&] {
            const Scene scene(arrays);
            press.work(scene);
            kept = scene.sharedGeometry();
        }));
        second.push_back(secondsOf([&] { press.work(Scene(kept, arrays.target, arrays.weight)); }));
    }
    const double a = median(first), b = median(second);
    report.line("| ", press.name, " | ", fixed(a, 2), " s | ", fixed(b, 2), " s | ", fixed(a - b, 2), " s (",
                fixed(100.0 * (a - b) / a, 0), "%) | ", fixed(a / b, 1), "x |");
}

int run(const std::string &results, bool quick) {
    Report report;
    const int runs = quick ? 1 : 3;
    const test::Mesh room = quick ? bench::furnishedRoom(24, 12, 6) : bench::furnishedRoom(64, 12, 12);
    report.line("## A second press on an unchanged scene (bench_reuse, issue 17)\n");
    report.line("`build/bench/bench_reuse` on ", bench::machineDescription(), ", ",
                tbb::info::default_concurrency(), " threads, load average at the start ", bench::loadAverage(),
                " (shared machine). The furnished room of bench_indirect with ", room.vertexCount(),
                " vertices; a press makes the scene from its arrays and does the work; the first on a new "
                "geometry (BVH built, transport traced at the first light), the second on the kept one, as "
                "the add-on does while the meshes are unchanged. Medians of ", runs, " alternating pairs.\n");
    const Scene probe(room.arrays());
    const double bvh = secondsOf([&] { const Scene fresh(room.arrays()); });
    const double transport = secondsOf([&] { transportFor(probe, Settings{}); });
    report.line("Geometry (validation, normals, areas, BVH): ", fixed(bvh, 2), " s; transport (",
                Settings{}.indirect_samples, " + ", Settings{}.indirect_bounce_samples, " rays per vertex): ",
                fixed(transport, 2), " s.\n");
    report.line("| press | first (new geometry) | second (kept geometry) | saved | ratio |");
    report.line("|---|---|---|---|---|");
    const Settings candidates = bench::with({{"up", "y"}});
    benchPress(report, room, {"Find Candidates, 8 lamps in the scene", Press::Button::FindCandidates, candidates,
                              bench::ceilingLights()}, runs);
    benchPress(report, room, {"Find Candidates, no lamp (nothing traced)", Press::Button::FindCandidates,
                              candidates, {}}, runs);
    const Settings optimise = bench::with({{"up", "y"}, {"dynamic.iterations", quick ? "1" : "3"},
                                          {"adam.iterations", quick ? "10" : "40"}});
    benchPress(report, room, {"Optimise (ADAM Dynamic, from no light)", Press::Button::Optimise, optimise, {}},
               runs);
    report.line("\nLoad average at the end: ", bench::loadAverage(), ".\n");
    bench::writeReport(report, results, "bench_reuse");
    return 0;
}

}  // namespace
}  // namespace lightopt

int main(int argc, char **argv) { return lightopt::bench::benchmarkMain(argc, argv, lightopt::run); }
