"""Single link steps from Python: ``solve_link_step`` and the Rust-timed batch
``_core._time_link_steps`` used by ``benches/compare_solvers.py``.

What is checked: the free step is the closed-form tractrix point; a blocked step lands on the
obstacle's surface at the link's length; a one-link chain step gives the same point to 1e-9
(the same Rust solver, over the chain's sub-steps); the batch returns the single-call answers
bit for bit, its clarabel method agrees with the solver (both in the paper's joints mode) on a
disc to 1e-6 where it solves the step, and its free method is the closed form; bad input raises ``InvalidInputError`` naming the argument.
"""

from __future__ import annotations

import numpy as np
import pytest

import hypersnake as hs
from hypersnake import _core


def disc_scene() -> hs.Scene:
    return hs.Scene([hs.Superellipse([0.0, -1.0], [0.5, 0.5], 1.0)])


# The paper's eq. 6 (only the follower point keeps clear), which the surface checks below and
# the clarabel reference solve; the default whole-body mode also keeps the link's segment clear.
PAPER = hs.LinkStepSettings.paper()


def test_free_step_is_the_closed_form():
    scene = hs.Scene([hs.Superellipse([5.0, 5.0], [0.5, 0.5], 1.0)])
    anchor, old = np.array([0.1, 0.2]), np.array([-0.7, 0.9])
    x, status = hs.solve_link_step(scene, anchor, old, 0.5)
    expected = anchor + 0.5 * (old - anchor) / np.linalg.norm(old - anchor)
    assert status == "free"
    assert x.dtype == np.float64 and x.shape == (2,)
    np.testing.assert_allclose(x, expected, rtol=0, atol=1e-15)


def test_blocked_step_slides_to_the_surface():
    x, status = hs.solve_link_step(disc_scene(), [0, 0], [0.1, -1.2], 1.0, settings=PAPER)
    assert status == "contact"
    assert abs(np.linalg.norm(x) - 1.0) < 1e-12
    assert abs(disc_scene().obstacles[0].gauge([x])[0] - 1.0) < 1e-9
    assert x[0] > 0  # towards the old position's side


def test_3d_blocked_step():
    ball = hs.Scene([hs.Superellipsoid([0, 0, -1.0], [0.5, 0.5, 0.5], [1.0, 1.0])])
    x, status = hs.solve_link_step(ball, [0, 0, 0], [0.05, 0.02, -1.3], 1.0)
    assert status == "contact" and x.shape == (3,)
    assert abs(np.linalg.norm(x) - 1.0) < 1e-12
    assert ball.obstacles[0].gauge([x])[0] >= 1.0 - 1e-9


def test_one_link_chain_step_gives_the_same_point():
    scene = disc_scene()
    chain = hs.Chain.from_points([[0.0, 0.5], [0.1, -1.6]], settings=PAPER)
    report = chain.step(scene, [0.0, 1.0])
    x, status = hs.solve_link_step(
        scene, [0.0, 1.0], [0.1, -1.6], float(chain.lengths[0]), settings=PAPER
    )
    assert status == "contact" and report.links_in_contact == 1
    # The chain may split the head's move into sub-steps (against tunnelling), each solved by
    # the same solver; the follower then slides along the surface in stages, which lands on
    # the same contact point to 1e-9 (measured 2.6e-10) rather than bit for bit.
    np.testing.assert_allclose(chain.positions[1], x, rtol=0, atol=1e-9)


def test_previous_direction_is_used_when_the_old_position_is_the_anchor():
    empty = hs.Scene([], dim=2)
    x, status = hs.solve_link_step(empty, [1, 1], [1, 1], 2.0, previous_direction=[0, -3])
    assert status == "free"
    np.testing.assert_allclose(x, [1.0, -1.0], atol=1e-15)
    x, _ = hs.solve_link_step(empty, [1, 1], [1, 1], 2.0)
    np.testing.assert_allclose(x, [3.0, 1.0], atol=1e-15)


def test_settings_are_used():
    starved = hs.LinkStepSettings(max_iterations=1, fallback=False)
    _, status = hs.solve_link_step(disc_scene(), [0, 0], [0.0, -1.2], 1.0, settings=starved)
    assert status == "unconverged"


def batch():
    rng = np.random.default_rng(5)
    scenes, anchors, olds, lengths = [], [], [], []
    for _ in range(20):
        angle = rng.uniform(0, 2 * np.pi)
        d = np.array([np.cos(angle), np.sin(angle)])
        length = rng.uniform(0.5, 1.5)
        anchor = rng.uniform(-1, 1, 2)
        centre = anchor + d * length + rng.uniform(-0.1, 0.1, 2)
        scenes.append(hs.Scene([hs.Superellipse(centre, [0.4 * length, 0.4 * length], 1.0)]))
        anchors.append(anchor)
        olds.append(anchor + d * length * rng.uniform(0.5, 1.5))
        lengths.append(length)
    return scenes, np.array(anchors), np.array(olds), np.array(lengths)


def test_batch_returns_the_single_call_answers():
    scenes, anchors, olds, lengths = batch()
    positions, statuses, seconds = _core._time_link_steps(scenes, anchors, olds, lengths, "solver", 3)
    assert positions.shape == (20, 2) and len(statuses) == 20
    assert len(seconds) == 3 and all(s >= 0 for s in seconds)
    for k in range(20):
        x, status = hs.solve_link_step(scenes[k], anchors[k], olds[k], lengths[k])
        assert np.array_equal(positions[k], x) and statuses[k] == status == "contact"


def test_batch_socp_and_free_methods():
    scenes, anchors, olds, lengths = batch()
    solver, _, _ = _core._time_link_steps(scenes, anchors, olds, lengths, settings=PAPER)
    socp, statuses, _ = _core._time_link_steps(
        scenes, anchors, olds, lengths, method="socp", settings=PAPER
    )
    # Started from the free direction deep inside the disc, the SOCP's first subproblems are
    # infeasible and it can give up (14 of these 20 are solved): "failed", position NaN.
    solved = np.array([status == "solved" for status in statuses])
    assert set(statuses) <= {"solved", "failed"} and solved.sum() >= 10
    assert np.isnan(socp[~solved]).all()
    displacement = lambda x: np.linalg.norm(x - olds, axis=1)  # noqa: E731
    np.testing.assert_allclose(
        displacement(socp)[solved], displacement(solver)[solved], rtol=0, atol=1e-6
    )
    free, statuses, _ = _core._time_link_steps(scenes, anchors, olds, lengths, method="free")
    assert set(statuses) == {"free"}
    offset = olds - anchors
    expected = anchors + offset * (lengths / np.linalg.norm(offset, axis=1))[:, None]
    np.testing.assert_allclose(free, expected, rtol=0, atol=1e-15)


def test_batch_3d():
    ball = hs.Scene([hs.Superellipsoid([0, 0, -1.0], [0.5, 0.5, 0.5], [1.0, 1.0])])
    positions, statuses, _ = _core._time_link_steps(
        [ball, ball], [[0, 0, 0], [0, 0, 0]], [[0.05, 0.02, -1.3], [0, 2, 0]], [1.0, 1.0]
    )
    assert statuses == ["contact", "free"]
    np.testing.assert_allclose(positions[1], [0, 1, 0], atol=1e-15)


def test_bad_input_names_the_argument():
    scenes, anchors, olds, lengths = batch()
    with pytest.raises(hs.InvalidInputError, match="method"):
        _core._time_link_steps(scenes, anchors, olds, lengths, method="newton")
    with pytest.raises(hs.InvalidInputError, match="anchors"):
        _core._time_link_steps(scenes, anchors[:3], olds, lengths)
    with pytest.raises(hs.InvalidInputError, match=r"lengths\[2\]"):
        _core._time_link_steps(scenes, anchors, olds, np.where(np.arange(20) == 2, -1.0, lengths))
    with pytest.raises(hs.InvalidInputError, match=r"scenes\[1\]"):
        _core._time_link_steps([scenes[0], hs.Scene([], dim=3)], anchors[:2], olds[:2], lengths[:2])
    with pytest.raises(hs.InvalidInputError, match="anchor"):
        hs.solve_link_step(disc_scene(), [0, 0, 0], [0, 1], 1.0)
    with pytest.raises(hs.InvalidInputError):
        hs.solve_link_step(disc_scene(), [0, 0], [0, 1], -1.0)
