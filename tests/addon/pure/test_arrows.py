"""Arrow geometry of the candidate overlay."""
import numpy as np

from lightopt.core import arrows, native


def candidates():
    c = np.zeros(3, native.CANDIDATE_DTYPE)
    c["vertex_position"] = [[0, 0, 0], [1, 0, 0], [2, 0, 0]]
    c["light_position"] = [[0, 0, 2], [1, 1, 1], [2, 0, 0]]  # the last has zero length
    c["delta"] = [0.5, 2.0, 0.1]
    c["color"] = [[1, 0, 0, 1], [0, 1, 0, 1], [0.5, 0.5, 0, 1]]
    c["selected"] = [0, 1, 0]
    return c


def test_one_arrow_per_candidate_with_the_selected_last_and_emphasised():
    out = arrows.arrows_from_candidates(candidates())
    assert [a.delta for a in out] == [0.5, 0.1, 2.0]
    assert [a.selected for a in out] == [False, False, True]
    selected = out[-1]
    assert selected.opacity == arrows.SELECTED_OPACITY > arrows.OTHER_OPACITY == out[0].opacity
    assert selected.width > out[0].width
    assert selected.color == (0.0, 1.0, 0.0)


def test_arrows_go_from_vertex_to_light_with_the_head_at_the_light():
    first = arrows.arrows_from_candidates(candidates())[0]
    np.testing.assert_array_equal(first.shaft, [[0, 0, 0], [0, 0, 2]])
    np.testing.assert_array_equal(first.head[1], [0, 0, 2])
    # Wings: HEAD_FRACTION of the length back from the tip, symmetric.
    wings = first.head[[0, 2]]
    np.testing.assert_allclose(wings[:, 2], 2 - 2 * arrows.HEAD_FRACTION)
    np.testing.assert_allclose(wings.sum(axis=0) / 2, [0, 0, 2 - 2 * arrows.HEAD_FRACTION])
    assert np.linalg.norm(wings[0] - wings[1]) > 0


def test_a_zero_length_candidate_still_gives_an_arrow():
    zero = arrows.arrows_from_candidates(candidates())[1]
    assert np.all(np.isfinite(zero.head))


def test_the_selected_candidate_and_its_label():
    assert arrows.selected_candidate(candidates())["delta"] == 2.0
    assert arrows.selected_candidate(candidates()[:1]) is None
    assert arrows.delta_label(0.123456) == "delta 0.123"
