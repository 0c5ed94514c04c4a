"""The few calls of liblightopt's C ABI that the benchmark study and the
scene scripts need, through ctypes: scene from arrays or a file, its arrays,
glTF writing, and timed evaluations. Runs on any Python 3 with numpy,
Blender's included. The library is $LIGHTOPT_LIBRARY or build/native/liblightopt.so."""
import ctypes
import os
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
_f = ctypes.POINTER(ctypes.c_float)
_d = ctypes.POINTER(ctypes.c_double)
_u = ctypes.POINTER(ctypes.c_uint32)
_vp = ctypes.c_void_p


class Light(ctypes.Structure):
    _fields_ = [("position", ctypes.c_double * 3), ("power", ctypes.c_double),
                ("color", ctypes.c_double * 3), ("flags", ctypes.c_uint32)]


class Evaluation(ctypes.Structure):
    _fields_ = [("objective", ctypes.c_double), ("dark_objective", ctypes.c_double),
                ("normalized_objective", ctypes.c_double), ("penalty", ctypes.c_double)]


class LightoptError(RuntimeError):
    pass


def _load():
    path = os.environ.get("LIGHTOPT_LIBRARY") or str(ROOT / "build" / "native" / "liblightopt.so")
    lib = ctypes.CDLL(path)
    sz = ctypes.c_size_t
    sigs = {
        "lo_context_create": [ctypes.POINTER(_vp)],
        "lo_last_error": [_vp],
        "lo_options_create": [_vp, ctypes.POINTER(_vp)],
        "lo_options_set": [_vp, ctypes.c_char_p, ctypes.c_char_p],
        "lo_scene_create": [_vp, sz, _f, _f, _f, _f, _f, sz, _u, ctypes.POINTER(_vp)],
        "lo_scene_load": [_vp, ctypes.c_char_p, ctypes.POINTER(_vp)],
        "lo_scene_counts": [_vp, ctypes.POINTER(sz), ctypes.POINTER(sz), ctypes.POINTER(sz)],
        "lo_scene_arrays": [_vp, _f, _f, _f, _f, _f, _u],
        "lo_scene_file_lights": [_vp, sz, ctypes.POINTER(Light), ctypes.POINTER(sz)],
        "lo_scene_write_gltf": [_vp, _vp, sz, ctypes.POINTER(Light), ctypes.c_char_p],
        "lo_scene_evaluate": [_vp, _vp, sz, ctypes.POINTER(Light), _f, ctypes.POINTER(Evaluation), _d],
    }
    for name, args in sigs.items():
        fn = getattr(lib, name)
        fn.argtypes = args
        fn.restype = ctypes.c_char_p if name == "lo_last_error" else ctypes.c_int
    lib.lo_scene_destroy.argtypes = [_vp]
    lib.lo_options_destroy.argtypes = [_vp]
    return lib


class Native:
    def __init__(self):
        self.lib = _load()
        self.ctx = _vp()
        self._check(self.lib.lo_context_create(ctypes.byref(self.ctx)))

    def _check(self, status):
        if status != 0:
            message = self.lib.lo_last_error(self.ctx) if self.ctx else b"no context"
            raise LightoptError(f"liblightopt status {status}: {message.decode()}")

    def options(self, values=None):
        handle = _vp()
        self._check(self.lib.lo_options_create(self.ctx, ctypes.byref(handle)))
        for name, value in (values or {}).items():
            self._check(self.lib.lo_options_set(handle, name.encode(), str(value).encode()))
        return handle

    def scene_from_arrays(self, positions, normals, albedo, target, weight, triangles):
        arrays = [np.ascontiguousarray(a, dtype=np.float32) for a in (positions, normals, albedo, target, weight)]
        tris = np.ascontiguousarray(triangles, dtype=np.uint32)
        ptr = lambda a, t: a.ctypes.data_as(t)
        scene = _vp()
        self._check(self.lib.lo_scene_create(self.ctx, len(arrays[0]), *(ptr(a, _f) for a in arrays),
                                             len(tris), ptr(tris, _u), ctypes.byref(scene)))
        return scene

    def load(self, path):
        scene = _vp()
        self._check(self.lib.lo_scene_load(self.ctx, str(path).encode(), ctypes.byref(scene)))
        return scene

    def arrays(self, scene):
        v, t = ctypes.c_size_t(), ctypes.c_size_t()
        self._check(self.lib.lo_scene_counts(scene, ctypes.byref(v), ctypes.byref(t), None))
        out = {k: np.zeros((v.value, 3), np.float32) for k in ("positions", "normals", "albedo", "target")}
        out["weight"] = np.zeros(v.value, np.float32)
        out["triangles"] = np.zeros((t.value, 3), np.uint32)
        self._check(self.lib.lo_scene_arrays(scene, *(out[k].ctypes.data_as(_f) for k in
                                                      ("positions", "normals", "albedo", "target", "weight")),
                                             out["triangles"].ctypes.data_as(_u)))
        return out

    def file_lights(self, scene):
        n = ctypes.c_size_t()
        self._check(self.lib.lo_scene_file_lights(scene, 0, None, ctypes.byref(n)))
        lights = (Light * max(n.value, 1))()
        self._check(self.lib.lo_scene_file_lights(scene, n.value, lights, ctypes.byref(n)))
        return lights, n.value

    def write_gltf(self, scene, options, path, lights=None, count=0):
        self._check(self.lib.lo_scene_write_gltf(scene, options, count, lights, str(path).encode()))

    def evaluate(self, scene, options, lights, count, radiance=None, gradient=None):
        result = Evaluation()
        self._check(self.lib.lo_scene_evaluate(
            scene, options, count, lights,
            radiance.ctypes.data_as(_f) if radiance is not None else None, ctypes.byref(result),
            gradient.ctypes.data_as(_d) if gradient is not None else None))
        return result
