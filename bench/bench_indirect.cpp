// bench_indirect: what indirect light and the effects plan cost, on synthetic
// rooms of about 100k vertices (walls subdivided, furniture boxes inside).
//
//   build/bench/bench_indirect [docs/RESULTS.md] [--quick]
//
// Prints every figure and writes them as the bench_indirect section of the
// results file (replacing the section of an earlier run). Figures:
//  1. the transport operator: build time, rays per second, entries and
//     memory per vertex; one bounce forward and adjoint; a whole evaluation;
//  2. the sampling error of the default samples per vertex against a
//     reference with many more, on a smaller room;
//  3. the time each effects-plan decision saves: the effect forced on
//     against the plan.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <tbb/info.h>

#include "mesh_builder.h"
#include "objective.h"
#include "radiance/source_average.h"
#include "bench_support.h"
#include "results_file.h"

namespace lightopt {
namespace {

using bench::ceilingLights;
using bench::fixed;
using bench::furnishedRoom;
using bench::loadAverage;
using bench::medianSeconds;
using bench::Report;
using bench::secondsOf;
using bench::with;

void benchTransport(Report &report, const Scene &scene, int runs) {
    const Settings settings;
    const size_t peak_before = bench::peakResidentBytes();
    std::shared_ptr<const Transport> transport;
    const double build = secondsOf([&] { transport = transportFor(scene, settings); });
    const size_t peak_after = bench::peakResidentBytes();
    const double v = double(scene.vertexCount());
    report.line("| transport build (", settings.indirect_samples, " + ", settings.indirect_bounce_samples,
                " rays per vertex) | ",
                fixed(build, 2), " s | ", fixed(1e6 * build / v, 2), " us per vertex | ",
                fixed(double(transport->raysTraced()) / build / 1e6, 2), " Mrays/s |");
    report.line("| memory of both estimates, each with its transpose | ",
                fixed(double(transport->memoryBytes()) / 1048576.0, 1), " MiB | ",
                fixed(double(transport->memoryBytes()) / v, 0), " bytes per vertex | peak memory grew ",
                fixed(double(peak_after - peak_before) / 1048576.0, 1), " MiB while building |");
    std::vector<glm::dvec3> x(scene.vertexCount(), glm::dvec3(1.0)), y;
    for (const auto &[name, m] : {std::pair{"gather G", &transport->gather()},
                                  std::pair{"bounce C", &transport->bounce()}}) {
        report.line("| entries of ", name, " (", m->samples(), " samples) | ", m->nonZeros(), " | ",
                    fixed(double(m->nonZeros()) / v, 1), " per vertex | |");
        const double forward = medianSeconds(runs, [&] { m->apply(x, y); });
        const double adjoint = medianSeconds(runs, [&] { m->applyTransposed(x, y); });
        report.line("| one product with ", name, ", forward / adjoint | ", fixed(1e3 * forward, 2), " / ",
                    fixed(1e3 * adjoint, 2), " ms | ", fixed(1e9 * forward / v, 1), " / ",
                    fixed(1e9 * adjoint / v, 1), " ns per vertex | |");
    }

    const double average = secondsOf([&] {
        const SourceAverage built(scene.geometry());
        (void)built;
    });
    report.line("| source average build (its centroids, their BVH, the covered test) | ", fixed(average, 2),
                " s | ", fixed(1e6 * average / v, 2), " us per vertex | |");
    Objective objective(scene, settings);
    const LightSet lights = ceilingLights();
    const double evaluation = medianSeconds(runs, [&] { objective.evaluate(lights, true); });
    Objective direct_only(scene, with({{"indirect", "off"}}));
    const double direct = medianSeconds(runs, [&] { direct_only.evaluate(lights, true); });
    report.line("| evaluation with gradient, 8 lights, plan (", objective.plan().bounces,
                " bounces) | ", fixed(1e3 * evaluation, 1), " ms | ", fixed(1e6 * evaluation / v, 2),
                " us per vertex | direct light only: ", fixed(1e3 * direct, 1), " ms |");
    // The defaults' settings before issue 16 (128 gather samples, the direct
    // light at the vertices as the bounces' source, no edge rows), the
    // defaults without the source average (radiance/source_average.h) or
    // the edge rows (radiance/transport.h), and the gather points, settings
    // issue 16 measured against Cycles, each traced first, then timed in
    // turns with the default.
    for (const auto &[what, options] :
         {std::pair{"the defaults' settings before issue 16 (indirect.samples 128, indirect.source_average off, "
                    "indirect.edge_samples 16)",
                    with({{"indirect.samples", "128"},
                          {"indirect.source_average", "off"},
                          {"indirect.edge_samples", "16"}})},
          std::pair{"indirect.source_average off", with({{"indirect.source_average", "off"}})},
          std::pair{"indirect.edge_samples 16 (no edge rows)", with({{"indirect.edge_samples", "16"}})},
          std::pair{"gather points, indirect.gather_cuts 2 with indirect.samples 1024",
                    with({{"indirect.gather_cuts", "2"}, {"indirect.samples", "1024"}})}}) {
        Objective other(scene, options);
        other.evaluate(lights, true);
        const double time = medianSeconds(runs, [&] { other.evaluate(lights, true); });
        const double now = medianSeconds(runs, [&] { objective.evaluate(lights, true); });
        report.line("| evaluation with gradient, ", what, " | ", fixed(1e3 * time, 1), " ms | ",
                    fixed(1e6 * time / v, 2), " us per vertex | the default again: ", fixed(1e3 * now, 1),
                    " ms, ", fixed(now / time, 2), "x this |");
    }
}

// Mean over the weighted vertices of |L - L_ref| / L_ref (RGB summed), and
// the same for the indirect part alone.
struct SamplingError {
    double total = 0.0, indirect = 0.0;
};

SamplingError samplingError(const Scene &scene, const std::vector<glm::dvec3> &direct,
                            const std::vector<glm::dvec3> &reference, const std::vector<glm::dvec3> &test) {
    SamplingError error;
    size_t count = 0;
    for (size_t v = 0; v < scene.vertexCount(); ++v) {
        if (scene.weight()[v] == 0.0f) continue;
        auto sum = [](const glm::dvec3 &c) { return c.x + c.y + c.z; };
        const double ref = sum(reference[v]), ref_indirect = ref - sum(direct[v]);
        if (!(ref_indirect > 0.0)) continue;
        error.total += std::abs(sum(test[v]) - ref) / ref;
        error.indirect += std::abs(sum(test[v]) - ref) / ref_indirect;
        ++count;
    }
    error.total /= double(count);
    error.indirect /= double(count);
    return error;
}

void benchSampling(Report &report, const Scene &scene, const std::vector<std::pair<int, int>> &samples,
                   int reference, int bounce_count) {
    const LightSet lights = ceilingLights();
    const std::string bounces_text = std::to_string(bounce_count);
    auto radiance = [&](int gather, int bounce) {
        const std::string g = std::to_string(gather), c = std::to_string(bounce);
        Objective objective(scene, with({{"indirect", "on"}, {"indirect.bounces", bounces_text.c_str()},
                                         {"indirect.samples", g.c_str()}, {"indirect.bounce_samples", c.c_str()}}));
        return objective.evaluate(lights, false, true).radiance;
    };
    Objective direct_only(scene, with({{"indirect", "off"}}));
    const auto direct = direct_only.evaluate(lights, false, true).radiance;
    const auto exact = radiance(reference, reference);
    for (const auto &[gather, bounce] : samples) {
        const SamplingError e = samplingError(scene, direct, exact, radiance(gather, bounce));
        report.line("| ", gather, " + ", bounce, " | ", fixed(100.0 * e.total, 2), "% | ",
                    fixed(100.0 * e.indirect, 2), "% |");
    }
}

struct Measured {
    std::unique_ptr<Objective> objective;
    double setup = 0.0;  // s: planning and building what the plan needs
    std::vector<double> evaluations;  // s, one per run
    Evaluation last;

    std::string plan() const {
        const EffectsPlan &p = objective->plan();
        return std::string(p.indirect.on ? std::to_string(p.bounces) + " bounces" : "no bounce") +
               (p.shadows.on ? ", shadows on" : ", shadows off");
    }
    double median() const {
        std::vector<double> sorted = evaluations;
        std::sort(sorted.begin(), sorted.end());
        return sorted[sorted.size() / 2];
    }
    double shadowRaysPerEvaluation() const {
        return double(objective->direct().shadowRaysTraced()) / double(evaluations.size());
    }
};

// The same scene on a new geometry: nothing traced on it yet.
Scene untraced(const Scene &scene) {
    const GeometryArrays arrays{scene.vertexCount(), &scene.positions()[0].x, &scene.normals()[0].x,
                                &scene.albedo()[0].x, scene.triangleCount(),   &scene.triangles()[0].x};
    return Scene(std::make_shared<const Geometry>(arrays), &scene.target()[0].x, scene.weight().data());
}

// The effect forced on against the plan that leaves it off (or shorter).
// The two evaluate in turns, so that both see the same load on a shared
// machine.
void benchDecision(Report &report, const char *what, const Scene &scene,
                   std::initializer_list<std::pair<const char *, const char *>> forced, int runs,
                   const LightSet &lights = ceilingLights()) {
    // A new geometry for each, so that both setups trace what their plan needs.
    const Scene planned_scene = untraced(scene), on_scene = untraced(scene);
    Measured planned, on;
    planned.setup = secondsOf([&] {
        planned.objective = std::make_unique<Objective>(planned_scene, Settings{});
        planned.objective->completePlan(lights);
    });
    on.setup = secondsOf([&] {
        on.objective = std::make_unique<Objective>(on_scene, with(forced));
        on.objective->completePlan(lights);
    });
    for (int run = 0; run < runs; ++run)
        for (Measured *m : {&planned, &on})
            m->evaluations.push_back(secondsOf([&] { m->last = m->objective->evaluate(lights, true); }));
    report.line("| ", what, " (", scene.vertexCount(), " vertices) | ", planned.plan(), " | ",
                fixed(1e3 * planned.median(), 1), " ms, ", fixed(planned.shadowRaysPerEvaluation() / 1e3, 1),
                "k shadow rays | ", on.plan(), " | ", fixed(1e3 * on.median(), 1), " ms, ",
                fixed(on.shadowRaysPerEvaluation() / 1e3, 1), "k shadow rays | ",
                fixed(1e3 * (on.median() - planned.median()), 1), " ms | ", fixed(on.setup - planned.setup, 2),
                " s | ", std::abs(on.last.phi - planned.last.phi) / on.last.phi, " |");
}

int run(const std::string &results, bool quick) {
    Report report;
    const int runs = quick ? 1 : 7;
    report.line("## Indirect light and the effects plan (bench_indirect)\n");
    report.line("`build/bench/bench_indirect` on ", bench::machineDescription(), ", ",
                tbb::info::default_concurrency(), " threads, load average at the start ",
                loadAverage(), " (the machine is shared: times grow with the load). Defaults: "
                "indirect.samples ", Settings{}.indirect_samples, ", indirect.bounce_samples ",
                Settings{}.indirect_bounce_samples, ", indirect.bounces ", Settings{}.indirect_bounces,
                " (most), effects.tolerance ", Settings{}.effects_tolerance, ".\n");

    const test::Mesh room = quick ? furnishedRoom(40, 12, 8) : furnishedRoom(112, 12, 18);
    const Scene scene = room.scene();
    report.line("### Transport operator, furnished room: ", scene.vertexCount(), " vertices, ",
                scene.triangleCount(), " triangles\n");
    report.line("| what | time or size | per vertex | |");
    report.line("|---|---|---|---|");
    benchTransport(report, scene, runs);

    const test::Mesh small = furnishedRoom(40, 12, 8);
    const Scene small_scene = small.scene();
    const int reference = quick ? 512 : 4096;
    const int small_bounces = planEffects(small_scene, Settings{}, ceilingLights()).bounces;
    report.line("\n### Sampling error against ", reference, " samples per vertex, furnished room of ",
                small_scene.vertexCount(), " vertices\n");
    report.line("Mean relative error, over the weighted vertices that receive light, of the total radiance "
                "(RGB summed) and of its indirect part, with the plan's ", small_bounces,
                " bounces for every row; the reference uses ", reference, " directions in every bounce.\n");
    report.line("| indirect.samples + indirect.bounce_samples | total radiance | indirect part |");
    report.line("|---|---|---|");
    benchSampling(report, small_scene,
                  quick ? std::vector<std::pair<int, int>>{{64, 16}, {128, 16}}
                        : std::vector<std::pair<int, int>>{{32, 16}, {64, 16}, {128, 8}, {128, 16},
                                                           {128, 32}, {128, 128}, {256, 16}, {512, 16}},
                  reference, small_bounces);

    report.line("\n### Time saved by the effects plan (8 lights, evaluation with gradient)\n");
    report.line("| decision | plan | per evaluation | forced on | per evaluation | saved per evaluation "
                "| set-up saved | relative change of phi |");
    report.line("|---|---|---|---|---|---|---|---|");
    const int s = quick ? 40 : 128;
    test::Mesh bare;
    bare.addBox({0, 0, 0}, {6, 3, 4}, s, true, glm::vec3(0.7f));
    bare.paintTarget({1.5f, -0.01f, 1.0f}, {4.5f, 0.01f, 3.0f}, glm::vec3(0.15f));
    const Scene bare_scene = bare.scene();
    benchDecision(report, "shadows in a bare convex room", bare_scene, {{"shadows", "on"}}, runs);
    benchDecision(report, "negligible shadow rays, furnished room", scene, {{"shadows", "on"}}, runs);
    benchDecision(report, "bounces past the tolerance, furnished room", scene,
                  {{"indirect", "on"}, {"indirect.bounces", "64"}}, runs);
    // A hall of 80 m with pillars, lit along its length: far pairs are
    // negligible against the target.
    test::Mesh hall;
    hall.addGrid({0, 0, 0}, {0, 0, 6}, {80, 0, 0}, quick ? 10 : 60, quick ? 100 : 800, glm::vec3(0.5f));
    for (int i = 1; i < 16; ++i)
        hall.addBox({5.0f * float(i), 0.0f, 2.8f}, {5.0f * float(i) + 0.4f, 3.0f, 3.2f}, quick ? 2 : 8, false);
    hall.paintTarget({-0.01f, -0.01f, -0.01f}, {80.01f, 0.01f, 6.01f}, glm::vec3(0.15f));
    const Scene hall_scene = hall.scene();
    LightSet hall_lights;
    for (int i = 0; i < 8; ++i) hall_lights.push_back(Light{{5.0 + 10.0 * i, 2.5, 1.5}, 40.0, {1, 1, 1}});
    benchDecision(report, "negligible shadow rays, 80 m hall", hall_scene, {{"shadows", "on"}}, runs,
                  hall_lights);
    test::Mesh dark = bare;
    std::fill(dark.albedo.begin(), dark.albedo.end(), 0.04f);
    const Scene dark_scene = dark.scene();
    benchDecision(report, "bounces in a dark room (albedo 0.04)", dark_scene,
                  {{"indirect", "on"}, {"indirect.bounces", "64"}}, runs);
    test::Mesh floor;
    floor.addGrid({0, 0, 0}, {12, 0, 0}, {0, 0, 8}, quick ? 100 : 320, quick ? 60 : 300);
    floor.paintTarget({3, -0.01f, 2}, {9, 0.01f, 6}, glm::vec3(0.15f));
    const Scene floor_scene = floor.scene();
    benchDecision(report, "indirect light on an open floor", floor_scene,
                  {{"indirect", "on"}, {"indirect.bounces", "8"}}, runs);
    report.line("\nLoad average at the end: ", loadAverage(), ".\n");
    bench::writeReport(report, results, "bench_indirect");
    return 0;
}

}  // namespace
}  // namespace lightopt

int main(int argc, char **argv) { return lightopt::bench::benchmarkMain(argc, argv, lightopt::run); }
