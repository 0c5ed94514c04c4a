// TEMPORARY stand-in (panel branch, issue #12): the two entry points the
// add-on needs from engineer C's native half, minimal, so that the add-on's
// side can be built and tested before C's branch lands. C's typed registry
// (settings.*) and free-space test replace this whole file at merge: delete
// it and its line in native/CMakeLists.txt. Until then both functions are
// weak symbols, so C's definitions win the link should it stay by mistake.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <string>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "capi/handles.h"

using namespace lightopt;
using lightopt::capi::guarded;
using lightopt::capi::requirePointer;

namespace {

struct Meta {
    const char *type, *group, *label, *unit, *quantity;
    double min, max;  // infinity: unbounded
    std::vector<std::pair<const char *, const char *>> choices;
};

constexpr double inf = std::numeric_limits<double>::infinity();
constexpr double big = double(1 << 30);

const std::map<std::string, Meta> &metas() {
    using C = std::vector<std::pair<const char *, const char *>>;
    const C autoOnOff = {{"auto", "Auto"}, {"on", "On"}, {"off", "Off"}};
    static const std::map<std::string, Meta> table = {
        {"method", {"choice", "Method", "Method", "", "none", 0, 0,
                    {{"dynamic", "ADAM Dynamic"}, {"adam", "ADAM"}, {"lbfgs", "L-BFGS"}}}},
        {"seed", {"seed", "Method", "Seed", "", "none", 0, inf, {}}},
        {"up", {"choice", "Scene", "Up Axis", "", "none", 0, 0, {{"x", "X"}, {"y", "Y"}, {"z", "Z"}}}},
        {"adam.step", {"number", "Optimizer", "ADAM Step Size", "", "none", 1e-12, inf, {}}},
        {"adam.iterations", {"integer", "Optimizer", "ADAM Iterations", "", "count", 0, big, {}}},
        {"adam.beta1", {"number", "Optimizer", "ADAM Beta 1", "", "none", 0, 0.999999, {}}},
        {"adam.beta2", {"number", "Optimizer", "ADAM Beta 2", "", "none", 0, 0.999999999, {}}},
        {"adam.epsilon", {"number", "Optimizer", "ADAM Epsilon", "", "none", 1e-300, 1, {}}},
        {"adam.schedule", {"choice", "Optimizer", "ADAM Schedule", "", "none", 0, 0,
                           {{"constant", "Constant"}, {"cosine", "Cosine"}}}},
        {"adam.final_step", {"number", "Optimizer", "ADAM Final Step", "", "fraction", 0, 1, {}}},
        {"adam.keep_moments", {"bool", "Optimizer", "Keep ADAM Moments", "", "none", 0, 0, {}}},
        {"lbfgs.step", {"number", "Optimizer", "L-BFGS Step Size", "", "none", 1e-12, inf, {}}},
        {"lbfgs.iterations", {"integer", "Optimizer", "L-BFGS Iterations", "", "count", 1, big, {}}},
        {"lbfgs.memory", {"integer", "Optimizer", "L-BFGS Memory", "", "count", 1, 1000, {}}},
        {"lbfgs.max_linesearch", {"integer", "Optimizer", "L-BFGS Line Search", "", "count", 1, 1000, {}}},
        {"lbfgs.epsilon", {"number", "Optimizer", "L-BFGS Epsilon", "", "none", 0, inf, {}}},
        {"lbfgs.delta", {"number", "Optimizer", "L-BFGS Delta", "", "none", 0, inf, {}}},
        {"iterations", {"integer", "Method", "Iterations (ADAM, L-BFGS)", "", "count", 0, big, {}}},
        {"dynamic.iterations", {"integer", "Method", "Effective Iterations", "", "count", 0, big, {}}},
        {"dynamic.settle", {"bool", "Clean-up", "Settle After Clean-up", "", "none", 0, 0, {}}},
        {"insert.threshold", {"number", "Insertion", "Insertion Threshold", "W/(m² sr)", "radiance", 0, inf, {}}},
        {"insert.power", {"number", "Insertion", "Inserted Power", "W", "power", 1e-12, inf, {}}},
        {"candidates.count", {"integer", "Insertion", "Candidates Kept", "", "count", 1, big, {}}},
        {"candidates.distance_factor", {"number", "Insertion", "Candidate Distance Factor", "", "none",
                                        1e-12, inf, {}}},
        {"candidates.selection", {"choice", "Insertion", "Selection", "", "none", 0, 0,
                                  {{"roulette", "Roulette Wheel"}, {"best", "Largest Delta"}}}},
        {"candidates.shown", {"integer", "Insertion", "Arrows Shown", "", "count", 0, big, {}}},
        {"max_lights", {"integer", "Method", "Max Lights", "", "count", 1, big, {}}},
        {"color", {"choice", "Effects", "Color", "", "none", 0, 0, autoOnOff}},
        {"shadows", {"choice", "Effects", "Shadows", "", "none", 0, 0, autoOnOff}},
        {"indirect", {"choice", "Effects", "Indirect Light", "", "none", 0, 0, autoOnOff}},
        {"indirect.bounces", {"integer", "Effects", "Most Bounces", "", "count", 0, 10000, {}}},
        {"indirect.samples", {"integer", "Effects", "Indirect Samples", "", "count", 1, 65536, {}}},
        {"indirect.bounce_samples", {"integer", "Effects", "Bounce Samples", "", "count", 1, 65536, {}}},
        {"effects.tolerance", {"number", "Effects", "Tolerance", "", "fraction", 0, 1, {}}},
        {"accumulate", {"choice", "Effects", "Accumulate", "", "none", 0, 0,
                        {{"double", "Double"}, {"float", "Float"}}}},
        {"merge.enabled", {"bool", "Clean-up", "Merge Dim Lights", "", "none", 0, 0, {}}},
        {"merge.threshold", {"number", "Clean-up", "Dim Below", "W", "power", 0, inf, {}}},
        {"merge.range", {"number", "Clean-up", "Merge Range", "m", "length", 0, inf, {}}},
        {"remove.dim", {"bool", "Clean-up", "Remove Dim Lights", "", "none", 0, 0, {}}},
        {"remove.stuck", {"bool", "Clean-up", "Remove Stuck Lights", "", "none", 0, 0, {}}},
        {"remove.stuck_gradient", {"number", "Clean-up", "Stuck Gradient", "", "none", 0, inf, {}}},
        {"remove.out_of_bounds", {"bool", "Clean-up", "Remove Outside Lights", "", "none", 0, 0, {}}},
        {"penalty.height", {"number", "Penalties", "Height Penalty", "", "none", 0, inf, {}}},
        {"penalty.power", {"number", "Penalties", "Power Penalty", "", "none", 0, inf, {}}},
        {"penalty.falloff", {"number", "Penalties", "Penalty Falloff", "m", "length", 0, inf, {}}},
    };
    return table;
}

nlohmann::json bound(double value) { return std::isinf(value) ? nlohmann::json(nullptr) : nlohmann::json(value); }

std::string optionsJson() {
    nlohmann::json options = nlohmann::json::array();
    for (const OptionInfo &info : optionInfos()) {
        const auto found = metas().find(info.name);
        if (found == metas().end()) fail(LO_ERROR_INTERNAL, "option ", info.name, " has no metadata");
        const Meta &meta = found->second;
        nlohmann::json choices = nlohmann::json::array();
        for (const auto &[value, label] : meta.choices) choices.push_back({{"value", value}, {"label", label}});
        const bool numeric = std::strcmp(meta.type, "number") == 0 || std::strcmp(meta.type, "integer") == 0;
        options.push_back({{"name", info.name}, {"type", meta.type}, {"default", info.default_value},
                           {"min", numeric ? bound(meta.min) : nlohmann::json(nullptr)},
                           {"max", numeric ? bound(meta.max) : nlohmann::json(nullptr)},
                           {"unit", meta.unit}, {"quantity", meta.quantity}, {"choices", choices},
                           {"group", meta.group}, {"label", meta.label}, {"help", info.help}});
    }
    return nlohmann::json{{"options", options}}.dump();
}

// 1: the vertex's normal ray meets a surface nearer than this fraction of
// the scene's size; 2: it meets the back of a surface (inside a closed mesh).
constexpr double kGapFraction = 0.01;

bool facesUs(const Scene &scene, const Hit &hit, const glm::vec3 &direction) {
    return glm::dot(scene.rays().faceNormal(hit.triangle), direction) < 0.0f;
}

void unlitTargets(const Scene &scene, uint8_t *reason, float *gap) {
    const double reach = kGapFraction * scene.lengthScale();
    const float offset = float(scene.rayOffset());
    const float far = std::numeric_limits<float>::infinity();
    for (size_t v = 0; v < scene.vertexCount(); ++v) {
        reason[v] = 0;
        gap[v] = 0.0f;
        const glm::vec3 n = scene.normals()[v];
        if (scene.weight()[v] <= 0.0f || n == glm::vec3(0.0f)) continue;
        // A surface lying on this one (0 mm): met by a short ray from just behind it.
        const Hit lying = scene.rays().intersect(scene.positions()[v] - n * offset, n, 0.0f, 2.0f * offset);
        if (lying.found && facesUs(scene, lying, n)) {
            reason[v] = 1;
            continue;
        }
        const Hit hit = scene.rays().intersect(scene.positions()[v] + n * offset, n, 0.0f, far);
        if (!hit.found) continue;
        if (!facesUs(scene, hit, n)) {
            reason[v] = 2;
        } else if (hit.distance < reach) {
            reason[v] = 1;
            gap[v] = hit.distance;
        }
    }
}

}  // namespace

extern "C" {

__attribute__((weak)) lo_status lo_options_json(char *buffer, size_t size, size_t *needed) {
    return guarded(nullptr, [&] {
        requirePointer(needed, "needed");
        const std::string text = optionsJson();
        *needed = text.size() + 1;
        if (!buffer) return;
        if (size < *needed) fail(LO_ERROR_INVALID_ARGUMENT, "buffer too small for the options");
        std::memcpy(buffer, text.c_str(), *needed);
    });
}

__attribute__((weak)) lo_status lo_scene_unlit_targets(lo_scene *scene, const lo_options *, uint8_t *reason,
                                                      float *gap) {
    if (!scene) return LO_ERROR_INVALID_ARGUMENT;
    return guarded(scene->context, [&] {
        requirePointer(reason, "reason");
        requirePointer(gap, "gap");
        unlitTargets(*scene->scene, reason, gap);
    });
}

}  // extern "C"
