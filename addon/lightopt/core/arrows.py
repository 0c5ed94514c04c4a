"""Light-candidate arrows (thesis 3.3): geometry only, drawn by the overlay.

An arrow goes from the candidate's vertex to its proposed light position,
coloured by the candidate's colour (the library's HSV ramp, red for the
smallest difference to green for the largest). The selected candidate is
opaque and thicker, the others translucent; the selected one comes last so
it is drawn on top.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

SELECTED_OPACITY = 1.0
OTHER_OPACITY = 0.35
SELECTED_WIDTH = 40
OTHER_WIDTH = 15
HEAD_FRACTION = 0.15  # head length over arrow length
HEAD_ANGLE_TAN = 0.5  # half-width of the head over its length


@dataclass
class Arrow:
    shaft: np.ndarray  # (2, 3): vertex position, light position
    head: np.ndarray  # (3, 3): one wing, the tip, the other wing
    color: tuple[float, float, float]
    opacity: float
    width: int
    selected: bool
    delta: float


def _perpendicular(direction: np.ndarray) -> np.ndarray:
    """A unit vector perpendicular to direction, preferring the horizontal
    so heads read well from the usual views (Blender is z-up)."""
    side = np.cross(direction, (0.0, 0.0, 1.0))
    if np.linalg.norm(side) < 1e-6 * max(np.linalg.norm(direction), 1e-30):
        side = np.cross(direction, (1.0, 0.0, 0.0))
    return side / np.linalg.norm(side)


def arrows_from_candidates(candidates: np.ndarray) -> list[Arrow]:
    """One Arrow per candidate (native.CANDIDATE_DTYPE), selected last."""
    order = np.argsort(candidates["selected"] != 0, kind="stable")
    out = []
    for c in candidates[order]:  # at most candidates.shown + 1, about a hundred
        start = np.asarray(c["vertex_position"], np.float64)
        tip = np.asarray(c["light_position"], np.float64)
        direction = tip - start
        length = float(np.linalg.norm(direction))
        selected = bool(c["selected"])
        if length > 0:
            back = -direction / length * HEAD_FRACTION * length
            side = _perpendicular(direction) * HEAD_ANGLE_TAN * HEAD_FRACTION * length
            head = np.array([tip + back + side, tip, tip + back - side])
        else:
            head = np.array([tip, tip, tip])
        out.append(Arrow(shaft=np.array([start, tip]), head=head,
                         color=tuple(float(v) for v in c["color"][:3]),
                         opacity=SELECTED_OPACITY if selected else OTHER_OPACITY,
                         width=SELECTED_WIDTH if selected else OTHER_WIDTH,
                         selected=selected, delta=float(c["delta"])))
    return out


def selected_candidate(candidates: np.ndarray):
    """The selected candidate's row, or None."""
    rows = candidates[candidates["selected"] != 0]
    return rows[0] if len(rows) else None


def delta_label(delta: float) -> str:
    """The label beside the selected arrow (ASCII: Blender's built-in 3D
    font has no Greek letters)."""
    return f"delta {delta:.3g}"
