#include "settings.h"

#include <charconv>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>

#include "error.h"
#include "light.h"

namespace lightopt {

namespace {

struct Option {
    OptionInfo info;
    std::function<void(Settings &, const std::string &)> set;
    std::function<std::string(const Settings &)> get;
};

// How an option is shown: label and group, and the unit of its numbers.
struct Display {
    const char *label;
    const char *group;
    const char *quantity = "none";
    const char *unit = "";
};

OptionInfo describe(const char *name, std::string default_value, const char *help, const char *type,
                    const Display &display) {
    return {.name = name,
            .default_value = std::move(default_value),
            .help = help,
            .type = type,
            .unit = display.unit,
            .quantity = display.quantity,
            .group = display.group,
            .label = display.label};
}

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
Option number(const char *name, Number Settings::*field, Number lo, Number hi, const Display &display,
              const char *help) {
    constexpr bool real = std::is_floating_point_v<Number>;
    constexpr bool seed = std::is_same_v<Number, uint64_t>;
    const char *kind = real ? "a number" : "an integer";
    auto format = [](Number v) {
        if constexpr (real) return formatDouble(v);
        else return std::to_string(v);
    };
    OptionInfo info = describe(name, format(Settings{}.*field), help,
                               real ? "number" : seed ? "seed" : "integer", display);
    if constexpr (!seed) {
        info.min = double(lo);
        if (double(hi) < std::numeric_limits<double>::infinity() && hi != Number(1 << 30)) info.max = double(hi);
    }
    return {std::move(info),
            [=](Settings &s, const std::string &text) {
                s.*field = parseNumber<Number>(name, text, lo, hi, kind);
            },
            [=](const Settings &s) { return format(s.*field); }};
}

Option flag(const char *name, bool Settings::*field, const Display &display, const char *help) {
    auto format = [](bool v) { return std::string(v ? "true" : "false"); };
    return {describe(name, format(Settings{}.*field), help, "bool", display),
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

// choices: value and label of each enumerator, in the enum's order.
template <typename Enum>
Option choice(const char *name, Enum Settings::*field, std::vector<ChoiceInfo> choices,
              const Display &display, const char *help) {
    std::string expected = "one of";
    for (const ChoiceInfo &c : choices) expected += " " + c.value;
    OptionInfo info = describe(name, choices[size_t(Settings{}.*field)].value, help, "choice", display);
    info.choices = choices;
    return {std::move(info),
            [=](Settings &s, const std::string &text) {
                for (size_t i = 0; i < choices.size(); ++i)
                    if (text == choices[i].value) {
                        s.*field = Enum(i);
                        return;
                    }
                badValue(name, text, expected);
            },
            [=](const Settings &s) { return choices[size_t(s.*field)].value; }};
}

const std::vector<ChoiceInfo> kAutoOnOff = {{"auto", "Auto"}, {"on", "On"}, {"off", "Off"}};

const std::vector<Option> &registry() {
    constexpr double inf = std::numeric_limits<double>::infinity();
    constexpr int big = 1 << 30;
    static const std::vector<Option> options = {
        choice("method", &Settings::method,
               {{"dynamic", "ADAM Dynamic"}, {"adam", "ADAM"}, {"lbfgs", "L-BFGS"}},
               {"Method", "Method"},
               "ADAM Dynamic adds lights where light is missing, optimizes them, and merges and "
               "removes the ones it does not need; ADAM and L-BFGS optimize a fixed set of lights"),
        choice("preset", &Settings::preset,
               {{"relative", "Relative to the Scene"}, {"thesis", "Thesis (Absolute)"}},
               {"Setting Units", "Method"},
               "what light levels, powers and lengths of the settings are measured in: relative: "
               "the scene's largest weighted target, that times the length unit squared, and an "
               "eighth of the scene's diagonal, so the defaults suit any scale and light level; "
               "thesis: W/(m² sr), W and m, the thesis's absolute numbers"),
        number<uint64_t>("seed", &Settings::seed, 0, std::numeric_limits<uint64_t>::max(),
                         {"Seed", "Method", "count"},
                         "seed of the candidate selection; the same seed gives the same lights"),
        choice("up", &Settings::up, {{"x", "X"}, {"y", "Y"}, {"z", "Z"}}, {"Up Axis", "Scene"},
               "the up axis, for the same-height penalty and the starting grid (glTF: Y, Blender: Z)"),
        number("iterations", &Settings::iterations, 0, big, {"Iterations", "Method", "count"},
               "iterations of ADAM or L-BFGS when they run alone"),
        number("grid.power", &Settings::grid_power, 0.0, inf, {"Grid Power", "Method", "fraction"},
               "power of each light of a starting grid for ADAM or L-BFGS, in power units (thesis "
               "preset: W)"),
        number("adam.step", &Settings::adam_step, 1e-12, inf, {"ADAM Step", "ADAM"},
               "how far ADAM moves the lights per iteration, in the setting units (position: "
               "length units, power: the square root of power units)"),
        number("adam.iterations", &Settings::adam_iterations, 0, big, {"ADAM Iterations", "ADAM", "count"},
               "ADAM iterations that optimize every light after each new light (phase 2)"),
        number("adam.beta1", &Settings::adam_beta1, 0.0, 0.999999, {"ADAM Beta 1", "ADAM", "fraction"},
               "ADAM first-moment decay"),
        number("adam.beta2", &Settings::adam_beta2, 0.0, 0.999999999, {"ADAM Beta 2", "ADAM", "fraction"},
               "ADAM second-moment decay"),
        number("adam.epsilon", &Settings::adam_epsilon, 1e-300, 1.0, {"ADAM Epsilon", "ADAM"},
               "ADAM epsilon, on the gradient times adam.step (scale-free)"),
        choice("adam.schedule", &Settings::adam_schedule, {{"constant", "Constant"}, {"cosine", "Cosine"}},
               {"ADAM Schedule", "ADAM"},
               "ADAM step schedule in each phase: constant, or cosine-annealed (large steps to move, "
               "small ones to land)"),
        number("adam.final_step", &Settings::adam_final_step, 0.0, 1.0,
               {"ADAM Final Step", "ADAM", "fraction"},
               "with the cosine schedule, the last step as a fraction of adam.step"),
        flag("adam.keep_moments", &Settings::adam_keep_moments, {"Keep ADAM Moments", "ADAM"},
             "keep ADAM's momentum across new lights instead of resetting it"),
        number("lbfgs.step", &Settings::lbfgs_step, 1e-12, inf, {"L-BFGS Step", "L-BFGS"},
               "length of L-BFGS's first step, in the setting units (as adam.step)"),
        number("lbfgs.iterations", &Settings::lbfgs_iterations, 1, big,
               {"L-BFGS Iterations", "L-BFGS", "count"},
               "L-BFGS iterations that set a new light's power (phase 1)"),
        number("lbfgs.memory", &Settings::lbfgs_memory, 1, 1000, {"L-BFGS Memory", "L-BFGS", "count"},
               "L-BFGS history size m"),
        number("lbfgs.max_linesearch", &Settings::lbfgs_max_linesearch, 1, 1000,
               {"L-BFGS Line Search Steps", "L-BFGS", "count"}, "most line-search steps per L-BFGS iteration"),
        number("lbfgs.epsilon", &Settings::lbfgs_epsilon, 0.0, inf, {"L-BFGS Epsilon", "L-BFGS"},
               "L-BFGS stops when the gradient norm of the normalized objective falls below this"),
        number("lbfgs.delta", &Settings::lbfgs_delta, 0.0, inf, {"L-BFGS Delta", "L-BFGS", "fraction"},
               "L-BFGS stops when the normalized objective improves by less than this"),
        number("dynamic.iterations", &Settings::effective_iterations, 0, big,
               {"Effective Iterations", "ADAM Dynamic", "count"},
               "most new lights to try, one per effective iteration (insert, optimize, clean up)"),
        flag("dynamic.settle", &Settings::settle, {"Settle After Clean-up", "ADAM Dynamic"},
             "optimize every light again after a clean-up that merged or removed lights"),
        number("dynamic.polish", &Settings::polish_iterations, 0, big,
               {"Polish Iterations", "ADAM Dynamic", "count"},
               "after the last effective iteration, L-BFGS-B iterations on every free parameter of "
               "the best lights found (position, power, colour in its box); 0 for none"),
        number("max_lights", &Settings::max_lights, 1, big, {"Most Lights", "ADAM Dynamic", "count"},
               "most lights a run may hold"),
        number("insert.threshold", &Settings::insert_threshold, 0.0, inf,
               {"Insertion Threshold", "Insertion", "fraction"},
               "how much light a target vertex must miss (weighted, mean of the channels) to get a "
               "light of its own, as a fraction of the largest weighted target (thesis preset: in "
               "W/(m² sr)); higher: fewer lights"),
        number("insert.power", &Settings::insert_power, 1e-12, inf,
               {"Insertion Power", "Insertion", "fraction"},
               "power of a new light in power units (thesis preset: W), which sets how far from its "
               "vertex it is placed (eq. 3.4); a light placed nearer starts dimmer"),
        number("insert.count", &Settings::insert_count, 1, big, {"Lights per Iteration", "Insertion", "count"},
               "new lights per effective iteration: the selected candidate and, by the same "
               "selection, others whose lights lie insert.separation or farther from those chosen"),
        number("insert.separation", &Settings::insert_separation, 0.0, inf,
               {"Insertion Separation", "Insertion", "fraction"},
               "least distance between the lights inserted in one effective iteration, in length "
               "units (thesis preset: m)"),
        choice("insert.power_rule", &Settings::insert_power_rule,
               {{"candidate", "Candidate's"}, {"fit", "Least Squares"}}, {"Insertion Power Rule", "Insertion"},
               "the power a new light starts at: candidate: the candidate's (eq. 3.4); fit: the one "
               "that minimizes the objective with every other light held, so an insertion never "
               "raises it"),
        number("candidates.count", &Settings::candidate_count, 1, big,
               {"Candidates", "Insertion", "count"}, "most candidate vertices kept"),
        number("candidates.distance_factor", &Settings::candidate_distance_factor, 1e-12, inf,
               {"Distance Factor", "Insertion"},
               "C of eq. 3.4: a new light gives its vertex 1/C of the light it misses"),
        choice("candidates.selection", &Settings::selection, {{"roulette", "Roulette"}, {"best", "Best"}},
               {"Candidate Selection", "Insertion"},
               "roulette wheel (chance proportional to the missing light) or always the vertex "
               "missing most"),
        number("candidates.shown", &Settings::candidates_shown, 0, big,
               {"Candidates Shown", "Insertion", "count"}, "candidates drawn as arrows (plus the selected one)"),
        choice("light.types", &Settings::light_types,
               {{"point", "Point"},
                {"spot", "Spot"},
                {"area", "Area"},
                {"point+spot", "Point and Spot"},
                {"point+area", "Point and Area"},
                {"spot+area", "Spot and Area"},
                {"point+spot+area", "Point, Spot and Area"}},
               {"Light Types", "Insertion"},
               "the types a new light may have: of these, it takes the one whose placement lowers the "
               "objective most (a point along its vertex's normal, a spot above the vertex aimed at it, "
               "an area light facing it from the ceiling above)"),
        number("light.spot_size", &Settings::spot_size, 1e-3, 3.141592653589793, {"Spot Size", "Insertion"},
               "full cone angle of a new spot, in radians (Blender's spot_size)"),
        number("light.spot_blend", &Settings::spot_blend, 0.0, 1.0, {"Spot Blend", "Insertion", "fraction"},
               "soft edge of a new spot's cone (Blender's spot_blend)"),
        number("light.area_size", &Settings::area_size, 1e-9, inf, {"Area Light Size", "Insertion", "fraction"},
               "side of a new (square) area light, in length units (thesis preset: m)"),
        number("lights.clearance", &Settings::light_clearance, 0.0, inf,
               {"Clearance", "Insertion", "fraction"},
               "least distance from a light to any surface, in length units (thesis preset: m): no "
               "light is placed or moved nearer (lights hung off marked ceilings and walls: at most "
               "mounting.hang), and a target face in a slot narrower than twice this counts as one "
               "no light can reach"),
        flag("targets.keep_unlit", &Settings::keep_unlit_targets, {"Keep Unlightable Targets", "Targets"},
             "keep target vertices that no light can reach (faces lying on another surface, faces "
             "inside closed objects) in the objective; by default they are left out"),
        number("targets.spacing", &Settings::target_spacing, 0.0, inf,
               {"Target Resolution", "Targets", "length", "m"},
               "distance between the sample points at which target and light are compared, spread "
               "over the surfaces with the painted target interpolated, so a low-poly mesh is "
               "lit as finely as a dense one (scene units: m); 0 for the mesh's vertices"),
        number("uniformity.goal", &Settings::uniformity_goal, 0.0, 1.0,
               {"Uniformity Goal", "Targets", "fraction"},
               "the least uniformity U0 = Emin/Emean over the weighted targets, each measured as "
               "the share of its own target it gets (EN 12464-1 asks 0.4 to 0.7 of a task area); "
               "0 for none"),
        number("uniformity.weight", &Settings::uniformity_weight, 0.0, inf,
               {"Uniformity Weight", "Targets", "fraction"},
               "cost of missing the uniformity goal: weight x (goal - U0)^2, on the dark scene's "
               "objective"),
        choice("level", &Settings::level, {{"mean", "Mean on Target"}, {"off", "Least Squares"}},
               {"Level", "Targets"},
               "the last step of a run: mean: every lamp the run may change dimmed or brightened by one "
               "factor, so that the targets get in all the light that was painted on them (achieved "
               "over target, summed by area: a table painted 300 lx counts three times a sofa painted "
               "100 lx; as lighting designers specify a maintained average); off: the "
               "powers least squares found, which leave a surface that cannot be lit evenly below "
               "its target on average"),
        choice("color", &Settings::color, kAutoOnOff, {"Color", "Effects"},
               "optimize the lights' color; auto: only when the target has color"),
        choice("shadows", &Settings::shadows, kAutoOnOff, {"Shadows", "Effects"},
               "shadows of the direct light; auto: no shadow ray where nothing can block it "
               "or where it changes less than effects.tolerance"),
        choice("indirect", &Settings::indirect, kAutoOnOff, {"Indirect Light", "Effects"},
               "light reflected between surfaces; auto: as many bounces as effects.tolerance asks "
               "for, up to indirect.bounces; on: exactly indirect.bounces"),
        number("indirect.bounces", &Settings::indirect_bounces, 0, 10000, {"Most Bounces", "Effects", "count"},
               "most bounces of indirect light; 0 for direct light only"),
        number("indirect.samples", &Settings::indirect_samples, 1, 1 << 16,
               {"Indirect Samples", "Effects", "count"},
               "directions per vertex of the last bounce into each vertex (traced once per scene)"),
        number("indirect.bounce_samples", &Settings::indirect_bounce_samples, 1, 1 << 16,
               {"Bounce Samples", "Effects", "count"},
               "directions per vertex of the bounces before the last (smooth light needs few); "
               "at or above indirect.samples, the same directions serve both"),
        number("indirect.edge_samples", &Settings::indirect_edge_samples, 1, 1 << 16,
               {"Edge Samples", "Effects", "count"},
               "directions per vertex of the bounces before the last at vertices on a concave edge "
               "(a wall at the floor, a leg on the floor), which read the face across the edge at "
               "their own position; at most indirect.samples, at or below indirect.bounce_samples "
               "none are added"),
        number("indirect.gather_cuts", &Settings::indirect_gather_cuts, 1, 8,
               {"Gather Cuts", "Effects", "count"},
               "the last bounce reads the direct light at the points of every triangle cut this "
               "many times per edge (1: at the mesh's vertices), so that shadow edges and hot "
               "spots between vertices reach it; pays with indirect.samples 1024 and more"),
        flag("indirect.source_average", &Settings::indirect_source_average, {"Source Average", "Effects"},
             "the bounces start from each vertex's direct light averaged over its triangles (read at "
             "their centroids as well), not from the light at the vertex alone, so that the light a "
             "surface reflects keeps what falls between its vertices"),
        number("effects.tolerance", &Settings::effects_tolerance, 0.0, 1.0,
               {"Effects Tolerance", "Effects", "fraction"},
               "what a skipped effect may change: the bounces not simulated carry at most this "
               "fraction of the brightest direct radiance, the shadow rays not traced change "
               "a vertex by at most this fraction of the largest target radiance"),
        number("shadows.area_solid_angle", &Settings::area_solid_angle, 1e-6, 6.283185307179586,
               {"Area Light Solid Angle per Point", "Effects"},
               "an area light is traced from one point per this solid angle (sr) it spans at its nearest "
               "target, so its soft shadow is as fine as it is seen"),
        number("shadows.area_points", &Settings::area_points_per_axis, 1, 64,
               {"Area Light Points per Side", "Effects", "count"},
               "most points along each side of an area light (n x n in all)"),
        choice("accumulate", &Settings::accumulate, {{"double", "Double"}, {"float", "Float"}},
               {"Accumulate In", "Effects"}, "type of the gradient's sums over vertices (float: faster, less exact)"),
        choice("ies.interpolation", &Settings::ies_interpolation,
               {{"cycles5", "Cycles 5.x"}, {"cycles4", "Cycles 4.x"}, {"cycles3", "Cycles 3.x"}},
               {"IES Interpolation", "Effects"},
               "whose lookup of an IES profile to model: Cycles 5.x's, 4.x's or 3.x's (they differ "
               "near the ends of the profile's angles); the add-on picks the running Blender's"),
        flag("merge.enabled", &Settings::merge, {"Merge", "Clean-up"}, "merge dim lights into bright ones"),
        number("merge.threshold", &Settings::merge_threshold, 0.0, inf,
               {"Merge Threshold", "Clean-up", "fraction"},
               "lights below this power are merged into a bright one nearby, in power units "
               "(thesis preset: W)"),
        number("merge.range", &Settings::merge_range, 0.0, inf, {"Merge Range", "Clean-up", "fraction"},
               "most distance of a merge, in length units (thesis preset: m); 0 for any distance"),
        flag("remove.dim", &Settings::remove_dim, {"Remove Dim Lights", "Clean-up"},
             "remove lights that give no target vertex as much as the insertion threshold (thesis "
             "preset: lights at or below the insertion power)"),
        flag("remove.stuck", &Settings::remove_stuck, {"Remove Stuck Lights", "Clean-up"},
             "remove lights whose changes change nothing"),
        number("remove.stuck_gradient", &Settings::stuck_gradient, 0.0, inf,
               {"Stuck Gradient", "Clean-up", "fraction"},
               "relative derivative below which a light counts as stuck"),
        flag("remove.out_of_bounds", &Settings::remove_out_of_bounds, {"Remove Lights Outside", "Clean-up"},
             "remove lights outside free space (inside objects, outside the scene) or lighting "
             "nothing after each clean-up; a result never holds one either way"),
        number("penalty.height", &Settings::height_penalty, 0.0, inf,
               {"Same Height", "Constraints", "fraction"},
               "how strongly lights are pulled to the same height: two lights one length unit apart in "
               "height cost this half of the dark scene's objective (thesis preset: per m², on phi)"),
        number("penalty.power", &Settings::power_penalty, 0.0, inf, {"Same Power", "Constraints", "fraction"},
               "how strongly lights are pulled to the same power: two lights one power unit apart cost "
               "this half of the dark scene's objective (thesis preset: per W², on phi)"),
        number("penalty.falloff", &Settings::penalty_falloff, 0.0, inf,
               {"Penalty Falloff", "Constraints", "fraction"},
               "horizontal distance over which a pair's pull fades, in length units (thesis preset: "
               "m); 0 for none"),
        number("mounting.hang", &Settings::mounting_hang, 0.0, inf,
               {"Hang Distance", "Constraints", "length", "m"},
               "how far lights hang off the surfaces marked as ceiling or wall, along their normal, m"),
        number("power.min", &Settings::power_min, 0.0, kMaxLightPower,
               {"Least Power", "Constraints", "power", "W"},
               "least power of every light whose power the run may change, W"),
        number("power.max", &Settings::power_max, 0.0, kMaxLightPower,
               {"Most Power", "Constraints", "power", "W"},
               "most power of every light whose power the run may change, W; 0 for no limit"),
        number("lights.cost", &Settings::light_cost, 0.0, inf, {"Cost per Light", "Constraints", "fraction"},
               "added to the normalized objective per light: the result is the checkpoint of least "
               "objective plus this times its light count (0.01: a light must improve the fit by 1% "
               "of the dark scene to be worth keeping)"),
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
