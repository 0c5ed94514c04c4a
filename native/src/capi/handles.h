// What the opaque handles of lightopt.h hold, and the one guard that turns
// every exception into a status and the context's last-error message.
#pragma once

#include <atomic>
#include <memory>
#include <new>
#include <optional>
#include <string>
#include <vector>

#include "build_progress.h"
#include "error.h"
#include "io/gltf.h"
#include "lightopt.h"
#include "scene.h"
#include "settings.h"
#include "target_samples.h"

struct lo_context {
    std::string last_error;
};

struct lo_options {
    lo_context *context;
    lightopt::Settings settings;
};

struct lo_geometry {
    std::atomic<size_t> references{1};
    std::shared_ptr<const lightopt::Geometry> geometry;
};

namespace lightopt::capi {

struct GeometryRelease {
    void operator()(lo_geometry *geometry) const { lo_geometry_release(geometry); }
};
// A reference held on a geometry, released with its holder.
using GeometryReference = std::unique_ptr<lo_geometry, GeometryRelease>;

// A new handle (count 1) on the geometry, or a new reference to handle.
GeometryReference referenceTo(std::shared_ptr<const Geometry> geometry);
GeometryReference referenceTo(lo_geometry *handle);

}  // namespace lightopt::capi

// A goal per target sample (lo_scene_set_sample_goal), for one spacing.
struct lo_sample_goal {
    double spacing = 0.0;
    std::vector<float> target, weight;
};

struct lo_scene {
    lo_context *context;
    lightopt::capi::GeometryReference geometry;  // the same as scene's
    std::unique_ptr<lightopt::Scene> scene;
    lightopt::LightSet file_lights;
    std::shared_ptr<const lightopt::GltfDocument> document;
    std::vector<std::string> warnings;  // the reader's (lo_scene_warnings)
    std::optional<lo_sample_goal> sample_goal;
    std::vector<lightopt::NamedTriangles> named;  // of the file's nodes and materials
};

namespace lightopt::capi {

// Runs body; returns LO_OK, or the status of what it threw with the message
// recorded in the context. Nothing escapes.
// Where a call without a context records its message: lo_last_error(NULL).
std::string &threadLastError() noexcept;

// Records that function got a NULL handle or out pointer; returns the status.
lo_status refuseNull(const char *function) noexcept;

template <typename Body>
lo_status guarded(lo_context *context, Body &&body) noexcept {
    auto record = [context](const char *message) {
        try {
            (context ? context->last_error : threadLastError()) = message;
        } catch (...) {
        }
    };
    try {
        body();
        return LO_OK;
    } catch (const Error &error) {
        record(error.what());
        return error.status();
    } catch (const std::bad_alloc &) {
        record("out of memory");
        return LO_ERROR_OUT_OF_MEMORY;
    } catch (const std::exception &error) {
        record((std::string("internal error: ") + error.what()).c_str());
        return LO_ERROR_INTERNAL;
    } catch (...) {
        record("internal error: unknown exception");
        return LO_ERROR_INTERNAL;
    }
}

template <typename Pointer>
void requirePointer(const Pointer *pointer, const char *name) {
    if (!pointer) fail(LO_ERROR_INVALID_ARGUMENT, name, " is NULL");
}

// The scene the objective works on for the settings' targets.spacing, with
// the scene's per-sample goal where one was set (refused at another spacing).
Receivers receiversOf(const lo_scene &scene, const Settings &settings);

LightSet toLights(size_t count, const lo_light *lights);
void fromLights(const LightSet &lights, size_t capacity, lo_light *out, size_t *count);
const Settings &settingsOf(const lo_options *options);
// The caller's build progress as a BuildProgress: empty for NULL; throws
// LO_CANCELLED, naming what was built and how far, when the caller stops it.
BuildProgress buildProgressOf(lo_build_progress_fn progress, void *user_data, const char *what);
// The buffer protocol of the text functions (lo_scene_plan and its kind):
// *needed gets the size with the terminating NUL; a NULL buffer only asks for
// it, a smaller one is an error naming `what`.
void copyText(const std::string &text, char *buffer, size_t size, size_t *needed, const char *what);

}  // namespace lightopt::capi
