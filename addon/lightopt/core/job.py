"""Work for the solver on a worker thread, watched from the UI thread: the
geometry's build (its BVH) and the run.

A run's worker makes one call, lo_run_execute without a progress callback:
ctypes releases the GIL for it, and the worker never runs Python (nor bpy)
until the run ends, so it neither waits for the UI's GIL nor holds it. The
UI thread polls from a timer: lo_run_progress, lo_run_current_lights (both
safe during execute) and lo_run_cancel; a cancelled run still ends with its
best lights. A build (the geometry's BVH, the indirect-light transport)
is watched alike: the library's own callback stores its fraction in an
lo_build_watch and reads its cancel there, so no Python runs on its threads.
"""
from __future__ import annotations

import threading
from dataclasses import dataclass

from .native import Context, Geometry, LoBuildWatch, Options, Run, Scene


@dataclass(frozen=True)
class Progress:
    evaluations: int = 0
    effective_iteration: int = 0
    max_effective_iterations: int = 0
    phase: str = "start"
    light_count: int = 0
    normalized_objective: float = 1.0
    best_normalized_objective: float = 1.0
    elapsed_seconds: float = 0.0
    build_fraction: float = 0.0  # of the indirect-light transport, while phase is "build"

    @classmethod
    def from_native(cls, p, phases: tuple[str, ...]) -> "Progress":
        """From an lo_progress; phases: the library's names (Library.phases)."""
        phase = phases[p.phase] if 0 <= p.phase < len(phases) else "unknown"
        building = phase == "build"
        if p.evaluations == 0 and not building:  # nothing yet: lo_progress is all zero
            return cls()
        if p.evaluations == 0:  # the transport is traced before the first evaluation
            return cls(phase="build", build_fraction=float(p.build_fraction),
                       max_effective_iterations=int(p.max_effective_iterations),
                       elapsed_seconds=float(p.elapsed_seconds))
        return cls(evaluations=int(p.evaluations), effective_iteration=int(p.effective_iteration),
                   max_effective_iterations=int(p.max_effective_iterations),
                   phase=phase,
                   light_count=int(p.light_count),
                   normalized_objective=float(p.normalized_objective),
                   best_normalized_objective=float(p.best_normalized_objective),
                   elapsed_seconds=float(p.elapsed_seconds),
                   build_fraction=float(p.build_fraction))

    @property
    def fraction(self) -> float:
        """How far the run is, 0..1, by effective iteration (0 when unknown)."""
        if self.max_effective_iterations <= 0:
            return 0.0
        return min(1.0, max(0.0, self.effective_iteration / self.max_effective_iterations))

    def describe(self) -> str:
        if self.phase == "build":
            return (f"tracing indirect light for the first light, "
                    f"{100.0 * self.build_fraction:.0f}% (once per geometry)")
        return (f"{self.light_count} lights, iteration {self.effective_iteration}/"
                f"{self.max_effective_iterations}, {self.phase}, objective "
                f"{100.0 * self.normalized_objective:.2f}% (best "
                f"{100.0 * self.best_normalized_objective:.2f}%)")


@dataclass(frozen=True)
class BuildProgress:
    what: str  # what is built, for people
    fraction: float = 0.0

    def describe(self) -> str:
        return f"{self.what}, {100.0 * self.fraction:.0f}% (once per geometry)"


class _Worker:
    """Runs self._call() on a daemon thread; its result, or the error it
    raised, is kept for the UI thread."""

    def __init__(self, name: str):
        self._done = threading.Event()
        self.result = None
        self.error: Exception | None = None
        self.cancel_requested = False
        self._thread = threading.Thread(target=self._work, name=name, daemon=True)

    def start(self):
        self._thread.start()
        return self

    def _call(self):
        raise NotImplementedError

    def _work(self) -> None:
        try:
            self.result = self._call()
        except Exception as error:  # LightoptError, or a bug: the UI reports either
            self.error = error
        finally:
            self._done.set()

    @property
    def finished(self) -> bool:
        return self._done.is_set()

    def wait(self, timeout: float | None = None) -> bool:
        return self._done.wait(timeout)

    def cancel(self) -> None:
        self.cancel_requested = True


class _BuildJob(_Worker):
    """A build that tells its progress to a native LoBuildWatch, polled
    here; a cancel stops it (error: native.Cancelled) and keeps nothing."""
    WHAT = ""

    def __init__(self, name: str):
        super().__init__(name)
        self._watch = LoBuildWatch()

    def cancel(self) -> None:
        super().cancel()
        self._watch.cancel = 1

    @property
    def progress(self) -> BuildProgress:
        return BuildProgress(self.WHAT, max(0.0, float(self._watch.fraction)))


class GeometryJob(_BuildJob):
    """Builds the geometry of packing.SceneArrays (its BVH)."""
    WHAT = "building the scene's ray-tracing structure (BVH)"

    def __init__(self, context: Context, arrays):
        super().__init__("lightopt-geometry")
        self._context, self._arrays = context, arrays

    def _call(self) -> Geometry:
        return Geometry.from_arrays(self._context, self._arrays, self._watch)


class PrepareJob(_BuildJob):
    """Traces what evaluating lights on a scene needs (Scene.prepare: the
    indirect-light transport), so that the evaluation after it, on the UI
    thread, traces nothing."""
    WHAT = "tracing indirect light"

    def __init__(self, scene: Scene, options: Options, every_vertex: bool):
        super().__init__("lightopt-prepare")
        self._scene, self._options, self._every_vertex = scene, options, every_vertex

    def _call(self) -> None:
        self._scene.prepare(self._options, self._every_vertex, self._watch)


class Job(_Worker):
    """Runs run.execute() on a daemon thread."""

    def __init__(self, run: Run):
        super().__init__("lightopt-run")
        self.run = run

    def _call(self):
        return self.run.execute()

    @property
    def summary(self):
        return self.result

    @property
    def progress(self) -> Progress:
        return Progress.from_native(self.run.progress(), self.run.library.phases)

    def cancel(self) -> None:
        super().cancel()
        self.run.cancel()

    def current_lights(self):
        return self.run.current_lights()


def run_synchronously(run: Run, report=None):
    """execute() on this thread (blender -b), handing report(Progress) the
    first evaluation of each effective iteration. Returns the summary."""
    reported = [-1]

    def on_progress(native_progress) -> bool:
        if native_progress.effective_iteration != reported[0]:
            reported[0] = native_progress.effective_iteration
            report(Progress.from_native(native_progress, run.library.phases))
        return False
    return run.execute(on_progress if report is not None else None)
