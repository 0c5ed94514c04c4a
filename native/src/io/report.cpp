#include "io/report.h"

#include <sstream>

#include <nlohmann/json.hpp>

#include "dynamic/explanation.h"
#include "io/gltf.h"

namespace lightopt {

namespace {

using nlohmann::json;

const char *phaseName(lo_phase phase) { return lo_phase_name(phase); }

json vec3(const glm::dvec3 &v) { return json::array({v.x, v.y, v.z}); }

json lightsJson(const LightSet &lights) {
    json out = json::array();
    for (const Light &light : lights)
        out.push_back({{"position", vec3(light.position)},
                       {"power_watts", light.power},
                       {"intensity_candela", light.power * kLumensPerWatt / (4.0 * M_PI)},
                       {"color", vec3(light.color)},
                       {"keep", light.has(LO_LIGHT_KEEP)}});
    return out;
}

json snapshotJson(const Snapshot &s) {
    return {{"effective_iteration", s.effective_iteration}, {"evaluation", s.evaluation},
            {"objective", s.phi},                           {"normalized_objective", s.normalized},
            {"penalty", s.penalty},                         {"light_count", s.lights.size()},
            {"uniformity", s.uniformity},
            {"lights", lightsJson(s.lights)}};
}

json candidatesJson(const CandidateSearch &search) {
    json shown = json::array();
    for (const size_t i : search.shown) {
        const Candidate &c = search.candidates[i];
        shown.push_back({{"vertex", c.vertex},
                         {"vertex_position", vec3(c.vertex_position)},
                         {"light_position", vec3(c.light_position)},
                         {"delta", c.delta},
                         {"probability", c.probability},
                         {"color", json::array({c.color.x, c.color.y, c.color.z, c.color.w})},
                         {"selected", int(i) == search.selected}});
    }
    return {{"total", search.candidates.size()}, {"shown", shown}};
}

json settingsJson(const Settings &settings) {
    json out = json::object();
    for (const OptionInfo &info : optionInfos()) out[info.name] = getOption(settings, info.name);
    return out;
}

json removedJson(const RemovalCounts &r) {
    return {{"dim", r.dim}, {"stuck", r.stuck}, {"outside", r.outside}, {"dead", r.dead}};
}

json iterationsJson(const RunResult &result) {
    json out = json::array();
    const std::vector<std::string> lines = iterationLines(result);
    for (size_t i = 0; i < result.events.size(); ++i) {
        const IterationEvents &e = result.events[i];
        out.push_back({{"effective_iteration", e.iteration},
                       {"inserted", e.inserted},
                       {"inserted_power_watts", e.inserted_power},
                       {"power_after_phase1_watts", e.phase1_power},
                       {"merged", e.merged},
                       {"removed", removedJson(e.removed)},
                       {"lbfgs_stop", e.lbfgs_stop},
                       {"text", lines[i]}});
    }
    return out;
}

json levelJson(const RunResult &result) {
    if (!result.level) return nullptr;
    return {{"factor", result.level->factor},
            {"mean_before", result.level->mean_before},
            {"mean_after", result.level->mean_after},
            {"normalized_before", result.level->normalized_before}};
}

json polishJson(const RunResult &result) {
    if (!result.polish) return nullptr;
    return {{"normalized_before", result.polish->before},
            {"normalized_after", result.polish->after},
            {"lbfgs_stop", result.polish->lbfgs_stop}};
}

json unitsJson(const SettingUnits &units) {
    return {{"length_m", units.length}, {"radiance_w_m2_sr", units.radiance}, {"power_w", units.power}};
}

json phaseCounts(const std::vector<LogRow> &log) {
    json out = json::object();
    for (const LogRow &row : log) {
        const char *name = phaseName(row.phase);
        out[name] = out.value(name, 0) + 1;
    }
    return out;
}

}  // namespace

std::string logCsv(const std::vector<LogRow> &log) {
    std::ostringstream text;
    text.precision(10);
    text << "evaluation,effective_iteration,phase,objective,normalized_objective,light_count,elapsed_seconds\n";
    for (const LogRow &row : log)
        text << row.evaluation << ',' << row.effective_iteration << ',' << phaseName(row.phase) << ','
             << row.objective << ',' << row.normalized << ',' << row.light_count << ',' << row.elapsed << '\n';
    return text.str();
}

std::string reportJson(const RunResult &result, const std::vector<LogRow> &log, const Scene &scene,
                       const Settings &options, const Settings &resolved) {
    json checkpoints = json::array();
    for (const Snapshot &s : result.checkpoints) checkpoints.push_back(snapshotJson(s));
    const json report = {
        {"lightopt_version", LIGHTOPT_VERSION},
        {"method", methodName(options.method)},
        {"scene",
         {{"vertices", scene.vertexCount()},
          {"triangles", scene.triangleCount()},
          {"bounds", {{"min", vec3(scene.bounds().min)}, {"max", vec3(scene.bounds().max)}}}}},
        {"effects_plan", planJson(result.plan)},
        {"result", snapshotJson(result.best)},
        {"cancelled", result.cancelled},
        {"effective_iterations", result.effective_iterations},
        {"evaluations", log.size()},
        {"evaluations_per_phase", phaseCounts(log)},
        {"wall_seconds", result.wall_seconds},
        {"checkpoints", checkpoints},
        {"candidates", candidatesJson(result.candidates)},
        {"settings", settingsJson(options)},
        {"setting_units", unitsJson(resolved.units)},
        {"removed_at_start", removedJson(result.removed_at_start)},
        {"iterations", iterationsJson(result)},
        {"polish", polishJson(result)},
        {"level", levelJson(result)},
        {"outcome", outcome(result, resolved)},
        {"explanation", explanation(result, resolved)},
    };
    return report.dump(2) + "\n";
}

}  // namespace lightopt
