// The objective of the view-independent framework (thesis 2.4.2):
//
//   phi = 1/2 sum_v w_v A_v sum_k (L_vk - T_vk)^2,
//
// A_v the vertex area, plus the soft-constraint penalty. phi_0 is phi with no
// light at all, the thesis's "100% = dark scene"; the normalised objective is
// phi / phi_0. L is the total radiance: direct light plus the bounces of
// indirect light that the effects plan asks for (effects.h). Gradients are
// exact for the model (see radiance/direct.h for what visibility means for
// them, radiance/indirect.h for the adjoint of the bounces); phi and radiance are
// summed in double, the direct gradient's sums over vertices in the type the
// `accumulate` setting names.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include <glm/vec3.hpp>

#include "effects.h"
#include "light.h"
#include "radiance/direct.h"
#include "radiance/indirect.h"
#include "scene.h"
#include "settings.h"

namespace lightopt {

struct Evaluation {
    double phi = 0.0;
    double phi0 = 0.0;
    double penalty = 0.0;                 // the soft constraints' and the uniformity term's
    double uniformity = 0.0;              // measured U0 = Emin/Emean (uniformity.h)
    std::vector<glm::dvec3> radiance;     // per vertex
    std::vector<LightGradient> gradient;  // d(phi + penalty)/d(light), if asked for

    // phi / phi_0; when the dark scene already matches the target (phi_0 = 0)
    // there is nothing to normalise by and phi is reported as it is.
    double normalized() const { return phi0 > 0.0 ? phi / phi0 : phi; }
    double total() const { return phi + penalty; }
};

// phi_0: phi with no light, 1/2 sum_v w_v A_v |T_v|^2.
double darkObjective(const Scene &scene);

class Objective {
public:
    // Plans what needs no light (colour) now; indirect light and shadows
    // when the first light is evaluated, so a scene without light traces no
    // transport (effects.h, planWithoutLight).
    Objective(const Scene &scene, const Settings &settings);

    // Told the fraction of a transport build, on the evaluating thread; may
    // throw to abandon it (a cancelled run). Set before the first evaluation.
    void setBuildProgress(BuildProgress progress) { build_progress_ = std::move(progress); }

    // all_vertices: radiance for every vertex, not only those the objective
    // weighs (which is all it needs when there is no indirect light).
    Evaluation evaluate(const LightSet &lights, bool with_gradient, bool all_vertices = false);

    double darkObjective() const { return phi0_; }
    const Scene &scene() const { return scene_; }
    const Settings &settings() const { return settings_; }
    // Complete once a light has been evaluated or completePlan was called.
    const EffectsPlan &plan() const { return plan_; }
    // Decides indirect light and shadows now (tracing the transport when the
    // plan may need it) for a run that starts from lights (effects.h);
    // nothing when they are decided already. The first evaluation of a light
    // decides them for the lights it evaluates.
    void completePlan(const LightSet &lights);
    // What an evaluation of lights traces on first need, traced now: the
    // transport and, for all_vertices, the gather into every vertex.
    void prepare(bool all_vertices);
    const DirectLighting &direct() const { return direct_; }

private:
    void gatherEveryVertex();
    // The direct model on the gather's points, when the transport has them.
    void usePoints(const Transport &transport);
    // The source average, when indirect.source_average asks for one.
    void useSourceAverage();

    const Scene &scene_;
    Settings settings_;
    EffectsPlan plan_;
    BuildProgress build_progress_;
    DirectLighting direct_;
    std::optional<IndirectLighting> indirect_;
    // The vertices whose direct light the objective needs: the weighted ones
    // and, with indirect light, those whose light reaches them (the rest only
    // occlude: no shadow ray of theirs is traced).
    std::vector<uint8_t> receivers_;
    // The direct light at points of a cut mesh, not at its vertices: the
    // points as a scene with no goal, the direct model there and the points
    // it is needed at.
    struct PointLighting {
        PointLighting(const TargetSampling &points, const Objective &objective);
        std::unique_ptr<Scene> scene;
        DirectLighting direct;
        std::vector<uint8_t> receivers;
    };
    // With gather points (radiance/transport.h) and with a source average
    // (radiance/source_average.h): each reads the direct light at its points.
    std::optional<PointLighting> gather_points_, source_points_;
    std::shared_ptr<const SourceAverage> source_;
    double phi0_ = 0.0;
};

}  // namespace lightopt
