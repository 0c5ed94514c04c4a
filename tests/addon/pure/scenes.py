"""Small scenes as arrays, for the tests."""
import numpy as np

from lightopt.core import packing


def plane(size=2.0, cells=8, height=0.0, albedo=0.5, target=0.1, weight=1.0):
    """A square in z = height facing +z, centred on the origin."""
    s = np.linspace(-size / 2, size / 2, cells + 1)
    x, y = np.meshgrid(s, s, indexing="ij")
    positions = np.stack([x.ravel(), y.ravel(), np.full(x.size, height)], axis=1)
    index = np.arange(x.size).reshape(cells + 1, cells + 1)
    a, b, c, d = index[:-1, :-1], index[1:, :-1], index[1:, 1:], index[:-1, 1:]
    triangles = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3),
                                np.stack([a, c, d], -1).reshape(-1, 3)])
    n = len(positions)
    return packing.scene_arrays(positions, triangles, np.full((n, 3), albedo),
                                np.full((n, 3), target), np.full(n, weight),
                                np.tile([0.0, 0.0, 1.0], (n, 1)))
