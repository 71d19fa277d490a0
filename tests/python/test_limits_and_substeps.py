"""Joint limits and sub-steps from Python: bends measured from the positions, the thin-wall
jump, pickling, and errors naming what is wrong."""

import pickle

import numpy as np
import pytest

import hypersnake as hs


def bends(points):
    links = np.diff(points, axis=0)
    lengths = np.linalg.norm(links, axis=1)
    cos = np.sum(links[1:] * links[:-1], axis=1) / (lengths[1:] * lengths[:-1])
    return np.arccos(np.clip(cos, -1.0, 1.0))


@pytest.mark.parametrize("settings", [hs.LinkStepSettings.paper(), hs.LinkStepSettings()])
def test_every_bend_stays_within_its_limit(settings):
    scene = hs.Scene([hs.Superellipse([1.5, 0.8], [0.4, 0.3], 0.5, angle=0.3)])
    limits = [0.15 + 0.01 * j for j in range(19)]
    chain = hs.Chain.straight([0, 0], [-1, 0], 2.0, 20, settings=settings).with_max_bend(limits)
    # As given, to the bit (the arccosine of their cosines was up to ~1e-15 off).
    assert chain.max_bend == limits
    assert hs.Chain.straight([0, 0], [-1, 0], 2, 3).with_max_bend(0.1).max_bend == [0.1]
    s = 0.0125 * np.arange(1, 401)
    path = np.stack([s, 0.4 * np.sin(2 * s)], axis=1)
    result = hs.simulate(scene, chain, path)
    for step in range(result.steps + 1):
        assert np.all(bends(result.positions[step]) <= np.array(limits) + 1e-9), step
    assert result.max_link_length_error() < 1e-12


def test_a_limit_the_obstacles_leave_no_room_for_names_step_and_joint():
    p0 = np.array([0.0, 1.0])
    axis = np.array([-1.0, -1.0]) / np.sqrt(2.0)
    p1 = p0 + axis
    scene = hs.Scene([hs.Superellipse(p1 + axis, [0.35, 0.35], 1.0)])
    chain = hs.Chain.from_points([[0, 0], [-1, 0], [-2, 0]]).with_max_bend(0.2)
    with pytest.raises(hs.InfeasibleLinkStepError) as caught:
        chain.step(scene, p0)
    assert caught.value.step == 1 and caught.value.joint == 1
    assert "joint 1" in str(caught.value)


def test_bad_limits_and_bounds_raise_the_package_error():
    chain = hs.Chain.straight([0, 0], [-1, 0], 2.0, 4)
    for bad in (4.0, -0.1, float("nan"), [0.1, 0.2]):
        with pytest.raises(hs.InvalidInputError, match="max_bend"):
            chain.with_max_bend(bad)
    with pytest.raises(hs.InvalidInputError, match="max_bend"):
        chain.with_max_bend("sharp")
    for bad in (0, -1, 2**40):
        with pytest.raises(hs.InvalidInputError, match="max_substeps"):
            chain.with_max_substeps(bad)


def test_a_long_step_past_a_thin_wall_is_split_and_does_not_jump_it():
    wall = hs.Superellipse([0.5, -0.5], [0.05, 1.0], 0.2)
    scene = hs.Scene([wall])
    chain = hs.Chain.from_points([[0, 0], [1, 0]], settings=hs.LinkStepSettings.paper())
    unsplit = chain.with_max_substeps(1)
    assert unsplit.step(scene, [0.0, -2.2]).substeps == 1
    assert unsplit.positions[1][0] < 0.45          # jumped across the wall
    report = chain.step(scene, [0.0, -2.2])
    assert 1 < report.substeps < 1024
    assert chain.positions[1][0] > 0.5             # stayed on its side


def test_limits_and_bounds_survive_pickling():
    chain = hs.Chain.straight([0, 0, 0], [-1, 0, 0], 2.0, 5).with_max_bend([0.1, 0.2, 0.3, 0.4])
    chain = chain.with_max_substeps(8)
    copy = pickle.loads(pickle.dumps(chain))
    assert copy.max_bend == pytest.approx(chain.max_bend, abs=1e-15)
    assert copy.max_substeps == 8
    path = [[0.05 * k, 0.03 * k, 0.0] for k in range(1, 40)]
    scene = hs.Scene([], dim=3)
    np.testing.assert_array_equal(hs.simulate(scene, chain, path).positions,
                                  hs.simulate(scene, copy, path).positions)
