"""Every exception class, its attributes, and the promise of no PanicException for any input."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import hypersnake as hs

ATTRIBUTES = ("step", "link", "obstacle", "obstacles", "joint", "partial", "job")


def test_hierarchy():
    assert issubclass(hs.HypersnakeError, Exception)
    assert issubclass(hs.InvalidInputError, hs.HypersnakeError)
    assert issubclass(hs.InvalidInputError, ValueError)
    for cls in (hs.HeadInsideObstacleError, hs.InfeasibleLinkStepError, hs.SolverError):
        assert issubclass(cls, hs.HypersnakeError) and not issubclass(cls, ValueError)
    for cls in (hs.HypersnakeError, hs.InvalidInputError, hs.HeadInsideObstacleError,
                hs.InfeasibleLinkStepError, hs.SolverError):
        assert cls.__module__ == "hypersnake._core"
        error = cls("message")
        assert all(getattr(error, name) is None for name in ATTRIBUTES)


@pytest.mark.parametrize(
    "make, needle",
    [
        (lambda: hs.Superellipse([0, 0], [1, 1], 1.5), "exponents"),
        (lambda: hs.Superellipse([0, 0], [1, -1], 0.5), "semi_axes"),
        (lambda: hs.Superellipse([0, 0], [1, 1], 0.5, angle=float("nan")), "angle"),
        (lambda: hs.Superellipse([0, 0, 0], [1, 1], 0.5), "centre: expected shape (2,)"),
        (lambda: hs.Superellipse([[0, 0]], [1, 1], 0.5), "centre: expected shape (2,)"),
        (lambda: hs.Superellipse(["a", "b"], [1, 1], 0.5), "centre"),
        (lambda: hs.Superellipse([0, np.inf], [1, 1], 0.5), "centre[1]"),
        (lambda: hs.Superellipse([1j, 0], [1, 1], 0.5), "complex"),
        (lambda: hs.Superellipse([True, False], [1, 1], 0.5), "bool"),
        (lambda: hs.Superellipsoid([0, 0, 0], [1, 1, 1], [1, 1, 1]), "exponents: expected shape (2,)"),
        (lambda: hs.Superellipsoid([0, 0, 0], [1, 1, 1], [1, 0]), "exponents"),
        (lambda: hs.Superellipsoid([0, 0, 0], [1, 1, 1], [1, 1], rotation=[0, 0, 0, 0]), "rotation"),
        (lambda: hs.Superellipsoid([0, 0, 0], [1, 1, 1], [1, 1], rotation=np.ones((3, 3))), "rotation matrix"),
        (lambda: hs.Superellipsoid([0, 0, 0], [1, 1, 1], [1, 1], rotation=-np.eye(3)), "determinant"),
        (lambda: hs.Superellipsoid([0, 0, 0], [1, 1, 1], [1, 1], rotation=[1, 0, 0]), "rotation"),
        (lambda: hs.Scene([]), "dim"),
        (lambda: hs.Scene([], dim=4), "dim"),
        (lambda: hs.Scene([1, 2]), "obstacles[0]"),
        (lambda: hs.Scene(5), "obstacles"),
        (lambda: hs.Scene([hs.Superellipse([0, 0], [1, 1], 1), hs.Superellipsoid([0, 0, 0], [1, 1, 1], [1, 1])]), "obstacles[1]"),
        (lambda: hs.Scene([hs.Superellipse([0, 0], [1, 1], 1)], dim=3), "dim"),
        (lambda: hs.Chain.straight([0, 0], [0, 0], 1.0, 3), "direction"),
        (lambda: hs.Chain.straight([0, 0], [1, 0, 0], 1.0, 3), "direction: expected shape (2,)"),
        (lambda: hs.Chain.straight([0, 0], [1, 0], -1.0, 3), "length"),
        (lambda: hs.Chain.straight([0, 0], [1, 0], 1.0, 0), "links"),
        (lambda: hs.Chain.straight([0, 0], [1, 0], 1.0, -3), "links"),
        (lambda: hs.Chain.straight([0, 0, 0, 0], [1, 0], 1.0, 3), "head: expected shape (2,) or (3,)"),
        (lambda: hs.Chain.from_points([[0, 0]]), "at least 2 points"),
        (lambda: hs.Chain.from_points([[0, 0], [0, 0]]), "length"),
        (lambda: hs.Chain.from_points([[0, 0, 0, 0], [1, 0, 0, 0]]), "points: expected shape (n, 2 or 3)"),
        (lambda: hs.Chain.from_points([0, 1, 2]), "points: expected shape (n, 2 or 3)"),
        (lambda: hs.Chain.from_points([[0, 0], [1, np.nan]]), "points[1, 1]"),
        (lambda: hs.LinkStepSettings(angle_tolerance=0.0), "angle_tolerance"),
        (lambda: hs.LinkStepSettings(max_iterations=0), "max_iterations"),
        (lambda: hs.LinkStepSettings(contact_tolerance=float("nan")), "contact_tolerance"),
        (lambda: hs.rounded_polyline([[0, 0]], 0.5, 0.1, 10), "corners"),
        (lambda: hs.rounded_polyline([[0, 0], [1, 0]], 0.5, 0.0, 10), "spacing"),
        (lambda: hs.parse_scene_file("{"), "scene file"),
    ],
)
def test_invalid_input_names_the_argument(make, needle):
    with pytest.raises(hs.InvalidInputError) as info:
        make()
    assert needle in str(info.value)
    assert isinstance(info.value, ValueError)


def test_simulate_input_errors(paper2d, paper3d):
    scene2, chain2, path2 = paper2d
    scene3, chain3, path3 = paper3d
    with pytest.raises(hs.InvalidInputError, match=r"path: expected shape \(n, 2\), got shape \(540, 3\)"):
        hs.simulate(scene2, chain2, np.zeros((540, 3)))
    with pytest.raises(hs.InvalidInputError, match="scene: is 3D, the chain is 2D"):
        hs.simulate(scene3, chain2, path2)
    with pytest.raises(hs.InvalidInputError, match="head path"):
        hs.simulate(scene2, chain2, np.zeros((0, 2)))
    bad = path3.copy()
    bad[7, 2] = np.nan
    with pytest.raises(hs.InvalidInputError, match=r"path\[7, 2\] is NaN"):
        hs.simulate(scene3, chain3, bad)
    with pytest.raises(hs.InvalidInputError, match="head: expected shape"):
        chain2.copy().step(scene2, [1.0, 2.0, 3.0])
    # A wrong type is named too (pyo3's own TypeError did not say which argument).
    with pytest.raises(hs.InvalidInputError, match="chain: expected a Chain"):
        hs.simulate(scene2, "not a chain", path2)


def test_joint_inside_obstacle():
    scene = hs.Scene([hs.Superellipse([-0.5, 0], [0.2, 0.2], 1.0)])
    chain = hs.Chain.straight([0, 0], [-1, 0], 1.0, 4)
    with pytest.raises(hs.InvalidInputError) as info:
        hs.simulate(scene, chain, [[0.1, 0.0]])
    error = info.value
    assert (error.joint, error.obstacle, error.step) == (2, 0, None)
    assert error.partial.steps == 0 and error.partial.positions.shape == (1, 5, 2)
    with pytest.raises(hs.InvalidInputError):
        chain.check_clear(scene)


def test_head_inside_obstacle():
    scene = hs.Scene([hs.Superellipse([2, 0], [0.5, 0.5], 1.0)])
    chain = hs.Chain.straight([0, 0], [-1, 0], 1.0, 4)
    path = [[0.1 * k, 0.0] for k in range(1, 31)]
    with pytest.raises(hs.HeadInsideObstacleError) as info:
        hs.simulate(scene, chain, path)
    error = info.value
    assert (error.step, error.obstacle, error.link) == (16, 0, None)
    assert "step 16" in str(error)
    partial = error.partial
    assert isinstance(partial, hs.Trajectory)
    assert partial.steps == 15 and partial.positions.shape == (16, 5, 2)
    assert np.allclose(partial.positions[1:, 0], path[:15])
    # The streaming step fails the same way and leaves the chain as it was.
    stepper = chain.copy()
    for head in path[:15]:
        stepper.step(scene, head)
    before = stepper.positions
    with pytest.raises(hs.HeadInsideObstacleError) as info:
        stepper.step(scene, path[15])
    assert info.value.step == 16 and info.value.partial is None
    assert np.array_equal(stepper.positions, before)


def pocket():
    """Four near-rectangles around (10, 10) leave a free pocket smaller than a link."""
    blocks = [
        hs.Superellipse([8.5, 10], [1, 3], 0.1),
        hs.Superellipse([11.5, 10], [1, 3], 0.1),
        hs.Superellipse([10, 8.5], [3, 1], 0.1),
        hs.Superellipse([10, 11.5], [3, 1], 0.1),
    ]
    return hs.Scene(blocks)


def test_infeasible_link_step():
    chain = hs.Chain.straight([0, 0], [-1, 0], 2.0, 2)
    with pytest.raises(hs.InfeasibleLinkStepError) as info:
        hs.simulate(pocket(), chain, [[0.1, 0.0], [10.0, 10.0]])
    error = info.value
    assert (error.step, error.link) == (2, 0)
    assert error.obstacles == (0, 1, 2, 3) and error.obstacle == 0
    assert error.partial.steps == 1
    assert "every direction is blocked" in str(error)


def test_solver_error_when_fallback_is_off(paper3d):
    """With an unreachable tolerance (or a tiny iteration budget) and no fallback, some link
    step of the paper's 3D scene runs out of iterations: SolverError, with step, link and the
    partial trajectory."""
    scene, chain, path = paper3d
    attempts = [dict(angle_tolerance=1e-300, max_iterations=10)] + [dict(max_iterations=b) for b in (10, 15)]
    for attempt in attempts:
        settings = hs.LinkStepSettings(fallback=False, **attempt)
        try:
            hs.simulate(scene, chain, path, settings)
        except hs.SolverError as error:
            assert error.step is not None and error.link is not None and error.obstacle is None
            assert error.partial.steps == error.step - 1
            assert f"step {error.step} (path[{error.step - 1}]), link {error.link}" in str(error)
            break
    else:
        pytest.fail("the solver converged with every setting tried: SolverError not reached")


def test_errors_pickle_with_their_attributes():
    chain = hs.Chain.straight([0, 0], [-1, 0], 2.0, 2)
    with pytest.raises(hs.InfeasibleLinkStepError) as info:
        hs.simulate(pocket(), chain, [[0.1, 0.0], [10.0, 10.0]])
    again = pickle.loads(pickle.dumps(info.value))
    assert type(again) is hs.InfeasibleLinkStepError
    assert (again.step, again.link, again.obstacles) == (2, 0, (0, 1, 2, 3))
    assert np.array_equal(again.partial.positions, info.value.partial.positions)
    assert str(again) == str(info.value)


GARBAGE = [None, 1, -1, 1e308, float("nan"), float("inf"), "x", b"x", [], [[]], [[[1.0]]], {}, object(),
           np.zeros((0, 2)), np.zeros((3, 0)), np.full((2, 2), np.nan), np.array(["a", "b"]),
           np.zeros((2, 2), dtype=complex), 2**70, -2**70, 2**62]


def test_no_panic_for_any_input(paper2d):
    """Garbage in every argument raises a normal exception (never a PanicException, which
    derives from BaseException, not Exception)."""
    scene, chain, path = paper2d
    calls = [
        lambda v: hs.Superellipse(v, [1, 1], 0.5),
        lambda v: hs.Superellipse([0, 0], v, 0.5),
        lambda v: hs.Superellipse([0, 0], [1, 1], v),
        lambda v: hs.Superellipse([0, 0], [1, 1], 0.5, v),
        lambda v: hs.Superellipsoid([0, 0, 0], [1, 1, 1], [1, 1], v),
        lambda v: hs.Superellipsoid(v, v, v, v),
        lambda v: hs.Scene(v),
        lambda v: hs.Scene([], v),
        lambda v: hs.Chain.straight(v, [1, 0], 1.0, 3),
        lambda v: hs.Chain.straight([0, 0], [1, 0], v, 3),
        lambda v: hs.Chain.straight([0, 0], [1, 0], 1.0, v),
        lambda v: hs.Chain.from_points(v),
        lambda v: hs.simulate(scene, chain, v),
        lambda v: hs.simulate(scene, chain, path, v),
        lambda v: hs.simulate_batch(v),
        lambda v: hs.simulate_batch([(scene, chain, v)]),
        lambda v: chain.copy().step(scene, v),
        lambda v: hs.rounded_polyline(v, 0.5, 0.1, 10),
        lambda v: hs.rounded_polyline([[0, 0], [1, 0]], v, 0.1, 10),
        lambda v: hs.rounded_polyline([[0, 0], [1, 0]], 0.5, v, 10),
        lambda v: hs.rounded_polyline([[0, 0], [1, 0]], 0.5, 1e-300, v),
        lambda v: hs.rounded_polyline([[0, 0], [1, 0]], 0.5, 0.1, v),
        lambda v: hs.parse_scene_file(v),
        lambda v: hs.Trajectory(v, v, v, v, v, v, v),
        lambda v: scene.clearance(v),
        lambda v: hs._core._restore_obstacle(v, v, v, v),
        lambda v: hs._core._restore_chain(v, [1.0], hs.LinkStepSettings(), 0),
    ]
    for call in calls:
        for value in GARBAGE:
            try:
                call(value)
            except Exception:  # noqa: BLE001 - any ordinary exception is fine
                pass
            except BaseException as error:  # pragma: no cover - the failure being tested for
                pytest.fail(f"{type(error).__name__} for {value!r}: {error}")
