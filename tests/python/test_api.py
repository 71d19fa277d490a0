"""API round trips, shapes, dtypes and array-like inputs."""

from __future__ import annotations

import copy

import numpy as np
import pytest

import hypersnake as hs


def test_superellipse_round_trip():
    block = hs.Superellipse(centre=[3, 0], semi_axes=[1.0, 0.5], exponent=0.2, angle=0.3)
    assert block.dim == 2
    assert block.centre.dtype == np.float64 and block.centre.tolist() == [3.0, 0.0]
    assert block.semi_axes.tolist() == [1.0, 0.5]
    assert block.exponent == 0.2
    assert block.angle == pytest.approx(0.3, abs=1e-15)
    r = block.rotation_matrix
    assert r.shape == (2, 2) and np.allclose(r @ r.T, np.eye(2))
    assert block.contains([3.0, 0.1]) and not block.contains([5.0, 0.0])
    gauges = block.gauge([[3.0, 0.0], [3.0 + 2 * np.cos(0.3), 2 * np.sin(0.3)]])
    assert gauges.shape == (2,) and gauges[0] == 0.0 and gauges[1] == pytest.approx(2.0)
    assert block == hs.Superellipse([3, 0], [1.0, 0.5], 0.2, 0.3)
    assert block != hs.Superellipse([3, 0], [1.0, 0.5], 0.2, 0.4)
    assert "Superellipse(" in repr(block)


def test_superellipsoid_rotations_agree():
    angle = 0.7
    quaternion = [np.cos(angle / 2), 0, 0, np.sin(angle / 2)]
    matrix = np.array([[np.cos(angle), -np.sin(angle), 0], [np.sin(angle), np.cos(angle), 0], [0, 0, 1]])
    a = hs.Superellipsoid([1, 2, 3], [1, 2, 3], [0.5, 0.3], rotation=quaternion)
    b = hs.Superellipsoid([1, 2, 3], [1, 2, 3], [0.5, 0.3], rotation=matrix)
    assert np.allclose(a.quaternion, b.quaternion, atol=1e-14)
    assert np.allclose(a.rotation_matrix, matrix, atol=1e-14)
    assert a.dim == 3 and a.exponents.tolist() == [0.5, 0.3]
    # Non-unit quaternions are normalised.
    c = hs.Superellipsoid([0, 0, 0], [1, 1, 1], [1, 1], rotation=[2, 0, 0, 0])
    assert c.quaternion.tolist() == [1.0, 0.0, 0.0, 0.0]
    # No rotation.
    d = hs.Superellipsoid([0, 0, 0], [1, 1, 1], [1, 1])
    assert np.array_equal(d.rotation_matrix, np.eye(3))
    # The rotation read back rebuilds the same obstacle bit for bit.
    e = hs.Superellipsoid(a.centre, a.semi_axes, a.exponents, rotation=a.quaternion)
    assert e == a


def test_scene():
    obstacles = [hs.Superellipse([2, 0], [0.5, 0.5], 1.0), hs.Superellipse([50, 0], [0.5, 0.5], 1.0)]
    scene = hs.Scene(obstacles)
    assert scene.dim == 2 and len(scene) == 2
    assert scene.obstacles == obstacles
    assert scene.clearance([[2.0, 1.0]]).tolist() == [1.0]
    assert scene.deepest_containing([2.0, 0.25]) == (0, 0.5)
    assert scene.deepest_containing([0.0, 0.0]) is None
    assert hs.Scene([], dim=3).dim == 3
    assert hs.Scene(dim=2).clearance([[0.0, 0.0]])[0] == np.inf
    assert hs.Scene(iter(obstacles)) == scene


def test_chain_constructors_and_step():
    chain = hs.Chain.straight(head=[0, 0], direction=[-2, 0], length=5.0, links=30)
    assert (chain.dim, chain.links, chain.steps_taken) == (2, 30, 0)
    assert chain.positions.shape == (31, 2) and chain.positions.dtype == np.float64
    assert chain.lengths.shape == (30,)
    assert np.allclose(chain.lengths, 5.0 / 30)
    assert chain.settings == hs.LinkStepSettings()
    report = chain.step(hs.Scene(dim=2), [0.05, 0.0])
    assert isinstance(report, hs.StepReport)
    assert report == hs.StepReport(0, float("inf"), 0, 0)
    assert chain.steps_taken == 1
    assert chain.positions[-1, 0] == pytest.approx(-4.95)
    assert chain.link_contacts.dtype == np.uint8 and chain.link_contacts.shape == (30,)

    bent = hs.Chain.from_points([[0, 0, 0], [-1, 0, 0], [-1, -2, 0]])
    assert bent.dim == 3 and bent.lengths.tolist() == [1.0, 2.0]
    twin = bent.copy()
    twin.step(hs.Scene(dim=3), [0.5, 0, 0])
    assert bent.steps_taken == 0 and twin.steps_taken == 1
    assert copy.deepcopy(twin).positions.tolist() == twin.positions.tolist()


def test_settings():
    settings = hs.LinkStepSettings(max_iterations=200, fallback=False)
    assert settings.max_iterations == 200 and settings.fallback is False
    assert settings.angle_tolerance == hs.LinkStepSettings().angle_tolerance
    chain = hs.Chain.straight([0, 0, 0], [-1, 0, 0], 1.0, 2, settings=settings)
    assert chain.settings == settings
    assert "max_iterations=200" in repr(settings)
    assert not hasattr(settings, "search_directions")


def test_settings_are_given_by_keyword():
    with pytest.raises(TypeError, match="keyword"):
        hs.LinkStepSettings(1e-10)  # type: ignore[misc]
    with pytest.raises(TypeError, match="keyword"):
        hs.LinkStepSettings(1e-10, 500, 1e-9)  # type: ignore[misc]
    with pytest.raises(TypeError):
        hs.LinkStepSettings(search_directions=16)  # type: ignore[call-arg]
    # The signature Python shows is keyword-only.
    import inspect
    parameters = inspect.signature(hs.LinkStepSettings).parameters.values()
    assert all(p.kind is inspect.Parameter.KEYWORD_ONLY for p in parameters)


def test_pickles_of_the_positional_settings_with_search_directions_still_load():
    # What a pickle of LinkStepSettings held when the fields were positional and
    # search_directions (without effect, dropped) was the third: the class and seven values.
    import pickle

    class Old:
        def __reduce__(self):
            return (hs.LinkStepSettings, (1e-10, 50, 8, 1e-8, False, "joints", 0.0))

    old = pickle.dumps(Old())
    settings = pickle.loads(old)
    assert settings == hs.LinkStepSettings(angle_tolerance=1e-10, max_iterations=50,
                                           contact_tolerance=1e-8, fallback=False, clearance="joints")
    # New pickles are by keyword, and round-trip.
    assert pickle.loads(pickle.dumps(settings)) == settings


def test_scene_files_with_search_directions_still_load():
    text = """{"dim": 2, "obstacles": [], "chain": {"points": [[0, 0], [-1, 0]]},
               "path": {"points": [[0.1, 0]]}, "settings": {"max_iterations": 70, "search_directions": 12}}"""
    scene, chain, path = hs.parse_scene_file(text)
    assert chain.settings == hs.LinkStepSettings(max_iterations=70)
    assert "search_directions" not in scene.to_json(chain, path)


def test_simulate_shapes_and_dtypes(paper2d, paper3d):
    for scene, chain, path in (paper2d, paper3d):
        result = hs.simulate(scene, chain, path)
        steps, links, dim = len(path), chain.links, chain.dim
        assert (result.steps, result.links, result.dim, len(result)) == (steps, links, dim, steps)
        assert result.positions.shape == (steps + 1, links + 1, dim)
        assert result.positions.dtype == np.float64 and result.positions.flags.c_contiguous
        for name in ("links_in_contact", "iterations", "fallbacks"):
            array = getattr(result, name)
            assert array.shape == (steps,) and array.dtype == np.uint32, name
        assert result.min_clearance.shape == (steps,) and result.min_clearance.dtype == np.float64
        assert result.link_contacts.shape == (steps, links) and result.link_contacts.dtype == np.uint8
        assert result.lengths.shape == (links,)
        # Row 0 is the chain before the first step; the head follows the path.
        assert np.array_equal(result.positions[0], chain.positions)
        assert np.array_equal(result.positions[1:, 0], path)
        # The chain passed in is not moved.
        assert chain.steps_taken == 0
        # The paper's claims: lengths kept, no joint inside an obstacle, contact happens.
        assert result.max_link_length_error() < 1e-12
        joints = result.positions.reshape(-1, dim)
        assert scene.clearance(joints).min() >= -1e-9
        assert result.links_in_contact.max() > 0


def test_positions_are_handed_over_without_a_copy(paper2d):
    scene, chain, path = paper2d
    positions = hs.simulate(scene, chain, path[:10]).positions
    # numpy does not own the buffer: it belongs to the Rust Vec it was made from.
    assert not positions.flags.owndata
    assert type(positions.base).__name__ == "PySliceContainer"


def test_array_likes_are_accepted(paper2d):
    scene, chain, path = paper2d
    reference = hs.simulate(scene, chain, path[:50]).positions
    as_lists = hs.simulate(scene, chain, path[:50].tolist()).positions
    strided = np.zeros((50, 4))
    strided[:, ::2] = path[:50]
    non_contiguous = hs.simulate(scene, chain, strided[:, ::2]).positions
    fortran = hs.simulate(scene, chain, np.asfortranarray(path[:50])).positions
    float32 = path[:50].astype(np.float32)
    as_float32 = hs.simulate(scene, chain, float32).positions
    assert np.array_equal(reference, as_lists)
    assert np.array_equal(reference, non_contiguous)
    assert np.array_equal(reference, fortran)
    assert np.array_equal(as_float32[1:, 0], float32.astype(np.float64))
    # Integer arrays and tuples.
    chain2 = hs.Chain.straight(np.array([0, 0]), (-1, 0), 2, 4)
    result = hs.simulate(hs.Scene(dim=2), chain2, np.array([[1, 0], [2, 0]]))
    assert result.positions[-1, 0].tolist() == [2.0, 0.0]


def test_rounded_polyline():
    path = hs.rounded_polyline([[0, 0], [2, 0], [2, 2]], 0.5, 0.1, 10)
    assert path.shape == (10, 2)
    assert np.allclose(path[-1], [1.0, 0.0])
    path3 = hs.rounded_polyline([[0, 0, 0], [2, 0, 0], [2, 2, 0]], 0.5, 0.1, 1000)
    assert path3.shape[1] == 3 and len(path3) < 1000


def test_trajectory_constructor_round_trip(paper2d):
    scene, chain, path = paper2d
    result = hs.simulate(scene, chain, path[:20])
    rebuilt = hs.Trajectory(
        result.positions, result.lengths, result.links_in_contact, result.min_clearance,
        result.iterations, result.fallbacks, result.link_contacts,
    )
    assert rebuilt.steps == 20 and np.array_equal(rebuilt.positions, result.positions)
    assert rebuilt.max_link_length_error() == result.max_link_length_error()
    with pytest.raises(hs.InvalidInputError, match="lengths"):
        hs.Trajectory(result.positions, result.lengths[:-1], result.links_in_contact,
                      result.min_clearance, result.iterations, result.fallbacks, result.link_contacts)


def test_streaming_steps_equal_simulate(paper2d):
    scene, chain, path = paper2d
    result = hs.simulate(scene, chain, path[:120])
    stepper = chain.copy()
    for k, head in enumerate(path[:120], start=1):
        report = stepper.step(scene, head)
        assert report.links_in_contact == result.links_in_contact[k - 1]
        assert np.array_equal(stepper.positions, result.positions[k])


def test_figures_of_merit(paper2d):
    scene, chain, path = paper2d
    merit = hs.figures_of_merit(scene, hs.simulate(scene, chain, path), seconds=0.01)
    assert merit.max_link_length_error < 1e-12 and merit.min_clearance >= -1e-9
    assert merit.steps_with_contact > 0
    assert merit.mean_displacement.shape == (31,)
    # Motion dies down along the body.
    assert merit.mean_displacement[-1] < merit.mean_displacement[1]
    text = str(merit)
    assert "link-length" in text and "time per link step" in text and "tail" in text


def test_segment_clipping_of_a_run_that_failed_at_its_first_step(paper2d):
    scene, chain, path = paper2d
    inside = np.array([scene.obstacles[0].centre])
    with pytest.raises(hs.HeadInsideObstacleError) as info:
        hs.simulate(scene, chain, inside)
    partial = info.value.partial
    assert partial.steps == 0
    # No step, no segment that moved: nothing clipped (this was a reshape error).
    assert hs.segment_clipping(scene, partial) == (0, float("inf"))
    steps, smallest = hs.segment_clipping(scene, hs.simulate(scene, chain, path[:200]))
    assert steps > 0 and smallest == 0.0
