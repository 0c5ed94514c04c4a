// Every setting of the solver in one plain struct (in the style of LBFGS++'s
// parameter classes), with the thesis's values as defaults. The registry in
// settings.cpp gives each field a name, a range and a help text; the C ABI,
// the CLI flags and the add-on's panel are all made from it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace lightopt {

enum class Method { Dynamic, Adam, Lbfgs };
enum class Selection { Roulette, Best };
enum class Schedule { Constant, Cosine };
enum class Axis { X = 0, Y = 1, Z = 2 };
// An effect the solver may simulate: decided by the effects plan (Auto) or
// forced by the user.
enum class Toggle { Auto, On, Off };
// The type of the gradient's sums over vertices (radiance/direct.h): float
// trades accuracy for speed.
enum class Precision { Double, Float };
// What the light-level and length settings are measured in (setting_units.h):
// the scene's own scale (Relative) or the thesis's metres and watts (Thesis).
enum class Preset { Relative, Thesis };
// The light types ADAM Dynamic may insert (dynamic/light_types.h).
enum class LightTypes { Point, Spot, Area, PointSpot, PointArea, SpotArea, All };
// The power a new light starts at: the candidate's (eq. 3.4), or the power
// that minimises the objective with every other light held (insertion.h).
enum class InsertPower { Candidate, Fit };
// The run's last step (dynamic/level.h): every light's power scaled so that
// the targets' mean is met, or least squares' powers as they are.
enum class Level { Mean, Off };
// Whose lookup of an IES profile lightopt models (radiance/lights/ies.h):
// Cycles 5.x's, 4.x's or 3.x's, which differ at the ends of its angles.
enum class IesInterpolation { Cycles5, Cycles4, Cycles3 };

// The units a run measures its settings in; resolveUnits (setting_units.h)
// fills them. Identity for the thesis preset.
struct SettingUnits {
    double length = 1.0;    // m
    double radiance = 1.0;  // W/(m² sr)
    double power = 1.0;     // W
    double objective = 1.0; // of phi: the dark objective phi_0 (relative) or 1 (thesis)
    bool resolved = false;  // the settings holding these are absolute
};

struct Settings {
    Method method = Method::Dynamic;
    uint64_t seed = 1;
    Axis up = Axis::Y;  // glTF's convention; the add-on passes z
    Preset preset = Preset::Relative;
    // Not an option: what a run resolved the settings in (all 1 before).
    SettingUnits units;

    // ADAM (thesis 2.2.2; beta as in Kingma and Ba)
    double adam_step = 0.15;
    int adam_iterations = 80;  // phase 2 of each effective iteration
    double adam_beta1 = 0.9;
    double adam_beta2 = 0.999;
    // On the gradient times adam_step, so that it is scale-free: Kingma and
    // Ba's 1e-8 on the gradient at the default step of 0.15.
    double adam_epsilon = 1.5e-9;
    bool adam_keep_moments = false;  // the "warm restart" of thesis 4.2.2
    // Constant, as in the thesis, or annealed along half a cosine to
    // adam_final_step * adam_step over each ADAM phase (Loshchilov and Hutter's
    // SGDR, which the thesis cites for 4.2.2): large steps to move, small ones
    // to land.
    Schedule adam_schedule = Schedule::Constant;
    double adam_final_step = 0.05;

    // L-BFGS (thesis 2.2.3, through LBFGS++)
    double lbfgs_step = 0.15;  // length of the first step
    int lbfgs_iterations = 5;  // phase 1 of each effective iteration
    int lbfgs_memory = 10;
    int lbfgs_max_linesearch = 15;
    double lbfgs_epsilon = 1e-6;
    double lbfgs_delta = 1e-6;

    // The baselines (method adam or lbfgs) run this many iterations, from a
    // starting grid of lights of this power each (power units; light_grid.h).
    int iterations = 160;
    double grid_power = 0.5;

    // ADAM Dynamic (thesis 3.1-3.4). 30, not 10: a run's clean-up merges and
    // removes many of the lights it tries (dim ones beside a table merge into
    // the lamp above it), so 10 iterations left a third of the living room's
    // runs at 4 lamps that lit the sofa more than the table (24% under); by
    // 30 the lamp set has settled (docs/RESULTS.md, the living room).
    int effective_iterations = 30;
    // Run phase 2 once more when the clean-up merged or removed lights, so each
    // checkpoint is optimised for its light count.
    bool settle = false;
    // After the last effective iteration: this many iterations of L-BFGS-B on
    // every free parameter of the best checkpoint's lights (0: none).
    int polish_iterations = 0;
    // Lights inserted per effective iteration, from candidates whose lights
    // lie at least insert_separation (length) apart (candidates.h).
    int insert_count = 1;
    double insert_separation = 1.0;
    InsertPower insert_power_rule = InsertPower::Candidate;
    // In the preset's units (setting_units.h): the thesis's numbers.
    double insert_threshold = 0.15;  // weighted radiance difference
    double insert_power = 3.14;      // power
    int candidate_count = 2048;
    double candidate_distance_factor = 12.566370614359172;  // C = 4 pi, eq. 3.4
    Selection selection = Selection::Roulette;
    int candidates_shown = 100;
    int max_lights = 256;
    // Weighted target vertices no light can reach (free_space.h) stay in the
    // objective; by default they are left out, so that the lights are not
    // pulled toward the bottom of a sofa standing on the floor.
    bool keep_unlit_targets = false;
    // Length in scene units (m) between target samples (target_samples.h); 0
    // = the mesh's vertices, as the thesis's per-vertex model.
    double target_spacing = 0.0;
    // The uniformity goal U0 = Emin/Emean over the weighted targets
    // (uniformity.h); 0 = none. Its weight is on the dark objective phi_0.
    double uniformity_goal = 0.0;
    double uniformity_weight = 1.0;
    // The result's powers scaled together so that the mean of achieved /
    // target is 1 (the maintained average a lighting designer specifies);
    // Off: the thesis's least squares.
    Level level = Level::Mean;
    Toggle color = Toggle::Auto;  // optimise colour in phase 2 (effects.h)
    // What a new light may be, and the shape of new spots and area lights.
    LightTypes light_types = LightTypes::Point;
    double spot_size = 0.7853981633974483;  // rad, the full cone (Blender's default 45 degrees)
    double spot_blend = 0.15;
    double area_size = 0.25;  // length: a new area light's side
    // Length: the least distance from a light (a candidate, an optimiser's
    // step, a merge) to any surface, and so the narrowest slot a lit face may
    // lie in (free_space.h). 0.15 length units, 13 cm in a 5 x 4 m room: a
    // lamp nearer a surface than its vertices are apart makes a hot spot the
    // vertex model cannot see, and its bounce is then misjudged (a lamp 4 cm
    // above a floor of 0.5 m cells: the coffee table 5-20% darker in Cycles
    // than in the model; at 13 cm within 2.2%, docs/RESULTS.md).
    double light_clearance = 0.15;

    // Effects the objective simulates (effects.h), and the accuracy asked for.
    // The defaults keep the bounces past the plan's below 1% of the brightest
    // direct light. Issue 16's three changes to the indirect light, measured
    // against Cycles on the furnished L-shaped room and a floor of the
    // multi-floor office (docs/RESULTS.md): 512 gather directions, not 128;
    // the source average (radiance/source_average.h), which takes the office
    // with lamps 0.1 m under its ceiling from 53% to 19% RMS; 128 bounce
    // directions at concave edges (radiance/transport.h), which take the
    // room's 99th percentile from 10.9-12.0% to 7.9-10.4%. Together they cost 1.85
    // times the time per evaluation of the old defaults' settings
    // (bench_indirect, 100k vertices).
    Toggle shadows = Toggle::Auto;
    Toggle indirect = Toggle::Auto;
    int indirect_bounces = 64;         // the most; exactly this many when forced on
    int indirect_samples = 512;        // directions per vertex of the last gather
    int indirect_bounce_samples = 16;  // of the bounces before it (radiance/indirect.h)
    int indirect_edge_samples = 128;   // of those at vertices on a concave edge (radiance/transport.h)
    int indirect_gather_cuts = 1;      // the last gather's points: each triangle cut n times per edge
    bool indirect_source_average = true;  // the bounces start from the direct light averaged over triangles
    double effects_tolerance = 1e-2;
    // Soft shadows of area lights: one point per this solid angle (sr) the
    // light spans at its nearest target, at most area_points_per_axis^2
    // points (radiance/lights/area.h, direct.h).
    double area_solid_angle = 0.02;
    int area_points_per_axis = 8;

    // Accuracy against speed
    Precision accumulate = Precision::Double;

    // Light types
    IesInterpolation ies_interpolation = IesInterpolation::Cycles4;  // the add-on passes its Blender's

    // Clean-up (thesis 3.4)
    bool merge = true;
    double merge_threshold = 10.0;  // power: lights below it are dim
    // Length; 0 = any distance. The thesis leaves it to the user; 1 m keeps
    // lights that serve different targets from being merged into one.
    double merge_range = 1.0;
    bool remove_dim = true;         // at or below insert_power
    bool remove_stuck = true;
    double stuck_gradient = 1e-7;
    bool remove_out_of_bounds = true;

    // Soft constraints (thesis 3.5): alpha of alpha/2 sum_{i<j} (a_i - a_j)^2,
    // in objective units per squared length or power unit (setting_units.h).
    double height_penalty = 0.0;
    double power_penalty = 0.0;
    double penalty_falloff = 0.0;  // length; 0 = every pair counts fully

    // Lighting-design limits (issue 13). Absolute, whatever the preset: a
    // luminaire hangs so many metres off its ceiling and draws so many watts.
    double mounting_hang = 0.1;  // m off a mounting surface (mounting.h)
    double power_min = 0.0;      // W, every light the run may change the power of
    double power_max = 0.0;      // W; 0 = no limit (lamp_limits.h)
    // Added to the objective per light, as a fraction of phi_0: the run's
    // result is the checkpoint of least phi / phi_0 + cost * lights.
    double light_cost = 0.0;
};

struct ChoiceInfo {
    std::string value, label;
};

// What a panel, a CLI or a script needs to show and check an option.
struct OptionInfo {
    std::string name;
    std::string default_value;
    std::string help;
    std::string type;      // number, integer, bool, choice, seed (unsigned 64-bit, as text)
    std::string unit;      // display unit: "W", "m", "" ...
    std::string quantity;  // power, length, radiance, fraction, count, none
    std::optional<double> min, max;  // for number and integer; max empty when unbounded
    std::vector<ChoiceInfo> choices;
    std::string group, label;  // US English
};

const std::vector<OptionInfo> &optionInfos();
// Throws Error naming the option and the value when the name is unknown or
// the value does not parse or is out of range.
void setOption(Settings &settings, const std::string &name, const std::string &value);
std::string getOption(const Settings &settings, const std::string &name);

const char *methodName(Method method);

}  // namespace lightopt
