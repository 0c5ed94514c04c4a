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


def box_room(size=(4.0, 3.0, 2.5), cells=8, target=0.1, albedo=0.6):
    """A closed box facing inwards; the target (weight 1) on the floor only."""
    sx, sy, sz = size
    faces = [  # origin, u, v with u x v pointing into the room
        ((0, 0, 0), (sx, 0, 0), (0, sy, 0)),
        ((0, 0, sz), (0, sy, 0), (sx, 0, 0)),
        ((0, 0, 0), (0, 0, sz), (sx, 0, 0)),
        ((0, sy, 0), (sx, 0, 0), (0, 0, sz)),
        ((0, 0, 0), (0, sy, 0), (0, 0, sz)),
        ((sx, 0, 0), (0, 0, sz), (0, sy, 0)),
    ]
    positions, triangles, weight = [], [], []
    s = np.linspace(0.0, 1.0, cells + 1)
    for f, (o, u, v) in enumerate(faces):
        o, u, v = (np.asarray(a, float) for a in (o, u, v))
        grid = o + s[:, None, None] * u + s[None, :, None] * v
        index = np.arange((cells + 1) ** 2).reshape(cells + 1, cells + 1) + sum(map(len, positions))
        a, b, c, d = index[:-1, :-1], index[1:, :-1], index[1:, 1:], index[:-1, 1:]
        triangles += [np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)]
        positions.append(grid.reshape(-1, 3))
        weight.append(np.full((cells + 1) ** 2, 1.0 if f == 0 else 0.0))
    positions, weight = np.concatenate(positions), np.concatenate(weight)
    n = len(positions)
    return packing.scene_arrays(positions, np.concatenate(triangles), np.full((n, 3), albedo),
                                np.outer(weight, [target] * 3), weight)
