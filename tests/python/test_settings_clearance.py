"""The link-step settings' clearance mode and body radius, from Python: keywords, getters,
defaults taken from the core, pickling, checks, and the body mode's effect checked by sampling
points along every link (an independent test of the segments, not of the solver's own distance)."""

import pickle

import numpy as np
import pytest

import hypersnake as hs


def test_fields_defaults_and_pickling():
    default = hs.LinkStepSettings()
    assert (default.clearance, default.body_radius) == ("body", 0.0)
    paper = hs.LinkStepSettings.paper()
    assert (paper.clearance, paper.body_radius) == ("joints", 0.0)
    assert paper == hs.LinkStepSettings(clearance="joints")
    thick = hs.LinkStepSettings(body_radius=0.05, max_iterations=80)
    assert (thick.clearance, thick.body_radius, thick.max_iterations) == ("body", 0.05, 80)
    for settings in (default, paper, thick):
        assert pickle.loads(pickle.dumps(settings)) == settings
    chain = hs.Chain.straight([0, 0], [-1, 0], 1.0, 4, settings=thick)
    assert chain.settings == thick
    assert pickle.loads(pickle.dumps(chain)).settings == thick
    assert "body_radius=0.05" in repr(thick)


def test_bad_values_are_input_errors():
    with pytest.raises(hs.InvalidInputError, match="clearance"):
        hs.LinkStepSettings(clearance="capsules")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="body_radius"):
        hs.LinkStepSettings(body_radius=-0.1)
    with pytest.raises(hs.InvalidInputError, match="body_radius"):
        hs.LinkStepSettings(body_radius=np.nan)
    with pytest.raises(hs.InvalidInputError):
        hs.LinkStepSettings(clearance="joints", body_radius=0.1)


def min_gauge_along_links(scene, positions, samples=50):
    """The smallest gauge over points sampled along every link of every pose."""
    t = np.linspace(0.0, 1.0, samples)[:, None]
    worst = np.inf
    for pose in positions.reshape(-1, *positions.shape[-2:]):
        for a, b in zip(pose[:-1], pose[1:]):
            points = a + t * (b - a)
            for obstacle in scene.obstacles:
                worst = min(worst, float(obstacle.gauge(points).min()))
    return worst


def test_body_mode_keeps_the_links_clear_and_joints_mode_may_cut_corners():
    scene = hs.Scene([hs.Superellipse([1.5, 1.0], [0.6, 0.6], 0.3)])
    path = hs.rounded_polyline([[0, 0], [2.1, 0], [2.1, 2.0]], radius=0.3, spacing=0.1, steps=40)
    chain = hs.Chain.straight([0, 0], [-1, 0], 3.0, 6, settings=hs.LinkStepSettings.paper())
    joints_only = hs.simulate(scene, chain, path)
    body = hs.simulate(scene, chain, path, settings=hs.LinkStepSettings())
    assert min_gauge_along_links(scene, joints_only.positions) < 1.0 - 1e-3
    assert min_gauge_along_links(scene, body.positions) >= 1.0 - 1e-9


def test_step_reports_say_how_many_substeps():
    # A wall 0.1 thick below a link: a small head step is made whole; a long drag of the head
    # that would sweep the link through the wall is split into sub-steps by the core's
    # tunnelling guard, and one that carries the link far past the wall, but not through it,
    # is not.
    scene = hs.Scene([hs.Superellipse([0.5, -1.6], [0.05, 1.4], 0.2)])
    small = hs.Chain.from_points([[0.0, 0.0], [1.0, 0.0]]).step(scene, [0.0, -0.01])
    assert small.substeps == 1
    jump = hs.Chain.from_points([[0.0, 0.0], [1.0, 0.0]]).step(scene, [0.0, -2.2])
    assert jump.substeps > 1
    away = hs.Chain.from_points([[0.0, 0.0], [1.0, 0.0]]).step(scene, [0.0, 2.2])
    assert away.substeps == 1
    assert pickle.loads(pickle.dumps(jump)) == jump
    assert hs.StepReport(substeps=3).substeps == 3
