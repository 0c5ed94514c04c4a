"""Reference lines for the map study (issue 16): what point lights can reach.

1. The fixed-position floor. Radiance is linear in each light's power and,
   per colour channel, in power x colour; so with the positions fixed, the
   best powers and colours are a non-negative least-squares problem per
   channel on the per-light radiance columns c_j (the radiance of light j at
   1 W, white, from lo_scene_evaluate):
       min_{x >= 0} 1/2 sum_v w_v A_v (sum_j x_j c_vj - T_v)^2
   (the objective of native/src/objective.h, A_v the vertex area). A
   solution is a light set: power max_c x_jc, colour x_jc / power (in [0, 1]
   by construction). Positions: the starting grid of the baselines
   (lo_scene_grid_lights, 12 x 12, in free space) and a sample of the dark
   scene's insertion candidates (eq. 3.4, the places ADAM Dynamic inserts
   at), all in free space. "All" uses every position; "k lights" picks k of
   them by forward selection (each step tries the 16 positions whose single
   non-negative step would lower the residual most, adds the one whose NNLS
   on the chosen lowers the summed channels' residual most), an upper bound
   on the best k-subset (finding that is NP-hard) and so a conservative floor.
   Every solution's normalised objective is re-evaluated by the library
   (lo_scene_evaluate), not taken from the least squares, with every shadow
   ray traced (shadows = on; the runs' default plan leaves out pairs whose
   light changes a vertex by less than 1% of the largest target).

2. The map designer's lights: the `light` entities of the BSP's entity lump
   (origin, "light" intensity, "_color"). q3map2's light values have no
   definition in watts: the lightmap it bakes depends on compile options
   (-pointscale, -gamma, -compensate, overbright bits) that the map does not
   record, and a spot light (one with a "target") is treated here as a point
   light. What the formats allow: positions exactly (1 unit = 0.0254 m),
   colours exactly, relative powers as the intensities (q3map2's point light
   falls off with 1/d^2 as ours does), and one overall scale, chosen by least
   squares as the best the designer's set can do in our model. Light-emitting
   surfaces (shaders with q3map_surfacelight) are not read.

Used by bench/map_study.py; run alone it prints the lines of one map:

  /usr/bin/python3 bench/reference_lines.py build/maps/aggressor.bsp --most 20
"""
import argparse
import re
import struct
import sys
from pathlib import Path

import numpy as np
from scipy.optimize import nnls

sys.path.insert(0, str(Path(__file__).resolve().parent))
from study_bridge import native  # noqa: E402

METRES_PER_UNIT = 0.0254  # native/src/io/bsp.h, kBspMetresPerUnit
GRID = 12                 # 12 x 12 grid positions
CANDIDATES = 200          # candidate positions sampled
SCREENED = 16             # positions tried exactly per step of the selection


def vertex_weights(arrays, unlit):
    """w_v A_v of the objective, with the vertices no light can reach left out
    (as a run leaves them out: targets.keep_unlit off)."""
    p, tri = arrays["positions"].astype(np.float64), arrays["triangles"]
    area = 0.5 * np.linalg.norm(np.cross(p[tri[:, 1]] - p[tri[:, 0]], p[tri[:, 2]] - p[tri[:, 0]]), axis=1)
    per_vertex = np.zeros(len(p))
    for k in range(3):
        np.add.at(per_vertex, tri[:, k], area / 3.0)
    weight = arrays["weight"].astype(np.float64) * (unlit == 0)
    return weight * per_vertex


def lights_array(positions, powers, colors):
    """Point lights with lo_light_init's defaults (the library reads each
    light's size field) at the given positions, powers and colours."""
    lights = native.new_lights(len(positions))
    for i, (p, w, c) in enumerate(zip(positions, powers, colors)):
        lights[i]["position"] = p
        lights[i]["power"] = w
        lights[i]["color"] = c
    return lights


class Map:
    """One scene with its goal as a run sees it: unlit targets weigh 0."""

    def __init__(self, path, options):
        self.library = native.load()
        self.context = self.library.context()
        self.scene = self.context.load_scene(path)
        # Every shadow ray traced: the plan skips a pair whose light is dim,
        # and a column at 1 W would be all dim (effects.h).
        self.options = self.context.options(dict(options, shadows="on"))
        arrays = self.scene.arrays()
        reason, _ = self.scene.unlit_targets(self.options)
        weight = arrays["weight"] * (reason == 0)
        self.scene.set_goal(arrays["target"], weight.astype(np.float32))
        self.target = arrays["target"].astype(np.float64)
        self.wa = vertex_weights(arrays, reason)

    def positions(self, seed=1):
        grid = self.scene.grid_lights(GRID, GRID, 1.0, self.options)
        sample = self.context.options({"candidates.shown": str(CANDIDATES), "seed": str(seed),
                                       "preset": "thesis", "insert.threshold": "0"})
        shown = self.scene.find_candidates(None, sample).shown()
        return np.concatenate([np.array([g["position"] for g in grid]).reshape(-1, 3),
                               np.array([c["light_position"] for c in shown]).reshape(-1, 3)])

    def columns(self, positions):
        """(K, V, 3) radiance of each position's light at 1 W, white."""
        out = []
        for p in positions:
            light = lights_array([p], [1.0], [(1.0, 1.0, 1.0)])
            out.append(self.scene.evaluate(light, self.options, radiance=True).radiance.astype(np.float64))
        return np.stack(out)

    def normalized(self, lights):
        return self.scene.evaluate(lights, self.options).normalized_objective


def channel_systems(columns, target, wa):
    """Per channel the Gram matrix G = C^T W C, h = C^T W T and T^T W T."""
    systems = []
    for c in range(3):
        a = columns[:, :, c]  # K x V
        systems.append((a @ (a * wa).T, a @ (wa * target[:, c]), float(np.sum(wa * target[:, c] ** 2))))
    return systems


def nnls_gram(g, h):
    """min_{x>=0} x^T G x - 2 h^T x through a Cholesky factor G = L L^T:
    ||L^T x - L^-1 h||^2 differs from it by a constant."""
    # A relative ridge keeps nearly equal columns (two positions side by side)
    # factorable; it changes the objective by about 1e-9 of its scale.
    ridge = 1e-9 * max(np.trace(g) / len(g), 1e-300)
    factor = np.linalg.cholesky(g + ridge * np.eye(len(g)))
    x, _ = nnls(factor.T, np.linalg.solve(factor, h))
    return x, float(x @ g @ x - 2.0 * h @ x)


def solve(systems, chosen):
    """Per-channel NNLS on the chosen columns: (K_chosen x 3 powers, residual)."""
    xs, residual = [], 0.0
    for g, h, tt in systems:
        x, value = nnls_gram(g[np.ix_(chosen, chosen)], h[chosen])
        xs.append(x)
        residual += value + tt
    return np.stack(xs, axis=1), residual


def screen(systems, chosen, x):
    """The SCREENED positions whose light alone, added to the chosen ones at
    their powers, would lower the residual most (the gain max(0, r_j)^2 / G_jj
    of a non-negative step along column j, summed over the channels)."""
    gain = np.zeros(len(systems[0][1]))
    for c, (g, h, _) in enumerate(systems):
        along = h - (g[:, chosen] @ x[:, c] if chosen else 0.0)
        gain += np.maximum(along, 0.0) ** 2 / np.maximum(np.diag(g), 1e-300)
    gain[chosen] = -1.0
    return np.argsort(-gain)[:SCREENED].tolist()


def as_lights(positions, x):
    power = x.max(axis=1)
    keep = power > 0.0
    return lights_array(positions[keep], power[keep], x[keep] / power[keep, None])


def floor(m, columns, positions, most):
    """{'all': ..., '1': ..., ..., str(most): ...}: the normalised objective
    (re-evaluated by the library) and light count of the NNLS optimum on every
    position, and on the k positions forward selection picks, k = 1..most
    (selection is incremental: one pass gives every k)."""
    systems = channel_systems(columns, m.target, m.wa)
    x, _ = solve(systems, list(range(len(positions))))
    lights = as_lights(positions, x)
    out = {"all": {"normalized": m.normalized(lights), "lights": int(len(lights))}}
    chosen, x = [], np.zeros((0, 3))
    for k in range(1, min(most, len(positions)) + 1):
        best = min(screen(systems, chosen, x), key=lambda j: solve(systems, chosen + [j])[1])
        chosen.append(best)
        x, _ = solve(systems, chosen)
        lights = as_lights(positions[chosen], x)
        out[str(k)] = {"normalized": m.normalized(lights), "lights": int(len(lights))}
    return out


def entity_lights(bsp_path):
    """The light entities of a BSP: [(origin m, intensity, colour)]."""
    data = Path(bsp_path).read_bytes()
    offset, length = struct.unpack_from("<ii", data, 8)  # lump 0: entities
    text = data[offset:offset + length].decode("latin-1")
    lights = []
    for block in re.findall(r"\{([^{}]*)\}", text):
        keys = dict(re.findall(r'"([^"]*)"\s*"([^"]*)"', block))
        if keys.get("classname") != "light":
            continue
        origin = np.array([float(v) for v in keys.get("origin", "0 0 0").split()]) * METRES_PER_UNIT
        intensity = float(keys.get("light", "300"))  # q3map2's default
        color = np.array([float(v) for v in keys.get("_color", "1 1 1").split()][:3])
        color = color / color.max() if color.max() > 0 else np.ones(3)
        lights.append((origin, intensity, color))
    return lights


def designer(m, bsp_path):
    """The designer's lights at the one overall scale that fits best."""
    found = entity_lights(bsp_path)
    if not found:
        return None
    positions = np.array([p for p, _, _ in found])
    columns = m.columns(positions)
    relative = np.array([i for _, i, _ in found]) / max(i for _, i, _ in found)
    colors = np.array([c for _, _, c in found])
    # The radiance of the whole set at scale 1, then the least-squares scale.
    combined = np.einsum("kvc,k,kc->vc", columns, relative, colors)
    scale = float(np.sum(m.wa[:, None] * combined * m.target) / np.sum(m.wa[:, None] * combined ** 2))
    lights = lights_array(positions, relative * max(scale, 0.0), colors)
    return {"normalized": m.normalized(lights), "lights": len(found), "scale_w": scale}


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("bsp", type=Path)
    parser.add_argument("--most", type=int, default=20, help="the largest light count of the floor")
    parser.add_argument("--indirect", default="off")
    args = parser.parse_args()
    m = Map(args.bsp, {"preset": "thesis", "color": "on", "indirect": args.indirect, "up": "z"})
    positions = m.positions()
    print(f"{args.bsp.name}: {len(positions)} positions")
    print("floor", floor(m, m.columns(positions), positions, args.most))
    print("designer", designer(m, args.bsp))


if __name__ == "__main__":
    main()
