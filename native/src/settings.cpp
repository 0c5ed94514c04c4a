#include "settings.h"

#include <charconv>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>

#include "error.h"

namespace lightopt {

namespace {

struct Option {
    OptionInfo info;
    std::function<void(Settings &, const std::string &)> set;
    std::function<std::string(const Settings &)> get;
};

[[noreturn]] void badValue(const std::string &name, const std::string &value,
                           const std::string &expected) {
    fail(LO_ERROR_INVALID_ARGUMENT, "option ", name, ": '", value, "' is not ", expected);
}

// The shortest text that reads back as the same double ("0.15", not
// "0.14999999999999999").
std::string formatDouble(double value) {
    char text[32];
    const auto result = std::to_chars(text, text + sizeof text, value);
    return std::string(text, result.ptr);
}

template <typename Number>
Number parseNumber(const std::string &name, const std::string &text, Number lo, Number hi,
                   const char *kind) {
    Number value{};
    const char *end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    std::ostringstream expected;
    expected << kind << " in [" << lo << ", " << hi << "]";
    if (text.empty() || ec != std::errc() || ptr != end) badValue(name, text, expected.str());
    if constexpr (std::is_floating_point_v<Number>)
        if (!std::isfinite(value)) badValue(name, text, expected.str());
    if (value < lo || value > hi) badValue(name, text, expected.str());
    return value;
}

template <typename Number>
Option number(const char *name, Number Settings::*field, Number lo, Number hi, const char *help) {
    const char *kind = std::is_floating_point_v<Number> ? "a number" : "an integer";
    auto format = [](Number v) {
        if constexpr (std::is_floating_point_v<Number>) return formatDouble(v);
        else return std::to_string(v);
    };
    return {{name, format(Settings{}.*field), help},
            [=](Settings &s, const std::string &text) {
                s.*field = parseNumber<Number>(name, text, lo, hi, kind);
            },
            [=](const Settings &s) { return format(s.*field); }};
}

Option flag(const char *name, bool Settings::*field, const char *help) {
    auto format = [](bool v) { return std::string(v ? "true" : "false"); };
    return {{name, format(Settings{}.*field), help},
            [=](Settings &s, const std::string &text) {
                if (text == "true" || text == "1" || text == "on" || text == "yes")
                    s.*field = true;
                else if (text == "false" || text == "0" || text == "off" || text == "no")
                    s.*field = false;
                else
                    badValue(name, text, "true or false");
            },
            [=](const Settings &s) { return format(s.*field); }};
}

template <typename Enum>
Option choice(const char *name, Enum Settings::*field, std::vector<const char *> names,
              const char *help) {
    std::string expected = "one of";
    for (const char *n : names) expected += std::string(" ") + n;
    return {{name, names[size_t(Settings{}.*field)], help},
            [=](Settings &s, const std::string &text) {
                for (size_t i = 0; i < names.size(); ++i)
                    if (text == names[i]) {
                        s.*field = Enum(i);
                        return;
                    }
                badValue(name, text, expected);
            },
            [=](const Settings &s) { return std::string(names[size_t(s.*field)]); }};
}

const std::vector<Option> &registry() {
    constexpr double inf = std::numeric_limits<double>::infinity();
    constexpr int big = 1 << 30;
    static const std::vector<Option> options = {
        choice("method", &Settings::method, {"dynamic", "adam", "lbfgs"},
               "ADAM Dynamic (insert, optimise, merge, remove) or a fixed-count baseline"),
        number<uint64_t>("seed", &Settings::seed, 0, std::numeric_limits<uint64_t>::max(),
                         "seed of the candidate selection; same seed, same lights"),
        choice("up", &Settings::up, {"x", "y", "z"},
               "the up axis, for the height penalty (glTF: y, Blender: z)"),
        number("adam.step", &Settings::adam_step, 1e-12, inf, "ADAM step size"),
        number("adam.iterations", &Settings::adam_iterations, 0, big,
               "ADAM iterations of phase 2 in each effective iteration"),
        number("adam.beta1", &Settings::adam_beta1, 0.0, 0.999999, "ADAM first-moment decay"),
        number("adam.beta2", &Settings::adam_beta2, 0.0, 0.999999999,
               "ADAM second-moment decay"),
        number("adam.epsilon", &Settings::adam_epsilon, 1e-300, 1.0,
               "ADAM epsilon, on the gradient times adam.step (scale-free)"),
        choice("adam.schedule", &Settings::adam_schedule, {"constant", "cosine"},
               "ADAM step schedule in each phase: constant, or cosine-annealed (SGDR)"),
        number("adam.final_step", &Settings::adam_final_step, 0.0, 1.0,
               "with the cosine schedule, the last step as a fraction of adam.step"),
        flag("adam.keep_moments", &Settings::adam_keep_moments,
             "keep ADAM's moments across effective iterations instead of resetting them"),
        number("lbfgs.step", &Settings::lbfgs_step, 1e-12, inf,
               "length of L-BFGS's first step"),
        number("lbfgs.iterations", &Settings::lbfgs_iterations, 1, big,
               "L-BFGS iterations of phase 1 (the new light's power)"),
        number("lbfgs.memory", &Settings::lbfgs_memory, 1, 1000, "L-BFGS history size m"),
        number("lbfgs.max_linesearch", &Settings::lbfgs_max_linesearch, 1, 1000,
               "most line-search steps per L-BFGS iteration"),
        number("lbfgs.epsilon", &Settings::lbfgs_epsilon, 0.0, inf,
               "L-BFGS stops when the gradient norm falls below this"),
        number("lbfgs.delta", &Settings::lbfgs_delta, 0.0, inf,
               "L-BFGS stops when the objective improves by less than this"),
        number("iterations", &Settings::iterations, 0, big,
               "iterations of the baselines (method adam or lbfgs)"),
        number("dynamic.iterations", &Settings::effective_iterations, 0, big,
               "most effective iterations (insert, phase 1, phase 2, clean-up)"),
        flag("dynamic.settle", &Settings::settle,
             "run phase 2 again after a clean-up that merged or removed lights"),
        number("insert.threshold", &Settings::insert_threshold, 0.0, inf,
               "weighted radiance difference a vertex needs to become a candidate"),
        number("insert.power", &Settings::insert_power, 1e-12, inf,
               "power of a newly inserted light, W"),
        number("candidates.count", &Settings::candidate_count, 1, big,
               "most candidates kept (the min-heap's size)"),
        number("candidates.distance_factor", &Settings::candidate_distance_factor, 1e-12, inf,
               "C of eq. 3.4: how far along the normal a candidate light sits"),
        choice("candidates.selection", &Settings::selection, {"roulette", "best"},
               "roulette wheel (probability proportional to delta) or the largest delta"),
        number("candidates.shown", &Settings::candidates_shown, 0, big,
               "candidates sampled for display (plus the selected one)"),
        number("max_lights", &Settings::max_lights, 1, big, "most lights a run may hold"),
        choice("color", &Settings::color, {"auto", "on", "off"},
               "optimise the lights' colour in phase 2; auto: only when the target has colour"),
        choice("shadows", &Settings::shadows, {"auto", "on", "off"},
               "shadows of the direct light; auto: no shadow ray where nothing can block it "
               "or where it changes less than effects.tolerance"),
        choice("indirect", &Settings::indirect, {"auto", "on", "off"},
               "light reflected between surfaces; auto: as many bounces as effects.tolerance asks "
               "for, up to indirect.bounces; on: exactly indirect.bounces"),
        number("indirect.bounces", &Settings::indirect_bounces, 0, 10000,
               "most bounces of indirect light; 0 for direct light only"),
        number("indirect.samples", &Settings::indirect_samples, 1, 1 << 16,
               "directions per vertex of the last bounce into each vertex (traced once per scene)"),
        number("indirect.bounce_samples", &Settings::indirect_bounce_samples, 1, 1 << 16,
               "directions per vertex of the bounces before the last (smooth light needs few); "
               "at or above indirect.samples, the same directions serve both"),
        number("effects.tolerance", &Settings::effects_tolerance, 0.0, 1.0,
               "what a skipped effect may change: the bounces not simulated carry at most this "
               "fraction of the brightest direct radiance, the shadow rays not traced change "
               "a vertex by at most this fraction of the largest target radiance"),
        choice("accumulate", &Settings::accumulate, {"double", "float"},
               "type of the gradient's sums over vertices (float: faster, less exact)"),
        flag("merge.enabled", &Settings::merge, "merge dim lights into bright ones"),
        number("merge.threshold", &Settings::merge_threshold, 0.0, inf,
               "lights below this power (W) are dim"),
        number("merge.range", &Settings::merge_range, 0.0, inf,
               "most distance of a merge, m; 0 for any distance"),
        flag("remove.dim", &Settings::remove_dim,
             "remove lights at or below the insertion power"),
        flag("remove.stuck", &Settings::remove_stuck,
             "remove lights whose derivatives vanish (stuck inside geometry)"),
        number("remove.stuck_gradient", &Settings::stuck_gradient, 0.0, inf,
               "relative derivative below which a light counts as stuck"),
        flag("remove.out_of_bounds", &Settings::remove_out_of_bounds,
             "remove lights outside the scene's bounding box"),
        number("penalty.height", &Settings::height_penalty, 0.0, inf,
               "alpha of the same-height penalty"),
        number("penalty.power", &Settings::power_penalty, 0.0, inf,
               "alpha of the same-power penalty"),
        number("penalty.falloff", &Settings::penalty_falloff, 0.0, inf,
               "horizontal distance (m) over which a pair's penalty fades; 0 for none"),
    };
    return options;
}

const Option &find(const std::string &name) {
    for (const Option &option : registry())
        if (option.info.name == name) return option;
    fail(LO_ERROR_INVALID_ARGUMENT, "unknown option '", name, "'");
}

}  // namespace

const std::vector<OptionInfo> &optionInfos() {
    static const std::vector<OptionInfo> infos = [] {
        std::vector<OptionInfo> out;
        for (const Option &option : registry()) out.push_back(option.info);
        return out;
    }();
    return infos;
}

void setOption(Settings &settings, const std::string &name, const std::string &value) {
    find(name).set(settings, value);
}

std::string getOption(const Settings &settings, const std::string &name) {
    return find(name).get(settings);
}

const char *methodName(Method method) {
    switch (method) {
    case Method::Dynamic: return "dynamic";
    case Method::Adam: return "adam";
    case Method::Lbfgs: return "lbfgs";
    }
    return "?";
}

}  // namespace lightopt
