"""From the Blender scene to a native run and back.

prepare() reads everything the solver needs (and fails with a UserError
before anything changes); apply_result() writes the result into the scene.
Both are shared by the modal operator, its synchronous execute path and the
batch script.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import bpy
import numpy as np

from ..core import job as jobs
from ..core import image_targets, native, packing, results, settings
from . import gather, lamps, overlay, properties, session
from . import results as achieved
from .session import UserError


@dataclass
class Prepared:
    context: native.Context
    scene: native.Scene
    options: native.Options
    lights: np.ndarray
    user_lamps: list  # bpy objects, in the order of the kept lights
    optimise_user_lamps: bool
    largest_target: float  # of w * mean(T) over the vertices: what the dark scene misses most
    gathered: gather.Gathered
    unlit: tuple[np.ndarray, np.ndarray]  # lo_scene_unlit_targets: reason and gap per vertex
    messages: list[str] = field(default_factory=list)


def solver_options(context_handle: native.Context, scene, overrides=None) -> native.Options:
    """Options from the panel (only values that differ from the library's
    defaults), then the overrides: native name -> text as the library reads
    it (the batch command line), checked by the library itself."""
    if not properties.solver_registered():
        raise UserError(session.library_message())
    try:
        values = settings.native_values(session.registry(),
                                        properties.solver_values(scene.lightopt_solver),
                                        bpy.app.version)
        for name, text in (overrides or {}).items():
            if name in settings.FIXED_OPTIONS:
                raise ValueError(f"option {name} is set by the add-on "
                                 f"({settings.FIXED_OPTIONS[name]})")
            values[name] = text
        return context_handle.options(values)
    except (ValueError, native.LightoptError) as error:
        raise UserError(f"Settings: {error}") from error


def gather_scene(context, original_meshes=frozenset()) -> gather.Gathered:
    props = context.scene.lightopt
    try:
        gathered = gather.gather_scene(context.evaluated_depsgraph_get(), props.target_strength,
                                       props.target_units, original_meshes)
    except image_targets.ImageTargetError as error:
        raise UserError(str(error)) from error
    except packing.PackingError as error:
        raise UserError(f"The scene cannot be used: {error}") from error
    if not gathered.sources:
        raise UserError("The scene has no mesh to light (lightopt reads visible, rendered "
                        "mesh objects).")
    return gathered


def native_scene(library_context: native.Context, arrays) -> native.Scene:
    """The arrays' goal on the geometry of the last press when the meshes are
    unchanged (no BVH or transport built again), else on a new one."""
    try:
        return session.geometries.scene(library_context, arrays)
    except native.LightoptError as error:
        raise UserError(f"The scene cannot be used: {error}") from error


def starting_lights(context, scene: native.Scene, options: native.Options):
    """The user's lamps (kept; free or fixed), lightopt's previous lamps
    when the run continues from them, and the starting grid.
    Returns (lights, user lamp objects, whether they are free, warnings)."""
    props = context.scene.lightopt
    optimise = props.user_lamps == "OPTIMISE"
    user = lamps.user_lamps(context.scene)
    flags = native.LIGHT_KEEP | (native.LIGHT_FREE_ALL if optimise else 0)
    try:
        parts = [lamps.lights_of(user, flags, scene)]
        if props.continue_previous:  # lightopt's own: an area lamp's size is free too
            parts.append(lamps.lights_of(lamps.lightopt_lamps(context.scene),
                                         native.LIGHT_FREE_ALL | native.LIGHT_FREE_SIZE, scene))
    except (ValueError, native.LightoptError) as error:
        raise UserError(f"Lamps: {error}") from error
    nx, ny = props.start_grid
    if nx > 0 and ny > 0:
        try:
            power = float(options.get(settings.GRID_POWER))
            parts.append(scene.grid_lights(nx, ny, power, options))
        except native.LightoptError as error:
            raise UserError(f"Starting grid: {error}") from error
    messages = []
    ignored = lamps.unsupported_lamps(context.scene)
    if ignored:
        messages.append(f"Not modelled (sun lamps; what of a lamp the solver leaves out): "
                        f"{'; '.join(ignored)}")
    return np.concatenate(parts), user, optimise, messages


def gather_target(context) -> gather.Gathered:
    """The gathered scene; a UserError when there is nothing to light for."""
    gathered = gather_scene(context)
    if not gathered.has_target:
        raise UserError("No mesh has a lightopt target: select meshes and press Create Target "
                        f"(the color attribute '{gather.TARGET_ATTRIBUTE}'), then paint it.")
    if not np.any(gathered.arrays.weight > 0):
        raise UserError(f"Every vertex weighs 0: paint the vertex group "
                        f"'{gather.WEIGHT_GROUP}' where the target matters.")
    return gathered


def geometry_job(gathered: gather.Gathered) -> jobs.GeometryJob | None:
    """The build of the gathered meshes' geometry (its BVH), started on a
    worker thread; None when the geometry of the last press is theirs. Once
    it is done, session.geometries.keep() makes prepare() use it."""
    if session.geometries.holds(gathered.arrays):
        return None
    return jobs.GeometryJob(session.library().context(), gathered.arrays).start()


def _target_scene(context, overrides=None, gathered=None):
    """The gathered scene (gathered now unless given) with its target, as a
    native scene, and the options; a UserError when there is nothing to
    light for."""
    library = session.library()
    gathered = gathered or gather_target(context)
    handle = library.context()
    scene = native_scene(handle, gathered.arrays)
    try:
        scene.set_mounting(gathered.mounting, gathered.regions)
    except native.LightoptError as error:
        raise UserError(f"Mounting: {error}") from error
    options = solver_options(handle, context.scene, overrides)
    if gathered.images:
        set_image_goal(context, gathered, scene, options)
    return handle, gathered, scene, options


def set_image_goal(context, gathered: gather.Gathered, scene: native.Scene, options: native.Options) -> None:
    """The meshes' target images, read at the target samples, as the
    scene's per-sample goal (the other meshes' painted goal blended)."""
    names = ", ".join(image.owner for image in gathered.images)
    if float(options.get("targets.spacing")) == 0.0:
        raise UserError(f"{names}: a target image is read at target samples: set Target Resolution "
                        "(targets.spacing) above 0, e.g. 0.1 m")
    props = context.scene.lightopt
    try:
        triangle, barycentric = scene.target_samples(options)
        target, weight = image_targets.scene_sample_goal(gathered.arrays, triangle, barycentric,
                                                         gathered.images, props.target_strength,
                                                         props.target_units)
        scene.set_sample_goal(options, target, weight)
    except (image_targets.ImageTargetError, native.LightoptError) as error:
        raise UserError(str(error)) from error


def prepare(context, overrides=None, gathered=None) -> Prepared:
    """Everything a run needs, or a UserError saying what is missing.
    gathered: the scene as gather_target() read it, when it was read already."""
    handle, gathered, scene, options = _target_scene(context, overrides, gathered)
    lights, user, optimise, messages = starting_lights(context, scene, options)
    if options.get("method") != "dynamic" and not np.any(
            lights["flags"] & native.LIGHT_FREE_ALL):
        raise UserError("ADAM and L-BFGS only move the lamps they start with: set a Starting "
                        "Grid, start from the last result, or let them optimize your lamps.")
    arrays = gathered.arrays
    largest = float((arrays.weight * arrays.target.mean(axis=1)).max())
    reason, gap = scene.unlit_targets(options)
    messages += results.unlit_lines(gathered.sources, arrays.weight, reason, gap)
    return Prepared(handle, scene, options, lights, user, optimise, largest, gathered,
                    (reason, gap), messages)


def start(context) -> None:
    """A run begins: the previous result is no longer what the panel shows."""
    context.scene.lightopt.result_text = ""
    session.last_run = None
    achieved.clear()


@dataclass
class LampsEvaluation:
    """What Evaluate Lamps evaluates: every lamp in the scene, as it is."""
    gathered: gather.Gathered
    scene: native.Scene
    options: native.Options
    lights: np.ndarray


def lamps_evaluation(context, gathered=None) -> LampsEvaluation:
    """gathered: as gather_target() read the scene, when it was read already."""
    _, gathered, scene, options = _target_scene(context, gathered=gathered)
    every = lamps.user_lamps(context.scene) + lamps.lightopt_lamps(context.scene)
    return LampsEvaluation(gathered, scene, options, lamps.lights_of(every, native.LIGHT_KEEP, scene))


def record_evaluation(context, evaluation: LampsEvaluation) -> "achieved.Shown":
    """The lamps against the target: both colour attributes and the
    per-object table."""
    scene, options = evaluation.scene, evaluation.options
    achieved.record(context, scene, options, evaluation.gathered, scene.unlit_targets(options),
                    evaluation.lights)
    return achieved.shown


def create_run(prepared: Prepared) -> native.Run:
    try:
        return prepared.scene.run(prepared.lights, prepared.options)
    except native.LightoptError as error:
        raise UserError(f"The run cannot start: {error}") from error


def _describe(summary, created: np.ndarray, story: str) -> str:
    """created: the result's lights lightopt made (not the user's)."""
    text = (f"{len(created)} lamps{lamps.type_counts(created)}, objective "
            f"{100.0 * summary.normalized_objective:.2f}% of the "
            f"dark scene after {summary.effective_iterations} iterations "
            f"({summary.evaluations} evaluations, {summary.wall_seconds:.1f} s)")
    text += f"; {story}" if story else ""
    return text + (" - cancelled, best so far" if summary.cancelled else "")


def _previous_lights(context, prepared: Prepared) -> np.ndarray:
    """The lamps a result would replace, as they light the scene now."""
    user = lamps.lights_of(prepared.user_lamps, native.LIGHT_KEEP, prepared.scene)
    ours = lamps.lights_of(lamps.lightopt_lamps(context.scene), native.LIGHT_FREE_ALL,
                           prepared.scene)
    return np.concatenate([user, ours])


def _keeps_previous(context, prepared: Prepared, lights: np.ndarray) -> str | None:
    """Why the lamps there are now stay (they light the target better than
    the run's result), or None when the result should replace them."""
    if not lamps.lightopt_lamps(context.scene):
        return None
    before = prepared.scene.evaluate(_previous_lights(context, prepared), prepared.options)
    after = prepared.scene.evaluate(lights, prepared.options)
    if before.normalized_objective + before.penalty > after.normalized_objective + after.penalty:
        return None
    return (f"Kept the {len(lamps.lightopt_lamps(context.scene))} lamps of the last result: "
            f"they reach {100.0 * before.normalized_objective:.2f}% of the dark scene, this run "
            f"only {100.0 * after.normalized_objective:.2f}%")


def apply_lights(context, lights, user_lamps, optimise, profiles: native.Scene) -> list:
    """profiles: the native scene whose IES profiles the lights name."""
    props = context.scene.lightopt
    return lamps.apply_lights(context.scene, lights, user_lamps, optimise, props.lamp_radius,
                              profiles)


def _explain_no_insertion(prepared: Prepared, lights: np.ndarray) -> None:
    threshold = float(prepared.options.get("insert.threshold"))
    if (len(lights) == len(prepared.lights) and prepared.options.get("method") == "dynamic"
            and prepared.largest_target <= threshold):
        prepared.messages.append(
            f"No light was inserted: the largest weighted target, {prepared.largest_target:.4g} "
            f"W/(m² sr), is below the Insertion Threshold {threshold:.4g}; lower the threshold.")


def _place(context, prepared: Prepared, lights: np.ndarray) -> tuple[np.ndarray, str | None]:
    """The run's lights as lamps, unless the lamps there now are better:
    then those stay. Returns the lights that light the scene and why the
    previous ones were kept (None when replaced)."""
    kept = _keeps_previous(context, prepared, lights)
    if kept:
        prepared.messages.append(kept)
        return _previous_lights(context, prepared), kept
    apply_lights(context, lights, prepared.user_lamps, prepared.optimise_user_lamps,
                 prepared.scene)
    return lights, None


def apply_result(context, prepared: Prepared, run: native.Run) -> str:
    """The run's lights as lamps, its candidates as arrows; the run kept for
    checkpoints, report and log. Returns a one-line description."""
    summary = run.summary()
    run_lights = run.lights()
    _explain_no_insertion(prepared, run_lights)
    lights, kept = _place(context, prepared, run_lights)
    candidates = run.candidates()
    overlay.draw_candidates(context.scene, candidates)
    # After the run: its transport is the scene's, so planning again is cheap.
    plan = prepared.scene.plan(prepared.options)
    log = run.log()
    phases = run.library.phases
    story = results.iteration_story(log, phases)
    # What the lamps' locks kept (the plan's lines say what else constrained
    # it) and what the level step did to the powers.
    locks = [line for line in run.explanation().splitlines()
             if line.startswith(("Locked:", "level:"))]
    session.last_run = session.LastRun(run, [o.name for o in prepared.user_lamps],
                                       prepared.optimise_user_lamps,
                                       int(summary.checkpoint_count), -1, prepared.messages,
                                       plan["lines"], results.plan_line(plan), story + locks)
    achieved.record(context, prepared.scene, prepared.options, prepared.gathered, prepared.unlit,
                 lights)
    made = run_lights[(run_lights["flags"] & native.LIGHT_KEEP) == 0]
    if len(made) == 0 and results.inserted(log, phases):
        prepared.messages.append(
            f"No light is left: the run merged away or removed every one of the "
            f"{results.inserted(log, phases)} lights it inserted (see Details)")
    text = _describe(summary, made, results.story_summary(story, log, phases))
    if kept:
        text = f"{kept} (this run: {text})"
    if len(candidates) == 0:
        # The arrows show where the next light would go: here, nowhere.
        text += "; no arrows: no vertex misses its target by more than the Insertion Threshold"
    context.scene.lightopt.result_text = text
    return text


def optimise_synchronously(context, overrides=None, report=None) -> tuple[str, Prepared]:
    """The whole optimisation on this thread (blender -b, scripts, tests):
    prepare, run, apply. report(Progress) is called now and then."""
    prepared = prepare(context, overrides)
    start(context)
    run = create_run(prepared)
    try:
        jobs.run_synchronously(run, report)
    except native.LightoptError as error:
        raise UserError(f"The run failed: {error}") from error
    return apply_result(context, prepared, run), prepared


def apply_checkpoint(context, index: int) -> str:
    last = session.last_run
    if last is None:
        raise UserError("No run to step through: optimize first (checkpoints are not saved "
                        "in the .blend file).")
    if not 0 <= index < last.checkpoint_count:
        raise UserError(f"Checkpoint {index} does not exist (0 to {last.checkpoint_count - 1}).")
    lights, objective = last.run.checkpoint(index)
    user = [context.scene.objects.get(name) for name in last.user_lamps]
    if any(o is None for o in user):
        raise UserError("A lamp of the run was deleted; checkpoints cannot be applied.")
    created = apply_lights(context, lights, user, last.optimise_user_lamps, last.run.scene)
    achieved.refresh(context, lights)
    last.checkpoint = index
    text = (f"Checkpoint {index}/{last.checkpoint_count - 1}: {len(created)} lamps, objective "
            f"{100.0 * objective:.2f}%")
    context.scene.lightopt.result_text = text
    return text
