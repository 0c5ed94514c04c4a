"""The geometry kept across presses.

Every press (Optimise, Find Candidates, Target From Lighting) gathers the
scene's arrays anew; while the meshes are the same, the geometry built for
the last press (its BVH and its indirect-light transport, the slow parts) is
reused and only the goal (target, weight) is new. "The same" is a content
hash of the arrays the geometry is made of: hashing is far cheaper than
building (blake2b reads about a gigabyte a second; a BVH and a transport
trace each vertex hundreds of times), and it needs no depsgraph bookkeeping
to know what changed.
"""
from __future__ import annotations

import hashlib

from . import native


def geometry_key(arrays) -> bytes:
    """A hash of what a geometry is made of: positions, normals, albedo and
    triangles (shapes included, so two splits of one buffer differ)."""
    digest = hashlib.blake2b(digest_size=32)
    for name in ("positions", "normals", "albedo", "triangles"):
        array = getattr(arrays, name)
        digest.update(name.encode())
        if array is None:
            digest.update(b"none")
            continue
        digest.update(repr((array.dtype.str, array.shape)).encode())
        digest.update(memoryview(array).cast("B"))
    return digest.digest()


class GeometryCache:
    """Holds the geometry of the last arrays it was asked for (one: a second
    scene's geometry replaces the first, so memory stays that of one)."""

    def __init__(self):
        self._key: bytes | None = None
        self._geometry: native.Geometry | None = None

    def holds(self, arrays) -> bool:
        """Whether the kept geometry is the arrays' (a scene needs no build)."""
        return self._key is not None and geometry_key(arrays) == self._key

    def keep(self, arrays, geometry: native.Geometry) -> None:
        """Keeps geometry, built of the arrays elsewhere (a worker thread),
        in place of the one kept before."""
        self.clear()
        self._key, self._geometry = geometry_key(arrays), geometry

    def scene(self, context: native.Context, arrays) -> native.Scene:
        """A scene of the arrays' goal on the kept geometry, or on a new one
        (then kept) when the arrays' geometry differs."""
        if not self.holds(arrays):
            self.keep(arrays, context.geometry(arrays))
        return native.Scene.on_geometry(context, self._geometry, arrays.target, arrays.weight)

    def clear(self) -> None:
        if self._geometry is not None:
            self._geometry.close()
        self._key, self._geometry = None, None
