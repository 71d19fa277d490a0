"""Beyond the paper, from Python: the exact tractrix step, joint angles and the fixed-base arm,
each against an independent reference (the analytic tractrix and a numerical integration of
its equation, forward kinematics written here from the documented convention, the two-link
inverse kinematics, obstacle gauges evaluated here)."""

import copy
import pickle

import numpy as np
import pytest

import hypersnake as hs

EMPTY2 = hs.Scene([], dim=2)
EMPTY3 = hs.Scene([], dim=3)


# ---------------------------------------------------------------------------------------
# Exact tractrix


def analytic_tractrix(s):
    """Link of 1, follower from (0, 1), anchor dragged from the origin along +x."""
    return np.array([s - np.tanh(s), 1.0 / np.cosh(s)])


def integrate_tractrix(a0, e, s, q0, steps=20000):
    """q' = (u.e) u with u = (a - q)/|a - q|, by classical RK4."""
    h = s / steps

    def velocity(t, q):
        u = a0 + e * t - q
        u = u / np.linalg.norm(u)
        return u * (u @ e)

    q = np.array(q0, dtype=float)
    for k in range(steps):
        t = k * h
        k1 = velocity(t, q)
        k2 = velocity(t + h / 2, q + k1 * h / 2)
        k3 = velocity(t + h / 2, q + k2 * h / 2)
        k4 = velocity(t + h, q + k3 * h)
        q = q + (k1 + 2 * k2 + 2 * k3 + k4) * h / 6
    return q


def test_tractrix_end_matches_the_analytic_curve_and_the_integrated_equation():
    for s in (0.01, 0.7, 3.0):
        end = hs.tractrix_end([0, 0], [s, 0], [0, 1])
        assert np.abs(end - analytic_tractrix(s)).max() < 1e-12
    rng = np.random.default_rng(5)
    for _ in range(5):
        a0 = rng.uniform(-1, 1, 3)
        e = rng.normal(size=3)
        e /= np.linalg.norm(e)
        s = rng.uniform(0.1, 3.0)
        q0 = a0 + rng.normal(size=3)
        end = hs.tractrix_end(a0, a0 + s * e, q0)
        assert np.linalg.norm(end - integrate_tractrix(a0, e, s, q0, steps=4000)) < 1e-9


def test_tractrix_end_rejects_bad_input():
    with pytest.raises(hs.InvalidInputError):
        hs.tractrix_end([0, 0], [1, 0], [0, 0])
    with pytest.raises(ValueError):
        hs.tractrix_end([0, 0], [np.nan, 0], [0, 1])
    with pytest.raises(hs.InvalidInputError):
        hs.tractrix_end([0, 0], [1, 0, 0], [0, 1])


@pytest.mark.parametrize("samples", [1, 3, 30, 3000])
def test_exact_follow_matches_the_analytic_tractrix_at_any_step(samples):
    chain = hs.Chain.from_points([[0, 0], [0, 1]], follow="exact_tractrix")
    path = np.column_stack([np.linspace(0, 3, samples + 1)[1:], np.zeros(samples)])
    result = hs.simulate(EMPTY2, chain, path)
    expected = np.array([analytic_tractrix(s) for s in path[:, 0]])
    assert np.abs(result.positions[1:, 1] - expected).max() < 1e-9


def test_projection_is_the_default_and_visibly_first_order():
    chain = hs.Chain.from_points([[0, 0], [0, 1]])
    assert chain.follow == "projection"
    path = np.column_stack([np.arange(1, 31) * 0.1, np.zeros(30)])
    result = hs.simulate(EMPTY2, chain, path)
    assert np.abs(result.positions[-1, 1] - analytic_tractrix(3.0)).max() > 1e-3


def test_follow_is_kept_by_copies_and_pickles_and_checked():
    chain = hs.Chain.straight([0, 0, 0], [0, 0, -1], 2.0, 4, follow="exact_tractrix")
    for again in (chain.copy(), copy.deepcopy(chain), pickle.loads(pickle.dumps(chain))):
        assert again.follow == "exact_tractrix"
    with pytest.raises(hs.InvalidInputError, match="follow"):
        hs.Chain.straight([0, 0], [-1, 0], 1.0, 2, follow="tractrix")  # type: ignore[arg-type]


# ---------------------------------------------------------------------------------------
# Joint angles


def random_chain(rng, dim, links):
    steps = rng.normal(size=(links, dim))
    steps *= rng.uniform(0.05, 2.0, (links, 1)) / np.linalg.norm(steps, axis=1, keepdims=True)
    return np.vstack([rng.uniform(-5, 5, dim), rng.uniform(-5, 5, dim) + np.cumsum(steps, 0)])


def rodrigues(axis, angle):
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k


def quaternion_matrix(q):
    w, x, y, z = q
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def forward_2d(head, base, lengths, angles):
    headings = base + np.cumsum(angles)
    steps = lengths[:, None] * np.column_stack([np.cos(headings), np.sin(headings)])
    return np.vstack([head, head + np.cumsum(steps, 0)])


def forward_3d(head, base_matrix, lengths, angles):
    frame = base_matrix
    joints = [np.asarray(head, dtype=float)]
    for length, (bend, plane) in zip(lengths, angles):
        frame = frame @ rodrigues(np.array([0.0, -np.sin(plane), np.cos(plane)]), bend)
        joints.append(joints[-1] + length * frame[:, 0])
    return np.array(joints)


def test_joint_angles_2d_round_trip_and_independent_kinematics():
    rng = np.random.default_rng(11)
    for _ in range(50):
        points = random_chain(rng, 2, int(rng.integers(1, 40)))
        base = float(rng.uniform(-np.pi, np.pi))
        ja = hs.JointAngles.from_positions(points, base=base)
        assert ja.angles.shape == (len(points) - 1,)
        assert np.all(ja.angles > -np.pi) and np.all(ja.angles <= np.pi)
        assert np.abs(ja.positions() - points).max() < 1e-12
        reference = forward_2d(points[0], base, ja.lengths, ja.angles)
        assert np.abs(reference - points).max() < 1e-12
        back = hs.JointAngles.from_chain(ja.to_chain(), base=base)
        assert np.abs(back.angles - ja.angles).max() < 1e-12


def test_joint_angles_3d_round_trip_and_independent_kinematics():
    rng = np.random.default_rng(12)
    for _ in range(50):
        points = random_chain(rng, 3, int(rng.integers(1, 40)))
        q = rng.normal(size=4)
        q /= np.linalg.norm(q)
        ja = hs.JointAngles.from_positions(points, base=q)
        assert ja.angles.shape == (len(points) - 1, 2)
        assert np.all((ja.angles[:, 0] >= 0) & (ja.angles[:, 0] <= np.pi))
        assert np.abs(ja.positions() - points).max() < 1e-12
        reference = forward_3d(points[0], quaternion_matrix(q), ja.lengths, ja.angles)
        assert np.abs(reference - points).max() < 1e-12
        frames = ja.frames()
        directions = np.diff(points, axis=0)
        directions /= np.linalg.norm(directions, axis=1, keepdims=True)
        assert np.abs(frames[:, :, 0] - directions).max() < 1e-12
        angles = rng.uniform([0.01, -3.1], [3.13, 3.1], (len(points) - 1, 2))
        made = hs.JointAngles(points[0], ja.lengths, angles, base=q)
        back = hs.JointAngles.from_positions(made.positions(), base=q)
        assert np.abs(back.angles - angles).max() < 1e-12


def test_joint_angles_pickle_and_reject_bad_input():
    ja = hs.JointAngles([0, 0, 0], [1.0, 2.0], [[0.5, 0.1], [0.2, -0.3]])
    again = pickle.loads(pickle.dumps(ja))
    assert np.abs(again.positions() - ja.positions()).max() < 1e-15
    assert np.array_equal(ja.base, [1.0, 0.0, 0.0, 0.0])
    with pytest.raises(hs.InvalidInputError):
        hs.JointAngles.from_positions([[0, 0], [0, 0]])
    with pytest.raises(hs.InvalidInputError):
        hs.JointAngles([0, 0], [1.0, 1.0], [0.0])
    with pytest.raises(ValueError):
        hs.JointAngles([0, 0, 0], [1.0], [[0.0]])
    with pytest.raises(hs.InvalidInputError, match="base"):
        hs.JointAngles.from_positions([[0, 0], [1, 0]], base=[1, 0, 0, 0])


# ---------------------------------------------------------------------------------------
# Fixed base


def check_body(arm):
    positions = arm.positions
    assert np.array_equal(positions[-1], arm.base)
    assert np.abs(np.linalg.norm(np.diff(positions, axis=0), axis=1) - arm.lengths).max() < 1e-12


def test_fixed_base_reaches_reachable_targets_and_reports_far_ones():
    rng = np.random.default_rng(21)
    arm = hs.FixedBaseChain(hs.Chain.straight([0, 4], [0, -1], 4.0, 8))
    for _ in range(30):
        radius = 4.0 * np.sqrt(rng.uniform(0.05, 0.9))
        angle = rng.uniform(-np.pi, np.pi)
        target = radius * np.array([np.cos(angle), np.sin(angle)])
        report = arm.reach(EMPTY2, target)
        assert report.reached and report.status == "reached"
        assert np.linalg.norm(arm.positions[0] - target) <= 1e-9
        check_body(arm)
    far = arm.reach(EMPTY2, [6.0, 0.0])
    assert far.status == "out_of_reach" and not far.reached
    assert abs(far.head_error - 2.0) < 1e-6
    check_body(arm)
    assert arm.steps_taken == 31


def test_two_link_arm_matches_analytic_inverse_kinematics():
    l1, l2 = 1.3, 0.9
    chain = hs.Chain.from_points([[0, l1 + l2], [0, l2], [0, 0]])
    arm = hs.FixedBaseChain(chain, tolerance=1e-11, max_passes=100000)
    rng = np.random.default_rng(22)
    for _ in range(20):
        d = rng.uniform(l1 - l2 + 0.05, l1 + l2 - 0.05)
        angle = rng.uniform(-np.pi, np.pi)
        u = np.array([np.cos(angle), np.sin(angle)])
        n = np.array([-u[1], u[0]])
        assert arm.reach(EMPTY2, d * u).reached
        along = (d * d + l2 * l2 - l1 * l1) / (2 * d)
        across = np.sqrt(l2 * l2 - along * along)
        elbow = arm.positions[1]
        error = min(np.linalg.norm(elbow - (along * u + s * across * n)) for s in (1, -1))
        assert error < 1e-9


def test_fixed_base_joints_stay_outside_an_obstacle_after_every_pass():
    block = hs.Superellipse([1.5, 1.5], [0.5, 0.8], 0.4, angle=0.3)
    scene = hs.Scene([block])
    arm = hs.FixedBaseChain(hs.Chain.straight([0, 5], [0, -1], 5.0, 10))
    closest = np.inf
    # (2.6, 0.5): the passes stall against the block (a local minimum), which is reported.
    for target, reachable in (([2.5, 2.5], True), ([2.2, 2.2], True), ([2.6, 0.5], False),
                              ([-1.0, 3.0], True)):
        for _ in range(200):
            arm.reach_pass(scene, target)
            gauges = block.gauge(arm.positions)
            assert gauges.min() >= 1 - 1e-9
            closest = min(closest, gauges.min())
            check_body(arm)
        report = arm.reach(scene, target)
        assert report.reached == reachable
        assert (report.head_error <= 1e-9) == reachable
        assert report.status == ("reached" if reachable else "not_converged")
    # The block was in the way: some joint touched it.
    assert closest < 1 + 1e-6


def test_fixed_base_3d_reach_path_and_pickle():
    arm = hs.FixedBaseChain(hs.Chain.straight([0, 0, 3], [0, 0, -1], 3.0, 6))
    targets = np.array([[1.0, 0.5, 2.0], [0.5, -1.0, 1.5], [3.0, 3.0, 0.0]])
    positions, reports = arm.reach_path(EMPTY3, targets)
    assert positions.shape == (3, 7, 3)
    assert [r.status for r in reports] == ["reached", "reached", "out_of_reach"]
    assert np.linalg.norm(positions[0, 0] - targets[0]) <= 1e-9
    again = pickle.loads(pickle.dumps(arm))
    assert again.positions.tobytes() == arm.positions.tobytes()
    assert again.steps_taken == arm.steps_taken == 3
    assert (again.tolerance, again.max_passes) == (arm.tolerance, arm.max_passes)
    assert pickle.loads(pickle.dumps(reports[2])) == reports[2]
    free = arm.to_chain()
    assert free.links == 6 and np.array_equal(free.positions, arm.positions)


def test_fixed_base_bad_targets_raise_and_leave_the_arm_alone():
    scene = hs.Scene([hs.Superellipse([1.5, 1.5], [0.5, 0.5], 1.0)])
    arm = hs.FixedBaseChain(hs.Chain.straight([0, 2], [0, -1], 2.0, 4))
    before = arm.positions
    with pytest.raises(hs.HeadInsideObstacleError) as info:
        arm.reach(scene, [1.5, 1.5])
    assert info.value.step == 1 and info.value.obstacle == 0
    with pytest.raises(ValueError):
        arm.reach(scene, [np.inf, 0.0])
    with pytest.raises(hs.InvalidInputError, match="scene"):
        arm.reach(EMPTY3, [0.0, 1.0, 0.0])
    with pytest.raises(hs.InvalidInputError, match="tolerance"):
        hs.FixedBaseChain(hs.Chain.straight([0, 2], [0, -1], 2.0, 4), tolerance=0.0)
    assert np.array_equal(arm.positions, before)
    with pytest.raises(hs.InvalidInputError):
        hs.ReachReport("done", 0.0, 1)  # type: ignore[arg-type]
