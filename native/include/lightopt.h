/*
 * lightopt.h - the one public header of liblightopt.
 *
 * A plain C interface so that Python's ctypes (the Blender add-on), the
 * command-line tool and any pipeline can drive the solver without a compiler
 * and without caring which C++ standard library built it.
 *
 * Conventions
 *  - Every function that can fail returns an lo_status. LO_OK is 0.
 *  - On failure, lo_last_error(ctx) returns one line naming what is wrong
 *    (which array, which index, which value). The text stays valid until the
 *    next call on the same context. A call that fails before it can reach a
 *    context (a NULL handle) leaves its message in lo_last_error(NULL), per
 *    thread. Messages are valid UTF-8.
 *  - No C++ exception ever leaves the library.
 *  - Arrays are caller-owned. Mesh arrays are float, light parameters double.
 *  - A context is used by one thread at a time. The exceptions are
 *    lo_run_cancel, lo_run_current_lights and lo_run_progress, which may be
 *    called from any thread while lo_run_execute runs on another. A
 *    geometry may be shared by scenes of several contexts and threads.
 *  - Geometries are reference-counted (as Embree's rtcRetainScene /
 *    rtcReleaseScene): created with a count of 1, freed when the last
 *    reference is released; a scene holds one on its geometry.
 *  - Units: metres, watts (Blender's lamp "energy"), radiance in
 *    W / (m^2 sr), colours linear RGB in [0, 1], angles in radians.
 *  - Structs the caller fills and passes in arrays (lo_light) begin with a
 *    size field: sizeof as the caller was built, set by lo_light_init. The
 *    library steps through an array by that size, reads the fields a caller
 *    of that size knows and gives the rest their lo_light_init defaults, so
 *    a later minor version can add fields at the end without breaking a
 *    caller built before. Structs only the library writes (lo_evaluation,
 *    lo_candidate, lo_log_row, lo_progress, lo_run_summary) have no size
 *    field: a caller never has to prepare an output, and a later minor
 *    version that needs more adds a new struct and function beside them,
 *    the old ones keeping their layout.
 */
#ifndef LIGHTOPT_H
#define LIGHTOPT_H

#include <stddef.h>
#include <stdint.h>

#if defined(_WIN32)
#define LO_API __declspec(dllexport)
#else
#define LO_API __attribute__((visibility("default")))
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* MAJOR: bumped when a signature or a struct layout below changes (a caller
 * built for another major cannot use this library); MINOR: bumped when
 * functions or enum values are added (a caller needing minor m works with any
 * minor >= m). lo_version returns the library's own. */
#define LO_VERSION_MAJOR 3
#define LO_VERSION_MINOR 2

typedef enum lo_status {
    LO_OK = 0,
    LO_ERROR_INVALID_ARGUMENT = 1, /* a bad pointer, option, value or light */
    LO_ERROR_INVALID_SCENE = 2,    /* mesh arrays that fail validation */
    LO_ERROR_IO = 3,               /* a file that cannot be read or written */
    LO_ERROR_OUT_OF_MEMORY = 4,
    LO_ERROR_INTERNAL = 5,         /* a bug: please report the message */
    LO_CANCELLED = 6               /* the caller's progress callback asked to stop (3.2) */
} lo_status;

typedef struct lo_context lo_context;
typedef struct lo_options lo_options;
typedef struct lo_geometry lo_geometry;
typedef struct lo_scene lo_scene;
typedef struct lo_candidates lo_candidates;
typedef struct lo_run lo_run;

/* Which parameters of a light the optimiser may change (lo_light.flags). */
#define LO_LIGHT_FREE_POSITION 1u
#define LO_LIGHT_FREE_POWER 2u
#define LO_LIGHT_FREE_COLOR 4u
/* Never merged away or removed by the clean-up (a lamp the user placed). */
#define LO_LIGHT_KEEP 8u
/* The orientation (a spot's or area light's direction, an IES profile's
 * turn). */
#define LO_LIGHT_FREE_DIRECTION 16u
/* An area light's size (both extents). */
#define LO_LIGHT_FREE_SIZE 32u
/* Position, power and colour: what a point light has. */
#define LO_LIGHT_FREE_ALL (LO_LIGHT_FREE_POSITION | LO_LIGHT_FREE_POWER | LO_LIGHT_FREE_COLOR)

/* The light types, as Cycles renders Blender's lamps of the same name. */
typedef enum lo_light_type {
    LO_LIGHT_POINT = 0, /* emits power uniformly over the sphere */
    LO_LIGHT_SPOT = 1,  /* a point light's intensity inside a cone about local -Z */
    LO_LIGHT_AREA = 2   /* a one-sided rectangle or disk in the local XY plane, facing -Z */
} lo_light_type;
#define LO_LIGHT_TYPE_COUNT 3

typedef enum lo_area_shape {
    LO_AREA_RECTANGLE = 0, /* Blender's SQUARE (size x = y) and RECTANGLE */
    LO_AREA_DISK = 1       /* Blender's DISK (size x = y) and ELLIPSE */
} lo_area_shape;

/* A spot's cone: Blender's spot_size and spot_blend. */
typedef struct lo_spot {
    double size;  /* the full cone angle, in (0, pi] */
    double blend; /* the soft fraction of the cone's edge, in [0, 1] (Cycles' smoothstep) */
} lo_spot;

/* An area light's shape: Blender's shape, size and size_y. */
typedef struct lo_area {
    uint32_t shape;    /* lo_area_shape */
    uint32_t reserved; /* 0 */
    double size[2];    /* extent along local X and Y in m (a disk's diameters), > 0 */
} lo_area;

/* A light. The fields after `flags` matter for the types that say so.
 * lo_light_init(&light, type) gives every field its default: at the origin,
 * the identity orientation (shining down -Z), 0 W, white, LO_LIGHT_FREE_ALL
 * (with LO_LIGHT_FREE_DIRECTION for a spot or area light), no IES profile, no
 * power bounds, Blender's default 45-degree spot of blend 0.15 and 0.25 m
 * square; and the size field. */
typedef struct lo_light {
    uint32_t size;          /* sizeof(lo_light) as the caller was built: lo_light_init sets it */
    uint32_t type;          /* lo_light_type */
    double position[3];     /* m */
    /* A unit quaternion w, x, y, z turning the lamp's local frame into the
     * world's, as Blender's rotation_quaternion: spots and area lights shine
     * along local -Z; an IES profile's vertical angle 0 is local -Z. Given
     * within 1e-4 of unit length; used normalised. */
    double orientation[4];
    double power;           /* W, Blender's energy (an area light's whole emission) */
    double color[3];        /* linear RGB in [0, 1] */
    uint32_t flags;         /* LO_LIGHT_* */
    /* The IES profile scaling a point or spot light's intensity by direction:
     * 0 none; k > 0 the k-th profile added to the scene by lo_scene_add_ies.
     * An area light has none. */
    uint32_t ies;
    /* Bounds on this light's power in W; 0 means no bound of its own (0/0:
     * none). min_power <= max_power where both are set. */
    double min_power;
    double max_power;
    lo_spot spot;           /* LO_LIGHT_SPOT */
    lo_area area;           /* LO_LIGHT_AREA */
} lo_light;

/* The result of one evaluation of the objective. */
typedef struct lo_evaluation {
    double objective;            /* phi = 1/2 sum_v w_v A_v |L_v - T_v|^2 */
    double dark_objective;       /* phi_0: phi with no light at all */
    double normalized_objective; /* phi / phi_0 ("100% = dark scene") */
    double penalty;              /* soft-constraint penalty added to phi */
} lo_evaluation;

/* One light candidate, as shown in the viewport (thesis 3.1, 3.2). */
typedef struct lo_candidate {
    double vertex_position[3];
    double light_position[3];
    double delta;       /* weighted radiance difference */
    double probability; /* of being selected by the roulette wheel */
    float color[4];     /* HSV ramp red (smallest delta) to green (largest) */
    uint32_t vertex_index;
    int32_t selected;   /* 1 for the candidate that is inserted next */
} lo_candidate;

/* Phases of a run, as logged. */
typedef enum lo_phase {
    LO_PHASE_START = 0,
    LO_PHASE_INSERT = 1,
    LO_PHASE_LBFGS = 2,
    LO_PHASE_ADAM = 3,
    LO_PHASE_MERGE = 4,
    LO_PHASE_REMOVE = 5,
    LO_PHASE_BUILD = 6 /* tracing the indirect-light transport (progress only, never logged) */
} lo_phase;

/* One objective evaluation of a run (thesis 4.2.1). */
typedef struct lo_log_row {
    uint64_t evaluation;
    int32_t effective_iteration;
    int32_t phase; /* lo_phase */
    double objective;
    double normalized_objective;
    uint32_t light_count;
    double elapsed_seconds;
} lo_log_row;

/* Progress, handed to the callback after every evaluation, and once more at
 * the end of a run whose level step scaled its lamps (with its result). */
typedef struct lo_progress {
    uint64_t evaluations;
    int32_t effective_iteration;
    int32_t max_effective_iterations;
    int32_t phase;
    uint32_t light_count;
    double objective;
    double normalized_objective;
    /* The best checkpoint so far (lights after a clean-up): what the run
     * would hand back if it ended now. The last report of a run whose level
     * step (option "level") scaled its lamps holds the leveled result, the
     * one the run returns. */
    double best_normalized_objective;
    double elapsed_seconds;
    /* While phase is LO_PHASE_BUILD: the fraction of the build done, 0..1
     * (the other fields keep the last evaluation's values). */
    double build_fraction;
} lo_progress;

/* Return non-zero to cancel the run. Called on the thread that runs
 * lo_run_execute. */
typedef int (*lo_progress_fn)(const lo_progress *progress, void *user_data);

/* Told how far a build is (a geometry's BVH, the indirect-light
 * transport), fraction 0..1; return non-zero to stop it (LO_CANCELLED).
 * (3.2) */
typedef int (*lo_build_progress_fn)(double fraction, void *user_data);

/* For a caller that polls rather than takes calls from a build's threads (a
 * UI thread; Python, whose callbacks need its global lock): pass
 * lo_build_watch_progress as the progress and an lo_build_watch as its
 * user_data. The build stores its fraction there, and stops once cancel is
 * non-zero, set from any thread. The library reads and writes both
 * atomically; the caller's thread reads fraction and sets cancel with plain
 * aligned accesses. (3.2) */
typedef struct lo_build_watch {
    double fraction;
    int32_t cancel;
} lo_build_watch;
LO_API int lo_build_watch_progress(double fraction, void *watch);

typedef struct lo_run_summary {
    uint64_t evaluations;
    int32_t effective_iterations;
    int32_t cancelled;       /* 1 when lo_run_cancel or the callback stopped it */
    uint32_t light_count;    /* of the result */
    uint32_t checkpoint_count;
    double objective;        /* of the result, without penalty */
    double normalized_objective;
    double penalty;
    double wall_seconds;
} lo_run_summary;

/* ---- library ---------------------------------------------------------- */
/* LO_VERSION_MAJOR and LO_VERSION_MINOR of the library (either may be NULL). */
LO_API void lo_version(int *major, int *minor);
LO_API const char *lo_version_string(void);
LO_API const char *lo_phase_name(int32_t phase);

/* ---- lights ------------------------------------------------------------- */
/* Fills *light with the defaults of a light of the given type (see lo_light)
 * and its size field. An unknown type is an error (lo_last_error(NULL)). */
LO_API lo_status lo_light_init(lo_light *light, uint32_t type);
/* How many doubles lo_scene_evaluate's gradient holds for a light of this
 * type, in this order (the first seven as in ABI 2):
 *   0-2  position x, y, z            (d/dm)
 *   3    power                       (d/dW)
 *   4-6  colour r, g, b
 *   7-9  rotation: d/d(omega) at omega = 0 of the orientation q * exp(omega / 2),
 *        omega a rotation vector in the light's local frame (radians): no
 *        singularity anywhere; zero for a point light without IES profile
 *   10-11 AREA only: size x, y       (d/dm)
 * POINT and SPOT: 10, AREA: 12. */
LO_API lo_status lo_light_parameter_count(uint32_t type, size_t *count);

/* ---- context ------------------------------------------------------------ */
LO_API lo_status lo_context_create(lo_context **out);
LO_API void lo_context_destroy(lo_context *ctx);
LO_API const char *lo_last_error(const lo_context *ctx);

/* ---- options: every setting has a name, a default and a help text -------- */
LO_API size_t lo_option_count(void);
/* Static strings; index in [0, lo_option_count()). */
LO_API lo_status lo_option_describe(size_t index, const char **name, const char **default_value,
                                    const char **help);
/* Every option with its type, range and how to show it, as JSON text:
 * {"options": [{"name", "type" (number, integer, bool, choice, seed: an
 * unsigned 64-bit value given as text), "default" (text), "min", "max" (null
 * when unbounded), "unit" (display unit: "W", "m", ""), "quantity" (power,
 * length, radiance, fraction, count, none), "choices": [{"value", "label"}],
 * "group", "label", "help"}], "task_presets": [{"id", "label", "illuminance"
 * (lx), "uniformity" (U0)}]: EN 12464-1's task areas}. Buffer protocol as
 * lo_scene_plan's. */
LO_API lo_status lo_options_json(char *buffer, size_t size, size_t *needed);
LO_API lo_status lo_options_create(lo_context *ctx, lo_options **out);
LO_API void lo_options_destroy(lo_options *options);
/* Values are given as text ("0.15", "dynamic", "true"); an unknown name or a
 * value out of range is an error that names both. */
LO_API lo_status lo_options_set(lo_options *options, const char *name, const char *value);
LO_API lo_status lo_options_get(const lo_options *options, const char *name, char *buffer,
                                size_t buffer_size);

/* ---- geometry: what the BVH and the indirect-light transport depend on ----- */
/* positions, normals, albedo: 3 floats per vertex; triangles: 3 indices per
 * triangle; normals may be NULL (derived from the faces). The arrays are
 * copied and the BVH is built here; the transport is traced on first need
 * (a run's or a plan's) and kept with the geometry, so every scene on it
 * shares it. *out has a reference count of 1. */
LO_API lo_status lo_geometry_create(lo_context *ctx, size_t vertex_count, const float *positions,
                                    const float *normals, const float *albedo,
                                    size_t triangle_count, const uint32_t *triangles,
                                    lo_geometry **out);
/* The same, telling progress how much of the BVH is built (0 first, 1 last,
 * at most once per percent between); the BVH is nearly all of the time.
 * progress may be called on the calling thread or on the library's build
 * threads, one call at a time. When it returns non-zero the build stops:
 * LO_CANCELLED, *out NULL, nothing kept. progress may be NULL. (3.2) */
LO_API lo_status lo_geometry_create_with_progress(lo_context *ctx, size_t vertex_count,
                                                  const float *positions, const float *normals,
                                                  const float *albedo, size_t triangle_count,
                                                  const uint32_t *triangles,
                                                  lo_build_progress_fn progress, void *user_data,
                                                  lo_geometry **out);
LO_API void lo_geometry_retain(lo_geometry *geometry);
/* Frees the geometry when this was the last reference. */
LO_API void lo_geometry_release(lo_geometry *geometry);
LO_API lo_status lo_geometry_counts(const lo_geometry *geometry, size_t *vertex_count,
                                    size_t *triangle_count);

/* ---- scene: a lighting goal on a geometry ---------------------------------- */
/* target: 3 floats per vertex, weight: 1 float per vertex, copied. The scene
 * retains the geometry (the caller may release its own reference). */
LO_API lo_status lo_scene_create_on_geometry(lo_context *ctx, lo_geometry *geometry,
                                             const float *target, const float *weight,
                                             lo_scene **out);
/* The one-call form: a new geometry of the arrays (see lo_geometry_create)
 * and the goal on it. */
LO_API lo_status lo_scene_create(lo_context *ctx, size_t vertex_count, const float *positions,
                                 const float *normals, const float *albedo, const float *target,
                                 const float *weight, size_t triangle_count,
                                 const uint32_t *triangles, lo_scene **out);
/* Replaces the goal in place (same layout as lo_scene_create_on_geometry);
 * on error the old goal stays. Runs and candidate searches made before keep
 * the goal they were made with. */
LO_API lo_status lo_scene_set_goal(lo_scene *scene, const float *target, const float *weight);
/* Target samples (option targets.spacing > 0; see README "Target
 * resolution"): the points where target and light are compared instead of
 * the vertices, the scene's own vertices first (sample i < vertex_count is
 * vertex i). Per sample: the triangle it lies in (UINT32_MAX for a vertex in
 * no triangle) and its 3 barycentric weights on that triangle's vertices, in
 * their order; either may be NULL. *count receives the number of samples;
 * at most capacity are written. A spacing of 0 gives the vertices. */
LO_API lo_status lo_scene_target_samples(lo_scene *scene, const lo_options *options, size_t capacity,
                                         uint32_t *triangle, float *barycentric, size_t *count);
/* A goal per target sample (target: 3 floats, weight: 1, for each of the
 * sample_count samples of the options' targets.spacing) in place of the
 * vertex goal interpolated: a target read from an image through the UVs
 * (a painted texture, a baked lightmap). Validated and copied; evaluations,
 * plans, searches and runs at that spacing use it, at another spacing they
 * are refused. lo_scene_set_goal, or a NULL target, clears it. */
LO_API lo_status lo_scene_set_sample_goal(lo_scene *scene, const lo_options *options, size_t sample_count,
                                          const float *target, const float *weight);
/* Mounting: where luminaires can hang (a part of the goal; runs, grids and
 * candidate searches made after keep their lights exactly there).
 * triangle_mount: one byte per triangle of the geometry (NULL for none):
 * LO_MOUNT_NONE, LO_MOUNT_CEILING or LO_MOUNT_WALL; a marked triangle is a
 * mounting surface, a light on it hangs the option "mounting.hang" (metres)
 * off it along its normal, on the side its vertex normals face. regions:
 * region_count axis-aligned boxes, 6 doubles each (min xyz, then max xyz;
 * an object's bounding box), where lights may be anywhere inside. Lights are
 * kept in the union of both. Every call replaces the mounting; NULL and 0
 * remove it (lights anywhere in free space). Refused with a message naming
 * the element: a mask value above 2, a box with min > max on an axis (an
 * empty region) or a corner that is not finite, marked triangles all of
 * zero area; on error the old mounting stays. Copied. */
#define LO_MOUNT_NONE 0u
#define LO_MOUNT_CEILING 1u
#define LO_MOUNT_WALL 2u
LO_API lo_status lo_scene_set_mounting(lo_scene *scene, const uint8_t *triangle_mount,
                                       size_t region_count, const double *regions);
/* For a scene read from a file (lo_scene_load): marks the triangles of every
 * glTF node and material called name as kind (LO_MOUNT_*; NONE unmarks),
 * keeping the rest of the mounting. A glTF node's extras
 * {"lightopt_mount": "ceiling" | "wall" | "region"} mark it on loading; a
 * "region" node is a box, not geometry. An unknown name is an error listing
 * the names the file has. */
LO_API lo_status lo_scene_mount_named(lo_scene *scene, const char *name, uint32_t kind);
/* The scene's geometry, borrowed: retain it to keep it past the scene. */
LO_API lo_status lo_scene_geometry(const lo_scene *scene, lo_geometry **out);
/* Reads .gltf or .glb (see README for the conventions), or a Quake 3 map
 * (.bsp: metres, z up, baked vertex light as target; see io/bsp.h). */
LO_API lo_status lo_scene_load(lo_context *ctx, const char *path, lo_scene **out);
LO_API void lo_scene_destroy(lo_scene *scene);
LO_API lo_status lo_scene_counts(const lo_scene *scene, size_t *vertex_count,
                                 size_t *triangle_count, size_t *file_light_count);
/* Any pointer may be NULL. Normals are the ones the solver uses (unit length,
 * derived where the input had none). */
LO_API lo_status lo_scene_arrays(const lo_scene *scene, float *positions, float *normals,
                                 float *albedo, float *target, float *weight,
                                 uint32_t *triangles);
LO_API lo_status lo_scene_bounds(const lo_scene *scene, double min_corner[3],
                                 double max_corner[3]);
/* Adds an IES (IESNA LM-63) photometric profile, given as the file's text
 * (NUL-terminated), to the scene's profiles; *index receives its number for
 * lo_light.ies (1 for the first). Runs made after see it. */
LO_API lo_status lo_scene_add_ies(lo_scene *scene, const char *lm63_text, uint32_t *index);
/* The lights the scene file held (empty for lo_scene_create). Every function
 * that writes lights into a caller's array reads the array's stride from its
 * first element's size field: lo_light_init that one (or all) first. */
LO_API lo_status lo_scene_file_lights(const lo_scene *scene, size_t capacity, lo_light *lights,
                                      size_t *count);
/* What reading the file left out or chose without failing, one line each
 * ("room.gltf: scenes[1] ('Lit', the default of 3) is read, the other scenes
 * are not"; a base colour texture not sampled), as text with a newline after
 * each line; empty for a scene made from arrays. Buffer protocol as
 * lo_scene_plan's. */
LO_API lo_status lo_scene_warnings(const lo_scene *scene, char *buffer, size_t size, size_t *needed);
/* Writes a glTF (.gltf or .glb by the extension) of the scene with the given
 * lights: points and spots as KHR_lights_punctual lights, area lights in
 * their nodes' extras (README). A scene read from glTF keeps everything but
 * its lights. A scene made from arrays is written with
 * its target as COLOR_0 (alpha = weight) and its albedo as _ALBEDO, turned
 * from the options' "up" axis to glTF's y-up. The file is written whole or
 * not at all. options may be NULL. */
LO_API lo_status lo_scene_write_gltf(const lo_scene *scene, const lo_options *options,
                                     size_t light_count, const lo_light *lights,
                                     const char *path);

/* nx * ny lights of the given power on a regular grid over the scene's
 * horizontal extent (the axes other than the options' "up"), three quarters
 * of the way up its bounding box: the baselines' start (thesis 5.1). The
 * power is in the options' setting units, as the option grid.power (preset
 * relative: the scene's power unit; thesis: W); the lights hold watts. */
LO_API lo_status lo_scene_grid_lights(const lo_scene *scene, const lo_options *options, int nx,
                                      int ny, double power, size_t capacity, lo_light *lights,
                                      size_t *count);

/* Evaluate radiance (3 floats per vertex, NULL to skip), the objective and,
 * when gradient is not NULL, d(phi + penalty)/d(light): per light, in light
 * order, as many doubles as lo_light_parameter_count gives for its type,
 * laid out as it says (10 for a point light). options may be NULL for the
 * defaults.
 * Radiance is direct light plus the indirect light the plan asks for. phi and
 * phi_0 weigh the targets a run weighs: not those no light can reach
 * (lo_scene_unlit_targets) unless the option targets.keep_unlit is on. */
LO_API lo_status lo_scene_evaluate(lo_scene *scene, const lo_options *options,
                                   size_t light_count, const lo_light *lights, float *radiance,
                                   lo_evaluation *evaluation, double *gradient);

/* Traces now what lo_scene_evaluate (with radiance when every_vertex is
 * non-zero), lo_scene_find_candidates or lo_scene_plan with lights would
 * trace on first need: the indirect-light transport the effects plan asks
 * for, kept with the geometry. Nothing when the plan needs none or the
 * geometry holds it already. progress (may be NULL) is told the fraction
 * traced, on the calling thread; when it returns non-zero the trace stops:
 * LO_CANCELLED, nothing kept. (3.2) */
LO_API lo_status lo_scene_prepare(lo_scene *scene, const lo_options *options, int every_vertex,
                                  lo_build_progress_fn progress, void *user_data);

/* The effects plan: which effects the solver simulates for this scene and
 * options (colour, shadows, indirect light), each with the reason, as JSON
 * text: {"tolerance", "color", "shadows", "indirect": {"on", "reason", ...},
 * "lines": [one line of text per effect]}. *needed receives its size with the
 * terminating NUL; a NULL buffer only asks for it, a smaller buffer is an
 * error. Planning indirect light traces the geometry's transport operator
 * once; the geometry keeps it for every later call. options may be NULL.
 * Soft shadows are planned on only where an area light can be: one of the
 * scene's file lights, or one the options' method and light.types insert (a
 * run's report holds the plan for the lights it was given). */
LO_API lo_status lo_scene_plan(lo_scene *scene, const lo_options *options, char *buffer,
                               size_t size, size_t *needed);

/* Weighted target vertices that no point of free space can light, found
 * before a run (which leaves them out of the objective unless the option
 * targets.keep_unlit is on). Per vertex (vertex_count entries each; either
 * may be NULL): reason 0 = lightable or unweighted, 1 = faces a surface `gap`
 * scene units (metres) away, too close for any light (a sofa's bottom on the
 * floor: 0; a face in a slot narrower than twice the option
 * lights.clearance, the least distance of a light from any surface), 2 =
 * inside a closed mesh: sees no free space; gap is 0 unless reason is 1.
 * options may be NULL. */
LO_API lo_status lo_scene_unlit_targets(lo_scene *scene, const lo_options *options, uint8_t *reason,
                                        float *gap);

/* ---- candidates ("Find Candidates" in the thesis's UI) ---------------------- */
LO_API lo_status lo_scene_find_candidates(lo_scene *scene, const lo_options *options,
                                          size_t light_count, const lo_light *lights,
                                          lo_candidates **out);
/* total: candidates that passed the threshold (at most candidates.count);
 * shown: the display sample (at most candidates.shown plus the selected). */
LO_API lo_status lo_candidates_counts(const lo_candidates *candidates, size_t *total,
                                      size_t *shown);
LO_API lo_status lo_candidates_shown(const lo_candidates *candidates, size_t capacity,
                                     lo_candidate *out, size_t *count);
LO_API void lo_candidates_destroy(lo_candidates *candidates);

/* ---- runs: ADAM Dynamic, ADAM or L-BFGS (option "method") ---------------- */
/* The options and the scene's goal are copied and its geometry retained: the
 * scene may be changed or destroyed while the run lives. Nothing is traced
 * here: the transport, when the plan needs one and the geometry has none
 * yet, is traced by lo_run_execute when the first light is evaluated,
 * reporting LO_PHASE_BUILD progress; a cancel stops it. */
LO_API lo_status lo_run_create(lo_scene *scene, const lo_options *options, size_t light_count,
                               const lo_light *initial_lights, lo_run **out);
/* Blocks until the run ends. A cancelled run returns LO_OK with its best
 * lights and summary.cancelled = 1. */
LO_API lo_status lo_run_execute(lo_run *run, lo_progress_fn progress, void *user_data);
LO_API void lo_run_cancel(lo_run *run);
/* A snapshot of the lights being optimised, safe to call during execute. */
LO_API lo_status lo_run_current_lights(lo_run *run, size_t capacity, lo_light *lights,
                                       size_t *count);
/* The latest progress (what the callback was last handed; all zero before
 * the first evaluation), safe to call during execute: a UI can watch a run
 * that was given no callback, so its worker thread never calls back into
 * the UI's language runtime. */
LO_API lo_status lo_run_progress(const lo_run *run, lo_progress *progress);
LO_API lo_status lo_run_summary_get(const lo_run *run, lo_run_summary *summary);
LO_API lo_status lo_run_lights(const lo_run *run, size_t capacity, lo_light *lights,
                               size_t *count);
/* The light set after each effective iteration; index 0 is the start. */
LO_API lo_status lo_run_checkpoint(const lo_run *run, size_t index, size_t capacity,
                                   lo_light *lights, size_t *count, double *normalized_objective);
/* The display sample of the last candidate search. */
LO_API lo_status lo_run_candidates(const lo_run *run, size_t capacity, lo_candidate *out,
                                   size_t *count);
LO_API lo_status lo_run_log(const lo_run *run, size_t capacity, lo_log_row *rows,
                            size_t *count);
/* The log as CSV and the report as JSON, each written whole or not at all. */
LO_API lo_status lo_run_write_log(const lo_run *run, const char *path);
LO_API lo_status lo_run_write_report(const lo_run *run, const char *path);
/* Why the run ended as it did, in plain words: first the outcome (with, for
 * a run that ends with no light, the reason: "Every light it tried was
 * removed as too dim: ..."), then one line per effective iteration (lights
 * inserted, merged, removed as dim, stuck, outside free space or lighting
 * nothing; why L-BFGS stopped). Buffer protocol as lo_scene_plan's. */
LO_API lo_status lo_run_explanation(const lo_run *run, char *buffer, size_t size, size_t *needed);
LO_API void lo_run_destroy(lo_run *run);

#ifdef __cplusplus
}
#endif

#endif /* LIGHTOPT_H */
