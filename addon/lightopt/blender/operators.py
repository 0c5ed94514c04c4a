"""Operators of the panel. Every operator that changes the scene is one
undo step; every failure is reported (self.report) and changes nothing."""

import time

import bpy
import numpy as np
from bpy.props import EnumProperty

from ..core import job as jobs
from ..core import native, units
from . import gather, lamps, overlay, properties, results, session, solve
from .session import UserError


def _selected_meshes(context) -> list:
    """The selected mesh objects, with Object Mode entered so that edits made
    in Edit or Paint mode are in their meshes."""
    meshes = [o for o in context.selected_objects if o.type == "MESH"]
    if not meshes:
        raise UserError("Select one or more mesh objects first.")
    _object_mode(context)
    return meshes


def _active_mesh(context):
    """The active mesh object, with Object Mode entered (see _selected_meshes)."""
    obj = context.active_object
    if obj is None or obj.type != "MESH":
        raise UserError("Make a mesh object active first.")
    _object_mode(context)
    return obj


def _object_mode(context) -> None:
    if context.object is not None and context.object.mode != "OBJECT":
        bpy.ops.object.mode_set(mode="OBJECT")


def ensure_target(mesh):
    """The target attribute (POINT, FLOAT_COLOR), made black when missing:
    a fresh target asks for darkness until light is painted onto it."""
    attribute = mesh.color_attributes.get(gather.TARGET_ATTRIBUTE)
    if attribute is not None and (attribute.domain != "POINT"
                                  or attribute.data_type != "FLOAT_COLOR"):
        mesh.color_attributes.remove(attribute)
        attribute = None
    if attribute is None:
        attribute = mesh.color_attributes.new(gather.TARGET_ATTRIBUTE, "FLOAT_COLOR", "POINT")
        black = np.zeros((len(mesh.vertices), 4), np.float32)
        black[:, 3] = 1.0
        attribute.data.foreach_set("color", black.ravel())
    mesh.color_attributes.active_color = attribute
    return attribute


class _Operator(bpy.types.Operator):
    """Turns a UserError or LightoptError into a report and CANCELLED."""

    def execute(self, context):
        return self.reported(self.run, context)

    def reported(self, step, context) -> set:
        """step(context) -> message or None, its failure reported."""
        try:
            message = step(context)
        except (UserError, native.LightoptError) as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        if message:
            self.report({"INFO"}, message)
        return {"FINISHED"}


class _SceneOperator(_Operator):
    """An _Operator that changes the scene: one undo step."""
    bl_options = {"REGISTER", "UNDO"}


class _GeometryFirst:
    """For a press that reads the scene's geometry and evaluates lights on
    it. In a window the slow native parts run on worker threads, watched
    (session.job: progress in the sidebar and the status bar; Esc or Cancel
    stops them and nothing changes): first the meshes' BVH, when they are
    not those of the last press; then, after setup(), what conclude() will
    evaluate (Scene.prepare: the indirect-light transport, once per
    geometry); then conclude() on the UI thread. Run as a script or in
    blender -b, run() does all on the calling thread."""
    _watching = False
    _gathered = None

    @classmethod
    def poll(cls, context):
        return session.job is None  # one build or run at a time

    def gather(self, context):
        return solve.gather_target(context)

    def gathered(self, context):
        """What invoke() gathered, or (scripts, blender -b) a gather now."""
        if self._gathered is None:
            self._gathered = self.gather(context)
        return self._gathered

    def setup(self, context) -> None:
        """Reads the scene for conclude() (bpy: the UI thread)."""

    def evaluates(self):
        """(scene, options, every_vertex) of what conclude() evaluates, or
        None when it evaluates no light."""
        return None

    def conclude(self, context) -> str | None:
        raise NotImplementedError

    def run(self, context):
        self.setup(context)
        return self.conclude(context)

    def after_build(self, context) -> set:
        """The geometry is kept: setup(), then the trace on a worker."""
        try:
            self.setup(context)
            evaluated = self.evaluates()
        except (UserError, native.LightoptError) as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        if evaluated is None:
            return self.reported(self.conclude, context)
        session.job = jobs.PrepareJob(*evaluated).start()
        self.watch(context)
        return {"RUNNING_MODAL"}

    def invoke(self, context, event):
        if bpy.app.background:  # modal handlers never run there
            return self.execute(context)
        try:
            build = solve.geometry_job(self.gathered(context))
        except (UserError, native.LightoptError) as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        if build is None:
            return self.after_build(context)
        session.job = build
        self.watch(context)
        return {"RUNNING_MODAL"}

    def watch(self, context) -> None:
        """Watches session.job from a timer (once per press: a second job
        goes on in the same watch)."""
        if self._watching:
            return
        self._watching = True
        session.progress_text = "Starting..."
        self._next_status = time.monotonic() + STATUS_SECONDS
        wm = context.window_manager
        self._timer = wm.event_timer_add(0.1, window=context.window)
        wm.modal_handler_add(self)
        wm.progress_begin(0, 1000)

    def modal(self, context, event):
        job = session.job
        if event.type == "ESC" and event.value == "PRESS":
            job.cancel()
            return {"RUNNING_MODAL"}
        if event.type != "TIMER":
            return {"PASS_THROUGH"}
        if not job.finished:
            self.show_progress(context, job)
            return {"RUNNING_MODAL"}
        return self.job_finished(context, job)

    def show_progress(self, context, job) -> None:
        """The job's progress in the sidebar and the status bar, every
        STATUS_SECONDS (a redraw costs the solver's threads CPU time)."""
        now = time.monotonic()
        if now < self._next_status:
            return
        self._next_status = now + STATUS_SECONDS
        session.progress_text = job.progress.describe()
        context.window_manager.progress_update(int(1000 * job.progress.fraction))
        if context.workspace is not None:
            context.workspace.status_text_set(f"lightopt: {session.progress_text} "
                                              "(Esc to stop)")

    def job_finished(self, context, job) -> set:
        """A build ended: the geometry kept and after_build(), or the trace
        done and conclude(); or why not. A next step that watches a job of
        its own keeps the watch."""
        if job.error is None:
            if isinstance(job, jobs.GeometryJob):
                session.geometries.keep(self._gathered.arrays, job.result)
            session.job_done()
            result = (self.after_build(context) if isinstance(job, jobs.GeometryJob)
                      else self.reported(self.conclude, context))
            if "RUNNING_MODAL" not in result:
                self.stop_watching(context)
            return result
        self.stop_watching(context)
        if isinstance(job.error, native.Cancelled):
            self.report({"INFO"}, f"Cancelled while {job.progress.what}: nothing changed")
        else:
            self.report({"ERROR"}, str(job.error))
        return {"CANCELLED"}

    def stop_watching(self, context) -> None:
        session.job_done()
        if not self._watching:
            return
        self._watching = False
        wm = context.window_manager
        wm.event_timer_remove(self._timer)
        wm.progress_end()
        if context.workspace is not None:
            context.workspace.status_text_set(None)

    def cancel(self, context):  # Blender closes the window or the file
        session.job.cancel()
        session.job.wait()
        self.stop_watching(context)


class LIGHTOPT_OT_retry_library(_Operator):
    bl_idname = "lightopt.retry_library"
    bl_label = "Retry Loading liblightopt"
    bl_description = "Look for liblightopt.so again (after building or installing it)"

    def run(self, context):
        try:
            library = native.load(reload=True)
        except native.LibraryNotFound as error:
            raise UserError(str(error)) from error
        try:
            properties.register_solver(session.registry())
        except ValueError as error:
            raise UserError(str(error)) from error
        session.settings_error = ""
        return f"Loaded {library.path} (lightopt {library.version})"


class LIGHTOPT_OT_target_create(_SceneOperator):
    bl_idname = "lightopt.target_create"
    bl_label = "Create Target"
    bl_description = (f"Give the selected meshes the color attribute "
                      f"'{gather.TARGET_ATTRIBUTE}' (black: keep dark until painted)")

    def run(self, context):
        meshes = _selected_meshes(context)
        for obj in meshes:
            ensure_target(obj.data)
        return f"Target on {len(meshes)} mesh(es)"


class LIGHTOPT_OT_target_paint(_SceneOperator):
    bl_idname = "lightopt.target_paint"
    bl_label = "Paint Target"
    bl_description = "Vertex Paint the target of the active mesh with Blender's brushes"

    def run(self, context):
        obj = _active_mesh(context)
        ensure_target(obj.data)
        bpy.ops.object.mode_set(mode="VERTEX_PAINT")
        brush = context.tool_settings.vertex_paint.brush
        if brush is not None:
            brush.color = (1.0, 1.0, 1.0)  # white: full target strength
        return None


class LIGHTOPT_OT_target_clear(_SceneOperator):
    bl_idname = "lightopt.target_clear"
    bl_label = "Clear Target"
    bl_description = "Remove the target attribute from the selected meshes"

    def run(self, context):
        meshes = _selected_meshes(context)
        cleared = 0
        for obj in meshes:
            attribute = obj.data.color_attributes.get(gather.TARGET_ATTRIBUTE)
            if attribute is not None:
                obj.data.color_attributes.remove(attribute)
                cleared += 1
        return f"Cleared the target of {cleared} mesh(es)"


class LIGHTOPT_OT_target_from_lighting(_GeometryFirst, _SceneOperator):
    bl_idname = "lightopt.target_from_lighting"
    bl_label = "Target From Lighting"
    bl_description = ("Set the target of the selected meshes to what the lamps in the "
                      "scene give now (direct light, as the solver computes it)")

    def gather(self, context):
        names = frozenset(o.name for o in _selected_meshes(context))
        return solve.gather_scene(context, original_meshes=names)

    def setup(self, context) -> None:
        handle = session.library().context()
        self._scene = solve.native_scene(handle, self.gathered(context).arrays)
        every_lamp = lamps.user_lamps(context.scene) + lamps.lightopt_lamps(context.scene)
        self._lights = lamps.lights_of(every_lamp, native.LIGHT_KEEP, self._scene)
        self._options = solve.solver_options(handle, context.scene)

    def evaluates(self):
        return (self._scene, self._options, True) if len(self._lights) else None

    def conclude(self, context):
        names = {o.name for o in _selected_meshes(context)}
        gathered = self.gathered(context)
        radiance = self._scene.evaluate(self._lights, self._options, radiance=True).radiance
        props = context.scene.lightopt
        written = 0
        for source in gathered.sources:
            if source.name not in names or source.instance:
                continue
            rows = slice(source.start, source.start + source.count)
            colour = units.target_colour(radiance[rows], props.target_strength,
                                         props.target_units, gathered.arrays.albedo[rows])
            rgba = np.ones((source.count, 4), np.float32)
            rgba[:, :3] = colour
            mesh = bpy.data.objects[source.name].data
            ensure_target(mesh).data.foreach_set("color", rgba.ravel())
            mesh.update()
            written += 1
        return f"Target set from {len(self._lights)} lamp(s) on {written} mesh(es)"


class LIGHTOPT_OT_weight_show(_SceneOperator):
    bl_idname = "lightopt.weight_show"
    bl_label = "Show Weight"
    bl_description = (f"Weight Paint the vertex group '{gather.WEIGHT_GROUP}' of the active "
                      "mesh (made at weight 1 where the mesh has a target)")

    def run(self, context):
        obj = _active_mesh(context)
        group = obj.vertex_groups.get(gather.WEIGHT_GROUP)
        if group is None:
            group = obj.vertex_groups.new(name=gather.WEIGHT_GROUP)
            if obj.data.color_attributes.get(gather.TARGET_ATTRIBUTE) is not None:
                # The weight the mesh had without the group: 1 everywhere.
                group.add(list(range(len(obj.data.vertices))), 1.0, "REPLACE")
        obj.vertex_groups.active_index = group.index
        bpy.ops.object.mode_set(mode="WEIGHT_PAINT")
        return None


class LIGHTOPT_OT_find_candidates(_GeometryFirst, _SceneOperator):
    bl_idname = "lightopt.find_candidates"
    bl_label = "Find Candidates"
    bl_description = ("Show where lights would be inserted for the lamps in the scene now "
                      "(arrows from vertex to proposed light, red to green by difference)")

    def setup(self, context) -> None:
        self._prepared = prepared = solve.prepare(context, gathered=self.gathered(context))
        self._lights = prepared.lights
        if not context.scene.lightopt.continue_previous:  # prepare() left lightopt's lamps out
            self._lights = np.concatenate([self._lights, lamps.lights_of(
                lamps.lightopt_lamps(context.scene), native.LIGHT_FREE_ALL, prepared.scene)])

    def evaluates(self):
        return ((self._prepared.scene, self._prepared.options, False) if len(self._lights)
                else None)

    def conclude(self, context):
        candidates = self._prepared.scene.find_candidates(self._lights, self._prepared.options)
        total, _ = candidates.counts()
        overlay.draw_candidates(context.scene, candidates.shown())
        return f"{total} candidates above the threshold"


class LIGHTOPT_OT_evaluate(_GeometryFirst, _SceneOperator):
    bl_idname = "lightopt.evaluate"
    bl_label = "Evaluate Lamps"
    bl_description = (f"Compute what the lamps in the scene give now: the color attributes "
                      f"'{results.RESULT_ATTRIBUTE}' (achieved light, in the target's unit) and "
                      f"'{results.RATIO_ATTRIBUTE}' (achieved / target as false color), and the "
                      "table per object")

    def setup(self, context) -> None:
        self._evaluation = solve.lamps_evaluation(context, self.gathered(context))

    def evaluates(self):
        evaluation = self._evaluation
        return (evaluation.scene, evaluation.options, True) if len(evaluation.lights) else None

    def conclude(self, context):
        shown = solve.record_evaluation(context, self._evaluation)
        return f"Evaluated {len(shown.rows)} object(s) with a target"


# A run in progress shows its progress in the status bar this often, the
# first time after as long (every window frame costs CPU time with software
# OpenGL: at 0.5 s from the start, the panel took 1.8x the batch's time), and
# redraws the viewports (the sidebar's progress, the moving lights) so that
# drawing takes at most this share of the time.
STATUS_SECONDS = 2.0
VIEWPORT_SHARE = 0.05
# The first redraw with the moving lights waits this long: a short run shows
# its lamps when it is done and costs no frame on the way (a frame of a
# furnished room with software OpenGL costs about a CPU-second).
PREVIEW_DELAY_SECONDS = 3.0


class LIGHTOPT_OT_optimize(_GeometryFirst, bpy.types.Operator):
    """Two stages on worker threads, both shown and cancellable: the
    geometry's build (_GeometryFirst; skipped when the meshes are those of
    the last press), then the run, which traces the transport itself."""
    bl_idname = "lightopt.optimize"
    bl_label = "Optimize"
    bl_description = ("Place and optimize lamps for the target (Esc or Cancel stops "
                      "with the best lamps so far)")
    bl_options = {"REGISTER", "UNDO"}

    _next_viewport = 0.0

    def _fail(self, error) -> set:
        self.report({"ERROR"}, str(error))
        return {"CANCELLED"}

    def execute(self, context):
        """The synchronous path: blender -b, scripts, tests."""
        try:
            text, prepared = solve.optimise_synchronously(
                context, report=lambda p: print("lightopt:", p.describe(), flush=True))
        except (UserError, native.LightoptError) as error:
            return self._fail(error)
        for message in prepared.messages:
            self.report({"WARNING"}, message)
        self.report({"INFO"}, text)
        return {"FINISHED"}

    def after_build(self, context) -> set:
        """The run, on the geometry now kept. Nothing in the scene changes
        before this (a build cancelled or failed leaves it as it was)."""
        try:
            self._prepared = solve.prepare(context, gathered=self.gathered(context))
            solve.start(context)
            session.job = jobs.Job(solve.create_run(self._prepared)).start()
        except (UserError, native.LightoptError) as error:
            return self._fail(error)
        self.watch(context)
        self._next_viewport = time.monotonic() + PREVIEW_DELAY_SECONDS
        from . import preview
        preview.enable()
        return {"RUNNING_MODAL"}

    def show_progress(self, context, job) -> None:
        """Besides the progress (_GeometryFirst), the moving lights, which
        redraw the viewports, rarely: a viewport redraw takes CPU time from
        the solver's threads (all of it with software OpenGL, about a
        CPU-second a frame of the small office under Xvfb: redrawn at every
        tick, a run took 3.5 times as long as in batch; docs/RESULTS.md)."""
        super().show_progress(context, job)
        from . import preview
        now = time.monotonic()
        if isinstance(job, jobs.Job) and now >= self._next_viewport and preview.drawn():
            # Spaced so that redrawing takes at most VIEWPORT_SHARE of the time.
            self._next_viewport = now + max(STATUS_SECONDS,
                                            preview.frame_seconds / VIEWPORT_SHARE)
            preview.set_lights(job.current_lights())  # tags the viewports, sidebar included

    def job_finished(self, context, job) -> set:
        if isinstance(job, jobs.GeometryJob):
            return super().job_finished(context, job)
        self.stop_watching(context)
        if job.error is not None:
            return self._fail(job.error)
        try:
            text = solve.apply_result(context, self._prepared, job.run)
        except (UserError, native.LightoptError) as error:
            return self._fail(error)
        for message in self._prepared.messages:
            self.report({"WARNING"}, message)
        self.report({"INFO"}, text)
        return {"FINISHED"}

    def stop_watching(self, context) -> None:
        from . import preview
        preview.disable()
        super().stop_watching(context)


class LIGHTOPT_OT_cancel(bpy.types.Operator):
    bl_idname = "lightopt.cancel"
    bl_label = "Cancel"
    bl_description = ("Stop the run (the best lamps so far are kept) or the build before it "
                      "(nothing changes)")

    @classmethod
    def poll(cls, context):
        return session.job is not None

    def execute(self, context):
        session.job.cancel()
        return {"FINISHED"}


class LIGHTOPT_OT_checkpoint(_SceneOperator):
    bl_idname = "lightopt.checkpoint"
    bl_label = "Checkpoint"
    bl_description = "Put the lamps of another checkpoint of the last run into the scene"

    step: EnumProperty(items=[("FIRST", "First", ""), ("PREVIOUS", "Previous", ""),
                              ("NEXT", "Next", ""), ("LAST", "Last", "")], default="NEXT")

    @classmethod
    def poll(cls, context):
        return session.last_run is not None and session.job is None

    def run(self, context):
        last = session.last_run
        current = last.checkpoint if last.checkpoint >= 0 else last.checkpoint_count - 1
        index = {"FIRST": 0, "PREVIOUS": current - 1, "NEXT": current + 1,
                 "LAST": last.checkpoint_count - 1}[self.step]
        index = min(max(index, 0), last.checkpoint_count - 1)
        return solve.apply_checkpoint(context, index)


CLASSES = (LIGHTOPT_OT_retry_library, LIGHTOPT_OT_target_create, LIGHTOPT_OT_target_paint,
           LIGHTOPT_OT_target_clear, LIGHTOPT_OT_target_from_lighting, LIGHTOPT_OT_weight_show,
           LIGHTOPT_OT_find_candidates, LIGHTOPT_OT_evaluate, LIGHTOPT_OT_optimize,
           LIGHTOPT_OT_cancel, LIGHTOPT_OT_checkpoint)
