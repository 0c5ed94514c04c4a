"""The ctypes bridge to liblightopt (native/include/lightopt.h).

Nothing here imports bpy: the bridge, like everything in `core`, runs in
Blender's Python and in /usr/bin/python3 alike, so it is tested without
Blender.

Every lo_* function gets its argtypes and restype below; every status that is
not LO_OK becomes a LightoptError (a subclass per status) carrying the
context's lo_last_error text. Handles are owned by small Python objects that
free them when closed or collected.

Where the library comes from:
  1. the file named by the environment variable LIGHTOPT_LIBRARY, else
  2. the file named by the add-on preferences' Library Path
     (`configured_path`); a named file that is missing or does not load is
     an error saying so, and no other copy is tried;
  3. with neither, the first that exists of lib/LIBRARY_NAME inside the
     add-on (scripts/install-addon.sh and the extension zip put it there) and
     build/native/LIBRARY_NAME of the repository the add-on lives in (an
     add-on used straight from a checkout).
LIBRARY_NAME is the platform's file name (core/platforms.py).
"""
from __future__ import annotations

import ctypes
import json
import os
import threading
import weakref
from ctypes import (POINTER, Structure, c_char_p, c_double, c_float, c_int, c_int32, c_size_t,
                    c_uint32, c_uint64, c_void_p)
from pathlib import Path

import numpy as np

from .platforms import library_file_name

# The header this file follows: a library of the same major version with at
# least this minor (lo_version) has every function and layout used here.
VERSION_MAJOR = 3
VERSION_MINOR = 2
LIBRARY_NAME = library_file_name()
ENV_LIBRARY = "LIGHTOPT_LIBRARY"
configured_path = ""  # the add-on preferences' Library Path; "" when not set

LO_OK = 0
LIGHT_FREE_POSITION = 1
LIGHT_FREE_POWER = 2
LIGHT_FREE_COLOR = 4
LIGHT_KEEP = 8
LIGHT_FREE_DIRECTION = 16
LIGHT_FREE_SIZE = 32
LIGHT_FREE_ALL = LIGHT_FREE_POSITION | LIGHT_FREE_POWER | LIGHT_FREE_COLOR
# lo_scene_set_mounting's per-triangle mask.
MOUNT_NONE, MOUNT_CEILING, MOUNT_WALL = 0, 1, 2

# lo_light_type and lo_area_shape
LIGHT_POINT, LIGHT_SPOT, LIGHT_AREA = 0, 1, 2
AREA_RECTANGLE, AREA_DISK = 0, 1

# ---- errors ------------------------------------------------------------------

class LightoptError(Exception):
    """A failed lo_* call: status is the lo_status, the text is lo_last_error."""

    status = None

    def __init__(self, message, status=None):
        super().__init__(message)
        if status is not None:
            self.status = status


class InvalidArgument(LightoptError):
    status = 1


class InvalidScene(LightoptError):
    status = 2


class FileError(LightoptError):
    status = 3


class OutOfMemory(LightoptError):
    status = 4


class InternalError(LightoptError):
    status = 5


class Cancelled(LightoptError):
    """The caller's progress callback stopped the call (a geometry build)."""
    status = 6


_ERRORS = {cls.status: cls for cls in (InvalidArgument, InvalidScene, FileError, OutOfMemory,
                                       InternalError, Cancelled)}


class LibraryNotFound(LightoptError):
    """liblightopt could not be found or loaded; the text says how to fix it."""


# ---- structs (the layouts of lightopt.h) --------------------------------------

class LoSpot(Structure):
    _fields_ = [("size", c_double), ("blend", c_double)]


class LoArea(Structure):
    _fields_ = [("shape", c_uint32), ("reserved", c_uint32), ("size", c_double * 2)]


class LoLight(Structure):
    _fields_ = [("size", c_uint32), ("type", c_uint32), ("position", c_double * 3),
                ("orientation", c_double * 4), ("power", c_double), ("color", c_double * 3),
                ("flags", c_uint32), ("ies", c_uint32), ("min_power", c_double),
                ("max_power", c_double), ("spot", LoSpot), ("area", LoArea)]


class LoEvaluation(Structure):
    _fields_ = [("objective", c_double), ("dark_objective", c_double),
                ("normalized_objective", c_double), ("penalty", c_double)]


class LoCandidate(Structure):
    _fields_ = [("vertex_position", c_double * 3), ("light_position", c_double * 3),
                ("delta", c_double), ("probability", c_double), ("color", c_float * 4),
                ("vertex_index", c_uint32), ("selected", c_int32)]


class LoLogRow(Structure):
    _fields_ = [("evaluation", c_uint64), ("effective_iteration", c_int32), ("phase", c_int32),
                ("objective", c_double), ("normalized_objective", c_double),
                ("light_count", c_uint32), ("elapsed_seconds", c_double)]


class LoProgress(Structure):
    _fields_ = [("evaluations", c_uint64), ("effective_iteration", c_int32),
                ("max_effective_iterations", c_int32), ("phase", c_int32),
                ("light_count", c_uint32), ("objective", c_double),
                ("normalized_objective", c_double), ("best_normalized_objective", c_double),
                ("elapsed_seconds", c_double), ("build_fraction", c_double)]


class LoRunSummary(Structure):
    _fields_ = [("evaluations", c_uint64), ("effective_iterations", c_int32),
                ("cancelled", c_int32), ("light_count", c_uint32),
                ("checkpoint_count", c_uint32), ("objective", c_double),
                ("normalized_objective", c_double), ("penalty", c_double),
                ("wall_seconds", c_double)]


# numpy views of the same layouts: lights, candidates and log rows travel as
# structured arrays, so no Python loop touches them element by element.
LIGHT_DTYPE = np.dtype(LoLight)
CANDIDATE_DTYPE = np.dtype(LoCandidate)
LOG_ROW_DTYPE = np.dtype(LoLogRow)

PROGRESS_FN = ctypes.CFUNCTYPE(c_int, POINTER(LoProgress), c_void_p)
BUILD_PROGRESS_FN = ctypes.CFUNCTYPE(c_int, c_double, c_void_p)


class LoBuildWatch(Structure):
    """Polled from the UI thread while a build runs on another: the library
    stores the fraction built; cancel = 1 stops it. The build's threads never
    run Python (no callback, so they never wait for the GIL)."""
    _fields_ = [("fraction", c_double), ("cancel", c_int32)]


def _watched(library, watch):
    """The (progress, user_data) arguments that tell a build's progress to
    watch: the library's own lo_build_watch_progress, or none."""
    if watch is None:
        return BUILD_PROGRESS_FN(), None
    return ctypes.cast(library.lo_build_watch_progress, BUILD_PROGRESS_FN), ctypes.byref(watch)

_ctx, _opt, _geometry, _scene, _cand, _run = (c_void_p,) * 6
_f32, _u32, _f64 = POINTER(c_float), POINTER(c_uint32), POINTER(c_double)
_status = c_int

# name: (restype, argtypes)
_FUNCTIONS = {
    "lo_version": (None, [POINTER(c_int), POINTER(c_int)]),
    "lo_version_string": (c_char_p, []),
    "lo_phase_name": (c_char_p, [c_int32]),
    "lo_light_init": (_status, [POINTER(LoLight), c_uint32]),
    "lo_light_parameter_count": (_status, [c_uint32, POINTER(c_size_t)]),
    "lo_context_create": (_status, [POINTER(c_void_p)]),
    "lo_context_destroy": (None, [_ctx]),
    "lo_last_error": (c_char_p, [_ctx]),
    "lo_option_count": (c_size_t, []),
    "lo_option_describe": (_status, [c_size_t, POINTER(c_char_p), POINTER(c_char_p),
                                     POINTER(c_char_p)]),
    "lo_options_json": (_status, [c_char_p, c_size_t, POINTER(c_size_t)]),
    "lo_options_create": (_status, [_ctx, POINTER(c_void_p)]),
    "lo_options_destroy": (None, [_opt]),
    "lo_options_set": (_status, [_opt, c_char_p, c_char_p]),
    "lo_options_get": (_status, [_opt, c_char_p, ctypes.c_char_p, c_size_t]),
    "lo_geometry_create": (_status, [_ctx, c_size_t, _f32, _f32, _f32, c_size_t, _u32,
                                     POINTER(c_void_p)]),
    "lo_geometry_create_with_progress": (_status, [_ctx, c_size_t, _f32, _f32, _f32, c_size_t,
                                                   _u32, BUILD_PROGRESS_FN, c_void_p,
                                                   POINTER(c_void_p)]),
    "lo_build_watch_progress": (c_int, [c_double, c_void_p]),
    "lo_geometry_retain": (None, [_geometry]),
    "lo_geometry_release": (None, [_geometry]),
    "lo_geometry_counts": (_status, [_geometry, POINTER(c_size_t), POINTER(c_size_t)]),
    "lo_scene_create_on_geometry": (_status, [_ctx, _geometry, _f32, _f32, POINTER(c_void_p)]),
    "lo_scene_set_goal": (_status, [_scene, _f32, _f32]),
    "lo_scene_target_samples": (_status, [_scene, _opt, c_size_t, _u32, _f32, POINTER(c_size_t)]),
    "lo_scene_set_sample_goal": (_status, [_scene, _opt, c_size_t, _f32, _f32]),
    "lo_scene_set_mounting": (_status, [_scene, POINTER(ctypes.c_uint8), c_size_t, _f64]),
    "lo_scene_mount_named": (_status, [_scene, c_char_p, c_uint32]),
    "lo_scene_geometry": (_status, [_scene, POINTER(c_void_p)]),
    "lo_scene_create": (_status, [_ctx, c_size_t, _f32, _f32, _f32, _f32, _f32, c_size_t, _u32,
                                  POINTER(c_void_p)]),
    "lo_scene_load": (_status, [_ctx, c_char_p, POINTER(c_void_p)]),
    "lo_scene_destroy": (None, [_scene]),
    "lo_scene_prepare": (_status, [_scene, _opt, c_int, BUILD_PROGRESS_FN, c_void_p]),
    "lo_scene_counts": (_status, [_scene, POINTER(c_size_t), POINTER(c_size_t),
                                  POINTER(c_size_t)]),
    "lo_scene_arrays": (_status, [_scene, _f32, _f32, _f32, _f32, _f32, _u32]),
    "lo_scene_bounds": (_status, [_scene, _f64, _f64]),
    "lo_scene_add_ies": (_status, [_scene, c_char_p, POINTER(c_uint32)]),
    "lo_scene_file_lights": (_status, [_scene, c_size_t, POINTER(LoLight), POINTER(c_size_t)]),
    "lo_scene_warnings": (_status, [_scene, c_char_p, c_size_t, POINTER(c_size_t)]),
    "lo_scene_write_gltf": (_status, [_scene, _opt, c_size_t, POINTER(LoLight), c_char_p]),
    "lo_scene_grid_lights": (_status, [_scene, _opt, c_int, c_int, c_double, c_size_t,
                                       POINTER(LoLight), POINTER(c_size_t)]),
    "lo_scene_evaluate": (_status, [_scene, _opt, c_size_t, POINTER(LoLight), _f32,
                                    POINTER(LoEvaluation), _f64]),
    "lo_scene_plan": (_status, [_scene, _opt, c_char_p, c_size_t, POINTER(c_size_t)]),
    "lo_scene_unlit_targets": (_status, [_scene, _opt, POINTER(ctypes.c_uint8), _f32]),
    "lo_scene_find_candidates": (_status, [_scene, _opt, c_size_t, POINTER(LoLight),
                                           POINTER(c_void_p)]),
    "lo_candidates_counts": (_status, [_cand, POINTER(c_size_t), POINTER(c_size_t)]),
    "lo_candidates_shown": (_status, [_cand, c_size_t, POINTER(LoCandidate), POINTER(c_size_t)]),
    "lo_candidates_destroy": (None, [_cand]),
    "lo_run_create": (_status, [_scene, _opt, c_size_t, POINTER(LoLight), POINTER(c_void_p)]),
    "lo_run_execute": (_status, [_run, PROGRESS_FN, c_void_p]),
    "lo_run_cancel": (None, [_run]),
    "lo_run_current_lights": (_status, [_run, c_size_t, POINTER(LoLight), POINTER(c_size_t)]),
    "lo_run_progress": (_status, [_run, POINTER(LoProgress)]),
    "lo_run_summary_get": (_status, [_run, POINTER(LoRunSummary)]),
    "lo_run_lights": (_status, [_run, c_size_t, POINTER(LoLight), POINTER(c_size_t)]),
    "lo_run_checkpoint": (_status, [_run, c_size_t, c_size_t, POINTER(LoLight),
                                    POINTER(c_size_t), _f64]),
    "lo_run_candidates": (_status, [_run, c_size_t, POINTER(LoCandidate), POINTER(c_size_t)]),
    "lo_run_log": (_status, [_run, c_size_t, POINTER(LoLogRow), POINTER(c_size_t)]),
    "lo_run_write_log": (_status, [_run, c_char_p]),
    "lo_run_write_report": (_status, [_run, c_char_p]),
    "lo_run_explanation": (_status, [_run, c_char_p, c_size_t, POINTER(c_size_t)]),
    "lo_run_destroy": (None, [_run]),
}


# ---- finding and loading the library -----------------------------------------

def addon_directory() -> Path:
    """The add-on package (the folder holding core/)."""
    return Path(__file__).resolve().parent.parent


def named_library() -> tuple[str, Path] | None:
    """(who named it, the file) when the environment or the preferences name
    the library; None when neither does."""
    explicit = os.environ.get(ENV_LIBRARY)
    if explicit:
        return f"the environment variable {ENV_LIBRARY}", Path(explicit)
    if configured_path:
        return "the add-on preferences' Library Path", Path(configured_path)
    return None


def candidate_paths() -> list[Path]:
    """Where the library is looked for, in order (see the module docstring)."""
    named = named_library()
    if named is not None:
        return [named[1]]
    addon = addon_directory()
    # realpath: an add-on linked into Blender's scripts folder still finds
    # the checkout it was linked from.
    return [addon / "lib" / LIBRARY_NAME, addon.parent.parent / "build" / "native" / LIBRARY_NAME]


FIX_HINT = ("Build and install it with scripts/install-addon.sh, or point the environment "
            f"variable {ENV_LIBRARY} or the add-on preferences' Library Path at a "
            f"{LIBRARY_NAME}, then press Retry in the lightopt panel (restart Blender after "
            "setting the variable).")


class Library:
    """liblightopt, loaded, with every function's types declared."""

    def __init__(self, path: Path):
        self.path = Path(path)
        try:
            self._dll = ctypes.CDLL(str(self.path))
        except OSError as error:
            raise LibraryNotFound(f"cannot load {self.path}: {error}. {FIX_HINT}") from error
        missing = [name for name in _FUNCTIONS if not hasattr(self._dll, name)]
        if missing:
            raise LibraryNotFound(f"{self.path} lacks {', '.join(missing)}: it is older than "
                                  f"this add-on. {FIX_HINT}")
        for name, (restype, argtypes) in _FUNCTIONS.items():
            function = getattr(self._dll, name)
            function.restype = restype
            function.argtypes = argtypes
            setattr(self, name, function)
        major, minor = c_int(), c_int()
        self.lo_version(ctypes.byref(major), ctypes.byref(minor))
        if major.value != VERSION_MAJOR or minor.value < VERSION_MINOR:
            raise LibraryNotFound(f"{self.path} has interface version {major.value}."
                                  f"{minor.value}; this add-on needs {VERSION_MAJOR}.x with x >= "
                                  f"{VERSION_MINOR}. {FIX_HINT}")
        self.version = self.lo_version_string().decode()
        self.phases = self._phase_names()  # every lo_phase's name, by number

    def _phase_names(self) -> tuple[str, ...]:
        names: list[str] = []
        while (name := self.phase_name(len(names))) != "unknown":
            names.append(name)
        return tuple(names)

    def context(self) -> "Context":
        return Context(self)

    def new_lights(self, count: int, light_type: int = LIGHT_POINT) -> np.ndarray:
        """count lights of the type with lo_light_init's defaults (size field
        set: the library reads arrays by it)."""
        blank = LoLight()
        if self.lo_light_init(ctypes.byref(blank), light_type) != LO_OK:
            raise InvalidArgument(self.lo_last_error(None).decode())
        return np.full(count, np.frombuffer(bytes(blank), LIGHT_DTYPE)[0])

    def parameter_count(self, light_type: int) -> int:
        """Gradient numbers per light of the type (lo_light_parameter_count)."""
        count = c_size_t()
        if self.lo_light_parameter_count(light_type, ctypes.byref(count)) != LO_OK:
            raise InvalidArgument(self.lo_last_error(None).decode())
        return count.value

    def phase_name(self, phase: int) -> str:
        return self.lo_phase_name(phase).decode()

    def options_registry(self) -> list[tuple[str, str, str]]:
        """(name, default text, help) of every solver setting, in the library's order."""
        return [(o["name"], o["default"], o["help"]) for o in self.options_json()["options"]]

    def options_json(self) -> dict:
        """The typed option registry (lo_options_json): {"options": [{"name",
        "type", "default", "min", "max", "unit", "quantity", "choices",
        "group", "label", "help"}, ...]}."""
        needed = c_size_t()
        if self.lo_options_json(None, 0, ctypes.byref(needed)) != LO_OK:
            raise InternalError("lo_options_json failed to give its size")
        buffer = ctypes.create_string_buffer(needed.value)
        if self.lo_options_json(buffer, len(buffer), ctypes.byref(needed)) != LO_OK:
            raise InternalError("lo_options_json failed")
        return json.loads(buffer.value.decode())


_loaded: Library | None = None
_load_error: LibraryNotFound | None = None
_load_lock = threading.Lock()


def load(reload: bool = False) -> Library:
    """The library, loaded on first use (and again when reload is true).

    Raises LibraryNotFound with every path tried and how to fix it."""
    global _loaded, _load_error
    with _load_lock:
        if _loaded is not None and not reload:
            return _loaded
        if _load_error is not None and not reload:
            raise _load_error
        _loaded, _load_error = None, None
        tried = []
        for path in candidate_paths():
            if path.is_file():
                try:
                    _loaded = Library(path)
                    return _loaded
                except LibraryNotFound as error:
                    _load_error = error
                    raise
            tried.append(str(path))
        named = named_library()
        if named is not None:
            _load_error = LibraryNotFound(f"{named[0]} names {named[1]}, which does not exist "
                                          f"(no other copy is tried). {FIX_HINT}")
        else:
            _load_error = LibraryNotFound(f"{LIBRARY_NAME} not found (looked at: "
                                          f"{'; '.join(tried)}). {FIX_HINT}")
        raise _load_error


def load_error() -> str | None:
    """The message of the last failed load, or None."""
    try:
        load()
        return None
    except LibraryNotFound as error:
        return str(error)


# ---- handles -----------------------------------------------------------------

def _pointer(array: np.ndarray | None, ctype):
    return None if array is None else array.ctypes.data_as(POINTER(ctype))


def _lights_pointer(lights: np.ndarray):
    return lights.ctypes.data_as(POINTER(LoLight)) if len(lights) else None


def new_lights(count: int, light_type: int = LIGHT_POINT) -> np.ndarray:
    """count LIGHT_DTYPE lights of the type with the library's defaults."""
    return load().new_lights(count, light_type)


def as_lights(lights) -> np.ndarray:
    """lights as a contiguous LIGHT_DTYPE array (None or [] is no light)."""
    if lights is None:
        return np.zeros(0, LIGHT_DTYPE)
    lights = np.asarray(lights)
    if lights.dtype != LIGHT_DTYPE:
        raise TypeError(f"lights must have dtype LIGHT_DTYPE, not {lights.dtype}")
    return np.ascontiguousarray(lights)


class Context:
    """An lo_context: errors of the calls made through it are reported here."""

    def __init__(self, library: Library):
        self.library = library
        handle = c_void_p()
        status = library.lo_context_create(ctypes.byref(handle))
        if status != LO_OK:
            raise _ERRORS.get(status, LightoptError)("cannot create a lightopt context", status)
        self.handle = handle
        self._finalizer = weakref.finalize(self, library.lo_context_destroy, handle)

    def check(self, status: int) -> None:
        if status != LO_OK:
            message = self.library.lo_last_error(self.handle).decode(errors="replace")
            raise _ERRORS.get(status, LightoptError)(message or f"lightopt status {status}",
                                                     status)

    def options(self, values: dict[str, str] | None = None) -> "Options":
        options = Options(self)
        for name, value in (values or {}).items():
            options.set(name, value)
        return options

    def scene(self, arrays) -> "Scene":
        """A scene from packing.SceneArrays."""
        return Scene.from_arrays(self, arrays)

    def geometry(self, arrays) -> "Geometry":
        """The geometry of packing.SceneArrays (its target and weight unused)."""
        return Geometry.from_arrays(self, arrays)

    def load_scene(self, path) -> "Scene":
        return Scene.load(self, path)


class _Handle:
    """Owns one native handle and frees it with its destroy function."""

    def __init__(self, context: Context, handle: c_void_p, destroy):
        self.context = context
        self.library = context.library
        self.handle = handle
        self._finalizer = weakref.finalize(self, destroy, handle)

    def close(self) -> None:
        self._finalizer()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


class Options(_Handle):
    def __init__(self, context: Context):
        handle = c_void_p()
        context.check(context.library.lo_options_create(context.handle, ctypes.byref(handle)))
        super().__init__(context, handle, context.library.lo_options_destroy)

    def set(self, name: str, value: str) -> None:
        self.context.check(self.library.lo_options_set(self.handle, name.encode(),
                                                       str(value).encode()))

    def get(self, name: str) -> str:
        buffer = ctypes.create_string_buffer(256)
        self.context.check(self.library.lo_options_get(self.handle, name.encode(), buffer,
                                                       len(buffer)))
        return buffer.value.decode()


def _handle_of(options: Options | None):
    return options.handle if options is not None else None


def _text(context: Context, call) -> str:
    """A text of the buffer protocol (lo_scene_plan's): call(buffer, size,
    needed) asked for its size, then for the text."""
    needed = c_size_t()
    context.check(call(None, 0, ctypes.byref(needed)))
    buffer = ctypes.create_string_buffer(needed.value)
    context.check(call(buffer, len(buffer), ctypes.byref(needed)))
    return buffer.value.decode()


def _fetch(context: Context, call, dtype, guess: int = 64) -> np.ndarray:
    """Calls a capacity/count getter until the array fits (the count may grow
    between two calls while a run goes on). Lights are handed over
    lo_light_init'ed: the library reads their stride from the size field."""
    count = c_size_t()
    capacity = guess
    while True:
        out = (context.library.new_lights(capacity) if dtype == LIGHT_DTYPE
               else np.zeros(capacity, dtype))
        context.check(call(capacity, out.ctypes.data_as(c_void_p) if capacity else None,
                           ctypes.byref(count)))
        if count.value <= capacity:
            return out[:count.value].copy()
        capacity = count.value


class Evaluation:
    """lo_evaluation plus the optional radiance (n x 3) and gradient: one flat
    array, per light in light order as many numbers as its type has
    (Library.parameter_count; the layout of lo_light_parameter_count)."""

    def __init__(self, evaluation: LoEvaluation, radiance, gradient):
        self.objective = evaluation.objective
        self.dark_objective = evaluation.dark_objective
        self.normalized_objective = evaluation.normalized_objective
        self.penalty = evaluation.penalty
        self.radiance = radiance
        self.gradient = gradient


class Geometry(_Handle):
    """An lo_geometry: the BVH and, once traced, the indirect-light transport.
    Every scene made on it shares them; closing it drops this reference
    only (a scene keeps its own)."""

    @classmethod
    def from_arrays(cls, context: Context, arrays, watch: "LoBuildWatch | None" = None
                    ) -> "Geometry":
        """watch, when given, is told the fraction of the BVH built, and a
        cancel set in it (from any thread) stops the build: Cancelled."""
        handle = c_void_p()
        lib = context.library
        context.check(lib.lo_geometry_create_with_progress(
            context.handle, arrays.vertex_count, _pointer(arrays.positions, c_float),
            _pointer(arrays.normals, c_float), _pointer(arrays.albedo, c_float),
            arrays.triangle_count, _pointer(arrays.triangles, c_uint32),
            *_watched(context.library, watch), ctypes.byref(handle)))
        return cls(context, handle, lib.lo_geometry_release)

    def counts(self) -> tuple[int, int]:
        v, t = c_size_t(), c_size_t()
        self.context.check(self.library.lo_geometry_counts(self.handle, ctypes.byref(v),
                                                           ctypes.byref(t)))
        return v.value, t.value


class Scene(_Handle):
    def __init__(self, context: Context, handle: c_void_p, destroy):
        super().__init__(context, handle, destroy)
        self._profiles: dict[str, int] = {}  # IES text -> its number (add_ies)

    def add_ies(self, text: str) -> int:
        """The number for lo_light.ies of an IES profile (IESNA LM-63 text),
        added to the scene the first time (lo_scene_add_ies)."""
        if text not in self._profiles:
            number = c_uint32()
            self.context.check(self.library.lo_scene_add_ies(self.handle, text.encode(),
                                                             ctypes.byref(number)))
            self._profiles[text] = number.value
        return self._profiles[text]

    def ies_profile(self, number: int) -> str:
        """The text of the profile add_ies gave this number."""
        for text, known in self._profiles.items():
            if known == number:
                return text
        raise InvalidArgument(f"the scene has no IES profile {number} (it has "
                              f"{len(self._profiles)})")

    @classmethod
    def on_geometry(cls, context: Context, geometry: Geometry, target, weight) -> "Scene":
        """A goal (target (n, 3), weight (n,) float32) on a geometry."""
        handle = c_void_p()
        lib = context.library
        context.check(lib.lo_scene_create_on_geometry(
            context.handle, geometry.handle, _pointer(target, c_float), _pointer(weight, c_float),
            ctypes.byref(handle)))
        return cls(context, handle, lib.lo_scene_destroy)

    def set_goal(self, target, weight) -> None:
        self.context.check(self.library.lo_scene_set_goal(
            self.handle, _pointer(target, c_float), _pointer(weight, c_float)))

    def target_samples(self, options: Options | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Where target and light are compared at the options' targets.spacing
        (lo_scene_target_samples): per sample its triangle (UINT32_MAX for a
        vertex in no triangle) and barycentric weights (n, 3) on it; the
        scene's vertices come first."""
        count = c_size_t()
        self.context.check(self.library.lo_scene_target_samples(
            self.handle, _handle_of(options), 0, None, None, ctypes.byref(count)))
        triangle = np.zeros(count.value, np.uint32)
        barycentric = np.zeros((count.value, 3), np.float32)
        self.context.check(self.library.lo_scene_target_samples(
            self.handle, _handle_of(options), count.value, _pointer(triangle, c_uint32),
            _pointer(barycentric, c_float), ctypes.byref(count)))
        return triangle, barycentric

    def set_sample_goal(self, options: Options | None, target, weight) -> None:
        """A goal per target sample (target (n, 3), weight (n,) float32) for
        the options' targets.spacing; None clears it."""
        count = 0 if target is None else len(target)
        if target is not None:
            target = np.ascontiguousarray(target, np.float32)
            weight = np.ascontiguousarray(weight, np.float32)
        self.context.check(self.library.lo_scene_set_sample_goal(
            self.handle, _handle_of(options), count, _pointer(target, c_float),
            _pointer(weight, c_float)))

    def set_mounting(self, triangle_mount=None, regions=None) -> None:
        """Where lights may hang: triangle_mount one MOUNT_* per triangle (or
        None), regions (k, 6) boxes min xyz, max xyz (or None)."""
        mask = None if triangle_mount is None else np.ascontiguousarray(triangle_mount, np.uint8)
        boxes = np.ascontiguousarray(np.zeros((0, 6)) if regions is None else regions,
                                     np.float64).reshape(-1, 6)
        self.context.check(self.library.lo_scene_set_mounting(
            self.handle, _pointer(mask, ctypes.c_uint8), len(boxes),
            _pointer(boxes, c_double) if len(boxes) else None))

    def mount_named(self, name: str, kind: int) -> None:
        """Marks the triangles of the file's nodes and materials called name
        (a scene from Scene.load) as MOUNT_*."""
        self.context.check(self.library.lo_scene_mount_named(self.handle, name.encode(), kind))

    def geometry_handle(self) -> int:
        """The address of the scene's lo_geometry (borrowed): equal for scenes
        that share one."""
        out = c_void_p()
        self.context.check(self.library.lo_scene_geometry(self.handle, ctypes.byref(out)))
        return out.value

    @classmethod
    def from_arrays(cls, context: Context, arrays) -> "Scene":
        """The arrays' goal on a new geometry of them (which the scene holds)."""
        with Geometry.from_arrays(context, arrays) as geometry:
            return cls.on_geometry(context, geometry, arrays.target, arrays.weight)

    @classmethod
    def load(cls, context: Context, path) -> "Scene":
        handle = c_void_p()
        context.check(context.library.lo_scene_load(context.handle, os.fsencode(path),
                                                    ctypes.byref(handle)))
        return cls(context, handle, context.library.lo_scene_destroy)

    def counts(self) -> tuple[int, int, int]:
        v, t, l = c_size_t(), c_size_t(), c_size_t()
        self.context.check(self.library.lo_scene_counts(self.handle, ctypes.byref(v),
                                                        ctypes.byref(t), ctypes.byref(l)))
        return v.value, t.value, l.value

    def arrays(self) -> dict[str, np.ndarray]:
        """The arrays the solver holds (normals as it uses them)."""
        vertices, triangles, _ = self.counts()
        out = {name: np.zeros((vertices, 3), np.float32)
               for name in ("positions", "normals", "albedo", "target")}
        out["weight"] = np.zeros(vertices, np.float32)
        out["triangles"] = np.zeros((triangles, 3), np.uint32)
        self.context.check(self.library.lo_scene_arrays(
            self.handle, *(_pointer(out[n], c_float) for n in
                           ("positions", "normals", "albedo", "target", "weight")),
            _pointer(out["triangles"], c_uint32)))
        return out

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        lo, hi = np.zeros(3), np.zeros(3)
        self.context.check(self.library.lo_scene_bounds(self.handle, _pointer(lo, c_double),
                                                        _pointer(hi, c_double)))
        return lo, hi

    def file_lights(self) -> np.ndarray:
        return _fetch(self.context, lambda cap, out, count: self.library.lo_scene_file_lights(
            self.handle, cap, ctypes.cast(out, POINTER(LoLight)), count), LIGHT_DTYPE)

    def write_gltf(self, path, lights=None, options: Options | None = None) -> None:
        lights = as_lights(lights)
        self.context.check(self.library.lo_scene_write_gltf(
            self.handle, _handle_of(options), len(lights), _lights_pointer(lights),
            os.fsencode(path)))

    def grid_lights(self, nx: int, ny: int, power: float,
                    options: Options | None = None) -> np.ndarray:
        """nx * ny lights over the scene's horizontal extent, three quarters
        of the way up (the baselines' start, thesis 5.1); flags FREE_ALL."""
        return _fetch(self.context, lambda cap, out, count: self.library.lo_scene_grid_lights(
            self.handle, _handle_of(options), nx, ny, power, cap,
            ctypes.cast(out, POINTER(LoLight)), count), LIGHT_DTYPE)

    def evaluate(self, lights=None, options: Options | None = None, radiance: bool = False,
                 gradient: bool = False) -> Evaluation:
        lights = as_lights(lights)
        vertices = self.counts()[0]
        radiance_out = np.zeros((vertices, 3), np.float32) if radiance else None
        gradient_out = (np.zeros(sum(self.library.parameter_count(int(t)) for t in lights["type"]))
                        if gradient else None)
        evaluation = LoEvaluation()
        self.context.check(self.library.lo_scene_evaluate(
            self.handle, _handle_of(options), len(lights), _lights_pointer(lights),
            _pointer(radiance_out, c_float), ctypes.byref(evaluation),
            _pointer(gradient_out, c_double)))
        return Evaluation(evaluation, radiance_out, gradient_out)

    def prepare(self, options: Options | None = None, every_vertex: bool = False,
                watch: "LoBuildWatch | None" = None) -> None:
        """Traces now what evaluating lights with these options would trace
        on first need (the indirect-light transport, kept with the geometry;
        every_vertex: as evaluate(radiance=True) needs it). watch: as for
        Geometry.from_arrays, the fraction traced."""
        self.context.check(self.library.lo_scene_prepare(
            self.handle, _handle_of(options), int(every_vertex),
            *_watched(self.library, watch)))

    def plan(self, options: Options | None = None) -> dict:
        """The effects plan a run with these options follows: for "color",
        "shadows" and "indirect" whether it is on and why, and "lines", one
        sentence per effect for people. Cheap once a run (or an earlier plan)
        has built the scene's indirect-light transport; else it builds it."""
        return json.loads(_text(self.context, lambda buffer, size, needed: self.library.lo_scene_plan(
            self.handle, _handle_of(options), buffer, size, needed)))

    def unlit_targets(self, options: Options | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Per vertex, why no light in free space reaches it (0 lightable or
        weight 0, 1 it faces a surface, 2 inside a closed mesh) and, for 1,
        the gap in metres (lo_scene_unlit_targets)."""
        vertices = self.counts()[0]
        reason, gap = np.zeros(vertices, np.uint8), np.zeros(vertices, np.float32)
        self.context.check(self.library.lo_scene_unlit_targets(
            self.handle, _handle_of(options), _pointer(reason, ctypes.c_uint8),
            _pointer(gap, c_float)))
        return reason, gap

    def find_candidates(self, lights=None, options: Options | None = None) -> "Candidates":
        lights = as_lights(lights)
        handle = c_void_p()
        self.context.check(self.library.lo_scene_find_candidates(
            self.handle, _handle_of(options), len(lights), _lights_pointer(lights),
            ctypes.byref(handle)))
        return Candidates(self.context, handle, self.library.lo_candidates_destroy)

    def run(self, lights=None, options: Options | None = None) -> "Run":
        lights = as_lights(lights)
        handle = c_void_p()
        self.context.check(self.library.lo_run_create(
            self.handle, _handle_of(options), len(lights), _lights_pointer(lights),
            ctypes.byref(handle)))
        return Run(self, handle)


class Candidates(_Handle):
    def counts(self) -> tuple[int, int]:
        total, shown = c_size_t(), c_size_t()
        self.context.check(self.library.lo_candidates_counts(self.handle, ctypes.byref(total),
                                                             ctypes.byref(shown)))
        return total.value, shown.value

    def shown(self) -> np.ndarray:
        return _fetch(self.context, lambda cap, out, count: self.library.lo_candidates_shown(
            self.handle, cap, ctypes.cast(out, POINTER(LoCandidate)), count), CANDIDATE_DTYPE,
            guess=128)


class Run(_Handle):
    """An lo_run. execute() blocks (and releases the GIL); cancel(),
    current_lights() and progress() may be called from another thread
    meanwhile."""

    def __init__(self, scene: Scene, handle: c_void_p):
        super().__init__(scene.context, handle, scene.library.lo_run_destroy)
        self.scene = scene  # the run reads the scene: keep it alive

    def execute(self, progress=None) -> "LoRunSummary":
        """progress(LoProgress) -> bool (true cancels) is called after every
        evaluation on the calling thread."""
        def trampoline(pointer, _user):
            try:
                return 1 if progress(pointer.contents) else 0
            except Exception:  # an exception must not unwind through C++
                return 1
        callback = PROGRESS_FN(trampoline) if progress else PROGRESS_FN()
        self.context.check(self.library.lo_run_execute(self.handle, callback, None))
        return self.summary()

    def cancel(self) -> None:
        self.library.lo_run_cancel(self.handle)

    def progress(self) -> LoProgress:
        """The latest progress (all zero before the first evaluation)."""
        progress = LoProgress()
        # Like lo_run_current_lights it leaves the context's message alone.
        if self.library.lo_run_progress(self.handle, ctypes.byref(progress)) != LO_OK:
            raise InvalidArgument("lo_run_progress failed")
        return progress

    def _lights(self, function) -> np.ndarray:
        return _fetch(self.context, lambda cap, out, count: function(
            self.handle, cap, ctypes.cast(out, POINTER(LoLight)), count), LIGHT_DTYPE)

    def current_lights(self) -> np.ndarray:
        return self._lights(self.library.lo_run_current_lights)

    def lights(self) -> np.ndarray:
        return self._lights(self.library.lo_run_lights)

    def summary(self) -> LoRunSummary:
        summary = LoRunSummary()
        self.context.check(self.library.lo_run_summary_get(self.handle, ctypes.byref(summary)))
        return summary

    def checkpoint(self, index: int) -> tuple[np.ndarray, float]:
        """The lights after effective iteration index (0: the start) and their
        normalised objective."""
        objective = c_double()
        lights = _fetch(self.context, lambda cap, out, count: self.library.lo_run_checkpoint(
            self.handle, index, cap, ctypes.cast(out, POINTER(LoLight)), count,
            ctypes.byref(objective)), LIGHT_DTYPE)
        return lights, objective.value

    def candidates(self) -> np.ndarray:
        return _fetch(self.context, lambda cap, out, count: self.library.lo_run_candidates(
            self.handle, cap, ctypes.cast(out, POINTER(LoCandidate)), count), CANDIDATE_DTYPE,
            guess=128)

    def log(self) -> np.ndarray:
        return _fetch(self.context, lambda cap, out, count: self.library.lo_run_log(
            self.handle, cap, ctypes.cast(out, POINTER(LoLogRow)), count), LOG_ROW_DTYPE,
            guess=1024)

    def write_log(self, path) -> None:
        self.context.check(self.library.lo_run_write_log(self.handle, os.fsencode(path)))

    def explanation(self) -> str:
        """Why the run ended as it did (lo_run_explanation): the outcome, what
        constrained it, one line per effective iteration."""
        return _text(self.context, lambda buffer, size, needed: self.library.lo_run_explanation(
            self.handle, buffer, size, needed))

    def write_report(self, path) -> None:
        self.context.check(self.library.lo_run_write_report(self.handle, os.fsencode(path)))
