"""What a run achieved against its target, per object, from flat arrays.

The add-on gathers the scene as flat per-vertex arrays (core.packing) and
lo_scene_evaluate returns the radiance there; this module turns both into
what the artist reads and sees:
- per object, over its weighted target vertices that light can reach, the
  target and achieved mean and minimum and the uniformity U0 = Emin / Emean
  (EN 12464-1), in the chosen unit; means are area-weighted, as over the
  regular grid of a lighting calculation;
- the vertices no light can reach (lo_scene_unlit_targets), per object, in
  words;
- a false-colour map of achieved / target for the viewport;
- the story of a run's effective iterations, from its log.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from . import units

LIGHTABLE, FACES_SURFACE, INSIDE_SOLID = 0, 1, 2

# The false-colour map: achieved / target on a log2 scale from half (blue)
# through exact (green) to double (red); grey where nothing is asked, magenta
# where no light can reach.
HALF, EXACT, DOUBLE = (0.1, 0.2, 1.0), (0.1, 0.9, 0.1), (1.0, 0.1, 0.05)
NO_TARGET, UNREACHABLE = (0.3, 0.3, 0.3), (1.0, 0.0, 1.0)


@dataclass(frozen=True)
class ObjectResult:
    name: str
    vertices: int  # weighted target vertices light can reach
    unlit: int  # weighted target vertices it cannot
    target_mean: float
    target_min: float
    achieved_mean: float
    achieved_min: float
    uniformity: float  # achieved min / achieved mean (U0); 0 for a dark object
    unit: str


def vertex_areas(positions: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """A third of the area of the triangles around each vertex."""
    corners = positions[triangles].astype(np.float64)
    area = 0.5 * np.linalg.norm(np.cross(corners[:, 1] - corners[:, 0],
                                         corners[:, 2] - corners[:, 0]), axis=1)
    out = np.zeros(len(positions))
    np.add.at(out, triangles.ravel(), np.repeat(area / 3.0, 3))
    return out


def in_units(radiance: np.ndarray, albedo: np.ndarray, target_units: str) -> np.ndarray:
    """Per vertex, the mean over RGB of radiance (W/(m² sr)) or, in
    Illuminance mode, of the illuminance that radiance means (lx)."""
    values = np.asarray(radiance, np.float64)
    if target_units == units.ILLUMINANCE:
        values = units.illuminance_from_radiance(values, albedo)
    return values.mean(axis=1)


def object_table(sources, arrays, radiance: np.ndarray, target_units: str,
                 reason: np.ndarray | None = None) -> list[ObjectResult]:
    """One row per object with a weighted target (sources: objects with
    name, start, count; arrays: packing.SceneArrays of the whole scene)."""
    reason = np.zeros(arrays.vertex_count, np.uint8) if reason is None else reason
    area = vertex_areas(arrays.positions, arrays.triangles)
    target = in_units(arrays.target, arrays.albedo, target_units)
    achieved = in_units(radiance, arrays.albedo, target_units)
    rows = []
    for source in sources:
        part = slice(source.start, source.start + source.count)
        weighted = arrays.weight[part] > 0
        if not weighted.any():
            continue
        use = weighted & (reason[part] == LIGHTABLE)
        rows.append(_row(source.name, use, int((weighted & ~use).sum()), area[part][use],
                         target[part][use], achieved[part][use], target_units))
    return rows


def _row(name, use, unlit, area, target, achieved, target_units) -> ObjectResult:
    unit = units.UNIT_LABELS[target_units]
    if not use.any():
        return ObjectResult(name, 0, unlit, 0.0, 0.0, 0.0, 0.0, 0.0, unit)
    weights = area if area.sum() > 0 else np.ones_like(area)
    mean = float(np.average(achieved, weights=weights))
    low = float(achieved.min())
    return ObjectResult(name, int(use.sum()), unlit, float(np.average(target, weights=weights)),
                        float(target.min()), mean, low, low / mean if mean > 0 else 0.0, unit)


def table_lines(rows: list[ObjectResult]) -> list[str]:
    """The table as lines of text (panel, batch output)."""
    return [f"{r.name}: target {r.target_mean:.4g} (min {r.target_min:.4g}) {r.unit}, achieved "
            f"{r.achieved_mean:.4g} (min {r.achieved_min:.4g}) {r.unit}, U0 {r.uniformity:.2f}"
            for r in rows]


def table_report(rows: list[ObjectResult]) -> list[dict]:
    return [asdict(r) for r in rows]


def _distance(metres: float) -> str:
    return f"{1000.0 * metres:.0f} mm" if metres < 1.0 else f"{metres:.2f} m"


def unlit_lines(sources, weight: np.ndarray, reason: np.ndarray, gap: np.ndarray) -> list[str]:
    """Per object whose weighted targets no light can reach: how many, why."""
    lines = []
    for source in sources:
        part = slice(source.start, source.start + source.count)
        weighted = weight[part] > 0
        facing = weighted & (reason[part] == FACES_SURFACE)
        inside = weighted & (reason[part] == INSIDE_SOLID)
        causes = []
        if facing.any():
            causes.append(f"{int(facing.sum())} face a surface "
                          f"{_distance(float(gap[part][facing].max()))} away or less")
        if inside.any():
            causes.append(f"{int(inside.sum())} lie inside a closed mesh")
        if causes:
            lines.append(f"{source.name}: {int((facing | inside).sum())} of {int(weighted.sum())} "
                         f"target vertices cannot be lit: {'; '.join(causes)}")
    return lines


def ratio_colours(achieved: np.ndarray, target: np.ndarray, weight: np.ndarray,
                  reason: np.ndarray | None = None) -> np.ndarray:
    """RGBA per vertex: achieved / target (per-vertex scalars) as false colour."""
    n = len(achieved)
    colours = np.empty((n, 4), np.float32)
    colours[:, 3] = 1.0
    colours[:, :3] = NO_TARGET
    asked = (weight > 0) & (target > 0)
    ratio = np.where(asked, achieved / np.where(asked, target, 1.0), 1.0)
    t = np.clip(np.log2(np.maximum(ratio, 1e-30)), -1.0, 1.0)[:, None]
    below = (1.0 + t) * np.array(EXACT) - t * np.array(HALF)  # t in [-1, 0]
    above = (1.0 - t) * np.array(EXACT) + t * np.array(DOUBLE)  # t in [0, 1]
    mixed = np.where(t < 0, below, above)
    colours[asked, :3] = mixed[asked]
    if reason is not None:
        colours[(weight > 0) & (reason != LIGHTABLE), :3] = UNREACHABLE
    return colours


def _changes(log: np.ndarray, phases, rows=None) -> dict[str, int]:
    """The lights inserted, merged away and removed in the log's rows (all
    by default): each change of the light count between two logged
    evaluations, put to the later one's phase."""
    names = np.asarray(phases)[log["phase"]]
    counts = log["light_count"].astype(int)
    change = np.abs(np.diff(counts, prepend=counts[:1]))
    rows = np.ones(len(log), bool) if rows is None else rows
    return {kind: int(change[rows & (names == kind)].sum()) for kind in ("insert", "merge",
                                                                         "remove")}


def iteration_story(log: np.ndarray, phases) -> list[str]:
    """Per effective iteration of an ADAM Dynamic log (native LOG_ROW_DTYPE
    rows), the lights inserted, merged away and removed."""
    lines = []
    for iteration in np.unique(log["effective_iteration"]):
        rows = log["effective_iteration"] == iteration
        done = _changes(log, phases, rows)
        if iteration > 0:
            lines.append(f"iteration {iteration}: {done['insert']} inserted, {done['merge']} "
                         f"merged, {done['remove']} removed, "
                         f"{int(log['light_count'][rows][-1])} lights")
    return lines


def inserted(log: np.ndarray, phases) -> int:
    return _changes(log, phases)["insert"]


def story_summary(story: list[str], log: np.ndarray, phases) -> str:
    """The whole run in one clause: what it inserted, merged and removed."""
    if len(log) == 0:
        return ""
    done = _changes(log, phases)
    return (f"{done['insert']} inserted, {done['merge']} merged, {done['remove']} removed over "
            f"{len(story)} iterations")


def plan_line(plan: dict) -> str:
    """The effects plan (lo_scene_plan) in one line: "Simulating: shadows,
    14 bounces; color off"."""
    indirect = plan["indirect"]
    bounces = int(indirect.get("bounces", 0))
    named = [("shadows", plan["shadows"]["on"]),
             (f"{bounces} bounce{'s' if bounces != 1 else ''}" if indirect["on"]
              else "indirect light", indirect["on"]),
             ("color", plan["color"]["on"])]
    on = [name for name, state in named if state]
    off = [f"{name} off" for name, state in named if not state]
    return f"Simulating: {', '.join(on) or 'direct light only'}" + (
        f"; {', '.join(off)}" if off else "")


MID_GREY = 0.18  # the scene-linear value a view transform shows as mid grey


def mean_radiance(arrays, radiance: np.ndarray, reason: np.ndarray | None = None) -> float:
    """The area-weighted mean radiance over the weighted, reachable targets."""
    use = arrays.weight > 0
    if reason is not None:
        use &= reason == LIGHTABLE
    area = vertex_areas(arrays.positions, arrays.triangles)[use]
    if not use.any() or area.sum() <= 0:
        return 0.0
    return float(np.average(np.asarray(radiance, np.float64)[use].mean(axis=1), weights=area))


def exposure_advice(radiance: float) -> str | None:
    """When a render of targets this bright needs exposure (more than a stop
    from mid grey), what to set; None when it does not."""
    if radiance <= 0:
        return "The targets get no light: the render is black."
    stops = float(np.log2(MID_GREY / radiance))
    if abs(stops) < 1.0:
        return None
    return (f"The lit targets average {radiance:.3g} W/(m² sr), {abs(stops):.1f} stops "
            f"{'below' if stops > 0 else 'above'} mid grey: set Color Management > Exposure to "
            f"{stops:+.1f} for a render that shows them as mid grey")
