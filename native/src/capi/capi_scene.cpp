// Scene entry points: creation from arrays or a file, queries, evaluation.
#include <algorithm>
#include <cstring>

#include "capi/handles.h"
#include "free_space.h"
#include "io/scene_file.h"
#include "effects.h"
#include "objective.h"
#include "radiance/lights/ies.h"
#include "target_samples.h"

using namespace lightopt;
using lightopt::capi::guarded;
using lightopt::capi::refuseNull;
using lightopt::capi::requirePointer;

namespace lightopt::capi {

Receivers receiversOf(const lo_scene &scene, const Settings &settings) {
    Receivers receivers = receiverScene(*scene.scene, settings.target_spacing);
    if (!scene.sample_goal) return receivers;
    if (scene.sample_goal->spacing != settings.target_spacing)
        fail(LO_ERROR_INVALID_ARGUMENT, "the scene's per-sample goal is for targets.spacing = ",
             scene.sample_goal->spacing, ", not ", settings.target_spacing);
    receivers.scene->setGoal(scene.sample_goal->target.data(), scene.sample_goal->weight.data());
    return receivers;
}

}  // namespace lightopt::capi

extern "C" {

lo_status lo_scene_create_on_geometry(lo_context *ctx, lo_geometry *geometry, const float *target,
                                      const float *weight, lo_scene **out) {
    if (!ctx || !out) return refuseNull(__func__);
    *out = nullptr;
    return guarded(ctx, [&] {
        requirePointer(geometry, "geometry");
        auto scene = std::make_unique<Scene>(geometry->geometry, target, weight);
        *out = new lo_scene{ctx, capi::referenceTo(geometry), std::move(scene), {}, {}};
    });
}

lo_status lo_scene_create(lo_context *ctx, size_t vertex_count, const float *positions,
                          const float *normals, const float *albedo, const float *target,
                          const float *weight, size_t triangle_count, const uint32_t *triangles,
                          lo_scene **out) {
    if (!ctx || !out) return refuseNull(__func__);
    *out = nullptr;
    return guarded(ctx, [&] {
        const MeshArrays mesh{{vertex_count, positions, normals, albedo, triangle_count, triangles},
                              target,
                              weight};
        auto scene = std::make_unique<Scene>(mesh);
        auto geometry = capi::referenceTo(scene->sharedGeometry());
        *out = new lo_scene{ctx, std::move(geometry), std::move(scene), {}, {}};
    });
}

lo_status lo_scene_load(lo_context *ctx, const char *path, lo_scene **out) {
    if (!ctx || !out) return refuseNull(__func__);
    *out = nullptr;
    return guarded(ctx, [&] {
        requirePointer(path, "path");
        const SceneFile file = readSceneFile(path);
        auto scene = sceneFromFile(file, path);
        auto geometry = capi::referenceTo(scene->sharedGeometry());
        *out = new lo_scene{ctx,           std::move(geometry), std::move(scene), file.lights,
                            file.document, file.warnings,       std::nullopt,     file.named};
    });
}

void lo_scene_destroy(lo_scene *scene) { delete scene; }

lo_status lo_scene_set_goal(lo_scene *scene, const float *target, const float *weight) {
    if (!scene) return refuseNull(__func__);
    return guarded(scene->context, [&] {
        scene->scene->setGoal(target, weight);
        scene->sample_goal.reset();
    });
}

lo_status lo_scene_target_samples(lo_scene *scene, const lo_options *options, size_t capacity,
                                  uint32_t *triangle, float *barycentric, size_t *count) {
    if (!scene) return refuseNull(__func__);
    return guarded(scene->context, [&] {
        requirePointer(count, "count");
        const double spacing = capi::settingsOf(options).target_spacing;
        const Geometry &geometry = scene->scene->geometry();
        const auto sampling = spacing == 0.0 ? std::make_shared<const TargetSampling>(vertexSamples(geometry))
                                             : geometry.samplings().get(geometry, spacing);
        *count = sampling->triangle.size();
        for (size_t i = 0; i < *count && i < capacity; ++i) {
            if (triangle) triangle[i] = sampling->triangle[i];
            if (barycentric) std::memcpy(barycentric + 3 * i, &sampling->barycentric[i], 3 * sizeof(float));
        }
    });
}

lo_status lo_scene_set_sample_goal(lo_scene *scene, const lo_options *options, size_t sample_count,
                                   const float *target, const float *weight) {
    if (!scene) return refuseNull(__func__);
    return guarded(scene->context, [&] {
        if (!target) {
            scene->sample_goal.reset();
            return;
        }
        const double spacing = capi::settingsOf(options).target_spacing;
        if (spacing == 0.0)
            fail(LO_ERROR_INVALID_ARGUMENT, "a per-sample goal needs targets.spacing > 0 (at 0 the samples are "
                 "the vertices: use lo_scene_set_goal)");
        const Scene &s = *scene->scene;
        const size_t samples = s.geometry().samplings().get(s.geometry(), spacing)->triangle.size();
        if (sample_count != samples)
            fail(LO_ERROR_INVALID_ARGUMENT, "sample_count = ", sample_count, " but targets.spacing = ", spacing,
                 " makes ", samples, " samples");
        validateGoalArrays(samples, target, weight);
        scene->sample_goal = lo_sample_goal{spacing, std::vector<float>(target, target + 3 * samples),
                                            std::vector<float>(weight, weight + samples)};
    });
}

lo_status lo_scene_set_mounting(lo_scene *scene, const uint8_t *triangle_mount, size_t region_count,
                                const double *regions) {
    if (!scene) return refuseNull(__func__);
    return guarded(scene->context, [&] {
        Scene &s = *scene->scene;
        s.setMounting(makeMountingGoal(s.geometry(), triangle_mount, region_count, regions));
    });
}

lo_status lo_scene_mount_named(lo_scene *scene, const char *name, uint32_t kind) {
    if (!scene) return refuseNull(__func__);
    return guarded(scene->context, [&] {
        requirePointer(name, "name");
        if (kind > LO_MOUNT_WALL)
            fail(LO_ERROR_INVALID_ARGUMENT, "mounting kind ", kind, " is not LO_MOUNT_NONE (0), LO_MOUNT_CEILING (1) "
                 "or LO_MOUNT_WALL (2)");
        Scene &s = *scene->scene;
        std::vector<uint8_t> mask(s.triangleCount(), 0);
        for (size_t t = 0; t < s.mounting().triangles.size(); ++t) mask[t] = uint8_t(s.mounting().triangles[t]);
        std::string names;
        bool found = false;
        for (const NamedTriangles &named : scene->named) {
            if (names.find("'" + named.name + "'") == std::string::npos)
                names += (names.empty() ? "'" : ", '") + named.name + "'";
            if (named.name != name) continue;
            found = true;
            std::fill_n(mask.begin() + std::ptrdiff_t(named.first), named.count, uint8_t(kind));
        }
        if (!found)
            fail(LO_ERROR_INVALID_ARGUMENT, "mounting: the scene file has no node or material named '", name,
                 "' with triangles", names.empty() ? std::string(" (it names none)") : " (it has " + names + ")");
        std::vector<double> boxes;
        for (const Bounds &box : s.mounting().regions)
            boxes.insert(boxes.end(), {box.min.x, box.min.y, box.min.z, box.max.x, box.max.y, box.max.z});
        s.setMounting(makeMountingGoal(s.geometry(), mask.data(), boxes.size() / 6, boxes.data()));
    });
}

lo_status lo_scene_geometry(const lo_scene *scene, lo_geometry **out) {
    if (!scene || !out) return refuseNull(__func__);
    *out = scene->geometry.get();
    return LO_OK;
}

lo_status lo_scene_counts(const lo_scene *scene, size_t *vertex_count, size_t *triangle_count,
                          size_t *file_light_count) {
    if (!scene) return refuseNull(__func__);
    if (vertex_count) *vertex_count = scene->scene->vertexCount();
    if (triangle_count) *triangle_count = scene->scene->triangleCount();
    if (file_light_count) *file_light_count = scene->file_lights.size();
    return LO_OK;
}

lo_status lo_scene_arrays(const lo_scene *scene, float *positions, float *normals, float *albedo,
                          float *target, float *weight, uint32_t *triangles) {
    if (!scene) return refuseNull(__func__);
    const Scene &s = *scene->scene;
    auto copy = [](float *out, const std::vector<glm::vec3> &values) {
        if (out) std::memcpy(out, values.data(), values.size() * sizeof(glm::vec3));
    };
    copy(positions, s.positions());
    copy(normals, s.normals());
    copy(albedo, s.albedo());
    copy(target, s.target());
    if (weight) std::copy(s.weight().begin(), s.weight().end(), weight);
    if (triangles) std::memcpy(triangles, s.triangles().data(), s.triangles().size() * sizeof(glm::uvec3));
    return LO_OK;
}

lo_status lo_scene_bounds(const lo_scene *scene, double min_corner[3], double max_corner[3]) {
    if (!scene || !min_corner || !max_corner) return refuseNull(__func__);
    for (int k = 0; k < 3; ++k) {
        min_corner[k] = scene->scene->bounds().min[k];
        max_corner[k] = scene->scene->bounds().max[k];
    }
    return LO_OK;
}

lo_status lo_scene_add_ies(lo_scene *scene, const char *lm63_text, uint32_t *index) {
    if (!scene || !index) return refuseNull(__func__);
    return guarded(scene->context, [&] {
        requirePointer(lm63_text, "lm63_text");
        *index = scene->scene->addIesProfile(std::make_shared<const IesProfile>(lm63_text));
    });
}

lo_status lo_scene_file_lights(const lo_scene *scene, size_t capacity, lo_light *lights,
                               size_t *count) {
    if (!scene) return refuseNull(__func__);
    return guarded(scene->context,
                   [&] { capi::fromLights(scene->file_lights, capacity, lights, count); });
}

lo_status lo_scene_warnings(const lo_scene *scene, char *buffer, size_t size, size_t *needed) {
    if (!scene) return refuseNull(__func__);
    return guarded(scene->context, [&] {
        std::string text;
        for (const std::string &line : scene->warnings) text += line + "\n";
        capi::copyText(text, buffer, size, needed, "the warnings");
    });
}

lo_status lo_scene_write_gltf(const lo_scene *scene, const lo_options *options,
                              size_t light_count, const lo_light *lights, const char *path) {
    if (!scene) return refuseNull(__func__);
    return guarded(scene->context, [&] {
        requirePointer(path, "path");
        writeGltf(path, *scene->scene, scene->document.get(), capi::settingsOf(options),
                  capi::toLights(light_count, lights));
    });
}

lo_status lo_scene_evaluate(lo_scene *scene, const lo_options *options, size_t light_count,
                            const lo_light *lights, float *radiance, lo_evaluation *evaluation,
                            double *gradient) {
    if (!scene) return refuseNull(__func__);
    return guarded(scene->context, [&] {
        const LightSet set = capi::toLights(light_count, lights);
        const Settings &settings = capi::settingsOf(options);
        const Receivers receivers = capi::receiversOf(*scene, settings);
        // The targets a run leaves out count in neither phi nor phi_0.
        const std::unique_ptr<Scene> goal = reachableGoal(*receivers.scene, settings);
        Objective objective(goal ? *goal : *receivers.scene, settings);
        const Evaluation result = objective.evaluate(set, gradient != nullptr, radiance != nullptr);
        // The input vertices are the first samples (target_samples.h).
        if (radiance)
            for (size_t v = 0; v < scene->scene->vertexCount(); ++v)
                for (int k = 0; k < 3; ++k) radiance[3 * v + k] = float(result.radiance[v][k]);
        if (evaluation) *evaluation = {result.phi, result.phi0, result.normalized(), result.penalty};
        if (gradient)
            for (size_t l = 0; l < set.size(); ++l) {
                packGradient(set[l].type, result.gradient[l], gradient);
                gradient += parameterCount(set[l].type);
            }
    });
}

lo_status lo_scene_prepare(lo_scene *scene, const lo_options *options, int every_vertex,
                           lo_build_progress_fn progress, void *user_data) {
    if (!scene) return refuseNull(__func__);
    return guarded(scene->context, [&] {
        const Settings &settings = capi::settingsOf(options);
        const Receivers receivers = capi::receiversOf(*scene, settings);
        Objective objective(*receivers.scene, settings);
        objective.setBuildProgress(capi::buildProgressOf(progress, user_data, "the indirect-light transport"));
        objective.prepare(every_vertex != 0);
    });
}

lo_status lo_scene_plan(lo_scene *scene, const lo_options *options, char *buffer, size_t size,
                        size_t *needed) {
    if (!scene) return refuseNull(__func__);
    return guarded(scene->context, [&] {
        requirePointer(needed, "needed");
        const Settings &settings = capi::settingsOf(options);
        const Receivers receivers = capi::receiversOf(*scene, settings);
        // The run's goal (its weighted rows, so its transport) and the lights
        // a run may start from that the scene knows: its file's.
        const std::unique_ptr<Scene> goal = reachableGoal(*receivers.scene, settings);
        const Scene &planned = goal ? *goal : *receivers.scene;
        const auto transport = transportFor(planned, settings);
        const EffectsPlan plan = planEffects(planned, settings, scene->file_lights, transport.get());
        capi::copyText(planJson(plan).dump(), buffer, size, needed, "the plan");
    });
}

lo_status lo_scene_unlit_targets(lo_scene *scene, const lo_options *options, uint8_t *reason, float *gap) {
    if (!scene) return refuseNull(__func__);
    return guarded(scene->context, [&] {
        const UnlitTargets unlit = FreeSpace(*scene->scene, capi::settingsOf(options)).unlitTargets();
        for (size_t v = 0; v < unlit.reason.size(); ++v) {
            if (reason) reason[v] = uint8_t(unlit.reason[v]);
            if (gap) gap[v] = unlit.gap[v];
        }
    });
}

}  // extern "C"
