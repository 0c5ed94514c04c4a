"""A run of the solver on a worker thread, watched from the UI thread.

The worker only calls into the library (ctypes releases the GIL while it
does) and writes a plain Progress snapshot under a lock; it never touches
bpy. The UI thread polls the snapshot from a timer, asks for the current
lights (lo_run_current_lights is safe during execute) and may cancel
(lo_run_cancel); a cancelled run still ends with its best lights.
"""
from __future__ import annotations

import threading
from dataclasses import dataclass

from .native import PHASES, Run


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

    @classmethod
    def from_native(cls, p) -> "Progress":
        return cls(evaluations=int(p.evaluations), effective_iteration=int(p.effective_iteration),
                   max_effective_iterations=int(p.max_effective_iterations),
                   phase=PHASES[p.phase] if 0 <= p.phase < len(PHASES) else "unknown",
                   light_count=int(p.light_count),
                   normalized_objective=float(p.normalized_objective),
                   best_normalized_objective=float(p.best_normalized_objective),
                   elapsed_seconds=float(p.elapsed_seconds))

    @property
    def fraction(self) -> float:
        """How far the run is, 0..1, by effective iteration (0 when unknown)."""
        if self.max_effective_iterations <= 0:
            return 0.0
        return min(1.0, max(0.0, self.effective_iteration / self.max_effective_iterations))

    def describe(self) -> str:
        return (f"{self.light_count} lights, iteration {self.effective_iteration}/"
                f"{self.max_effective_iterations}, {self.phase}, objective "
                f"{100.0 * self.normalized_objective:.2f}% (best "
                f"{100.0 * self.best_normalized_objective:.2f}%)")


class Job:
    """Runs run.execute() on a daemon thread."""

    def __init__(self, run: Run):
        self.run = run
        self._lock = threading.Lock()
        self._progress = Progress()
        self._done = threading.Event()
        self.summary = None
        self.error: Exception | None = None
        self.cancel_requested = False
        self._thread = threading.Thread(target=self._work, name="lightopt-run", daemon=True)

    def start(self) -> "Job":
        self._thread.start()
        return self

    def _on_progress(self, native_progress) -> bool:
        snapshot = Progress.from_native(native_progress)
        with self._lock:
            self._progress = snapshot
        return False  # cancelling goes through lo_run_cancel

    def _work(self) -> None:
        try:
            self.summary = self.run.execute(self._on_progress)
        except Exception as error:  # LightoptError, or a bug: the UI reports either
            self.error = error
        finally:
            self._done.set()

    @property
    def progress(self) -> Progress:
        with self._lock:
            return self._progress

    @property
    def finished(self) -> bool:
        return self._done.is_set()

    def wait(self, timeout: float | None = None) -> bool:
        return self._done.wait(timeout)

    def cancel(self) -> None:
        self.cancel_requested = True
        self.run.cancel()

    def current_lights(self):
        return self.run.current_lights()


def run_synchronously(run: Run, report=None, every: int = 50):
    """execute() on this thread (blender -b), handing report(Progress) every
    `every` evaluations. Returns the summary."""
    def on_progress(native_progress) -> bool:
        if report is not None and native_progress.evaluations % every == 0:
            report(Progress.from_native(native_progress))
        return False
    return run.execute(on_progress)
