"""The bad-input battery: wrong shapes, dtypes (object, bool, complex, strings), NaN and
infinity, empty paths, zero links, huge (1e300) and tiny (1e-300) values, exponents of 0,
1.0001 and NaN, negative radii and lengths. Each raises ``InvalidInputError`` (a
``HypersnakeError`` and a ``ValueError``) whose message names the argument; none crashes or
hangs the interpreter (the whole battery also runs in a child process under a timeout); and
integer, float32, non-contiguous, transposed, Fortran-ordered, reversed, read-only and
big-endian arrays that are otherwise valid are accepted, with results identical to those of
the plain float64 array.

(``test_errors.py`` covers each exception class and its attributes; this file is the sweep over
every array argument.)"""

from __future__ import annotations

import subprocess
import sys
import textwrap

import numpy as np
import pytest

import hypersnake as hs


def scenes():
    s2 = hs.Scene([hs.Superellipse([1.0, 0.6], [0.4, 0.3], 0.5)])
    s3 = hs.Scene([hs.Superellipsoid([1.0, 0.6, 0.0], [0.4, 0.3, 0.3], [0.5, 1.0])])
    c2 = hs.Chain.straight([0, 0], [-1, 0], 1.0, 4)
    c3 = hs.Chain.straight([0, 0, 0], [-1, 0, 0], 1.0, 4)
    return s2, s3, c2, c3


S2, S3, C2, C3 = scenes()

# (argument named in the message, call taking the value, shape of a valid value, a valid value)
VECTORS = [
    ("centre", lambda v: hs.Superellipse(v, [1, 1], 0.5), [0.5, -0.25]),
    ("semi_axes", lambda v: hs.Superellipse([0, 0], v, 0.5), [1.0, 0.5]),
    ("centre", lambda v: hs.Superellipsoid(v, [1, 1, 1], [1, 1]), [0.5, -0.25, 1.0]),
    ("semi_axes", lambda v: hs.Superellipsoid([0, 0, 0], v, [1, 1]), [1.0, 0.5, 2.0]),
    ("exponents", lambda v: hs.Superellipsoid([0, 0, 0], [1, 1, 1], v), [0.5, 1.0]),
    ("direction", lambda v: hs.Chain.straight([0, 0], v, 1.0, 3), [-1.0, 0.5]),
    ("head", lambda v: C2.copy().step(S2, v), [0.1, 0.0]),
    ("head", lambda v: C3.copy().step(S3, v), [0.1, 0.0, 0.05]),
    ("anchor", lambda v: hs.solve_link_step(S2, v, [-1, 0], 1.0), [0.0, 0.1]),
    ("old_position", lambda v: hs.solve_link_step(S3, [0, 0, 0], v, 1.0), [1.0, 0.5, 0.0]),
    ("previous_direction",
     lambda v: hs.solve_link_step(S2, [0, 0], [0, 0], 1.0, previous_direction=v), [0.5, -1.0]),
    ("point", lambda v: S2.obstacles[0].contains(v), [1.0, 0.5]),
    ("point", lambda v: S3.deepest_containing(v), [1.0, 0.5, 0.0]),
]

# (argument, call, a valid value); the valid value has at least two rows.
MATRICES = [
    ("points", lambda v: hs.Chain.from_points(v), [[0.0, 0.0], [-1.0, 0.0], [-1.0, -1.0]]),
    ("points", lambda v: hs.Chain.from_points(v), [[0.0, 0.0, 0.0], [-1.0, 0.0, 0.5]]),
    ("path", lambda v: hs.simulate(S2, C2, v), [[0.1, 0.0], [0.2, 0.05], [0.3, 0.1]]),
    ("path", lambda v: hs.simulate(S3, C3, v), [[0.1, 0.0, 0.0], [0.2, 0.05, 0.0], [0.3, 0.1, 0.1]]),
    ("jobs[0].path", lambda v: hs.simulate_batch([(S2, C2, v)]), [[0.1, 0.0], [0.2, 0.05]]),
    ("corners", lambda v: hs.rounded_polyline(v, 0.3, 0.1, 20), [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]),
    ("points", lambda v: S2.clearance(v), [[0.0, 0.0], [1.0, 0.6], [3.0, 1.0]]),
    ("points", lambda v: S3.obstacles[0].gauge(v), [[0.0, 0.0, 0.0], [1.0, 0.6, 0.1]]),
]

BAD_DTYPES = [
    ("object", lambda a: np.array(a, dtype=object)),
    ("bool", lambda a: np.ones_like(np.asarray(a), dtype=bool)),
    ("complex", lambda a: np.asarray(a, dtype=complex)),
    ("str", lambda a: np.asarray(a).astype(str)),
]


def wrong_vector_shapes(valid):
    n = len(valid)
    return [np.float64(1.0), np.zeros(1), np.zeros(n + 2), np.zeros((n, 1)), np.zeros((1, n)), np.zeros(0)]


def wrong_matrix_shapes(valid):
    a = np.asarray(valid, dtype=float)
    return [a[0], a[:, :, None], np.zeros((len(a), 5)), np.zeros((len(a), 1)), a.ravel()]


def raises_naming(call, value, name):
    with pytest.raises(hs.InvalidInputError) as info:
        call(value)
    assert isinstance(info.value, hs.HypersnakeError) and isinstance(info.value, ValueError)
    assert name in str(info.value), f"{str(info.value)!r} does not name {name!r}"
    return info.value


def ids(table):
    return [f"{name}-{k}" for k, (name, *_rest) in enumerate(table)]


@pytest.mark.parametrize("name, call, valid", VECTORS, ids=ids(VECTORS))
def test_vectors_reject_wrong_shapes_dtypes_and_non_finite_values(name, call, valid):
    call(valid)  # the valid value itself is accepted
    for bad in wrong_vector_shapes(valid):
        raises_naming(call, bad, name)
    for _, make in BAD_DTYPES:
        raises_naming(call, make(valid), name)
    raises_naming(call, [*valid[:-1], "x"], name)
    for special in (np.nan, np.inf, -np.inf):
        bad = np.array(valid, dtype=float)
        bad[1] = special
        error = raises_naming(call, bad, name)
        assert f"{name}[1]" in str(error)


@pytest.mark.parametrize("name, call, valid", VECTORS, ids=ids(VECTORS))
def test_plain_lists_and_tuples_read_as_their_arrays_would(name, call, valid):
    # Small lists and tuples of Python numbers skip numpy; whatever they hold, they must be
    # accepted or refused exactly as np.asarray of them is, with the same answers.
    def via_numpy(value):
        array = np.asarray(value)
        if array.dtype.kind not in "iuf":
            return "refused"
        return call(array.astype(float))

    as_ints = [int(round(x)) for x in valid]
    cases = [
        list(valid), tuple(valid), as_ints, tuple(as_ints),
        [np.float64(x) for x in valid],             # float subclasses
        [np.float32(x) for x in valid],             # numpy scalars that are not floats
        [True, *valid[1:]],                         # a bool among floats: numpy makes floats
        [True] * len(valid),                        # bools only: numpy's dtype is bool
        [2**70, *valid[1:]],                        # an int beyond 64 bits among floats
        [2**70, *as_ints[1:]],                      # ... among ints: numpy's dtype is object
        [*valid[:-1], None],
    ]
    for value in cases:
        try:
            expected = via_numpy(value)
        except hs.InvalidInputError:
            expected = "refused"
        if expected == "refused":
            raises_naming(call, value, name)
        else:
            assert same_result(call(value), expected), f"{value!r} read differently"
    for special in (np.nan, np.inf, -np.inf):
        bad = list(valid)
        bad[1] = special
        assert f"{name}[1]" in str(raises_naming(call, bad, name))
    raises_naming(call, [*valid, 1.0], name)
    raises_naming(call, list(valid[:-1]), name)


@pytest.mark.parametrize("name, call, valid", MATRICES, ids=ids(MATRICES))
def test_matrices_reject_wrong_shapes_dtypes_and_non_finite_values(name, call, valid):
    call(valid)
    for bad in wrong_matrix_shapes(valid):
        raises_naming(call, bad, name)
    for _, make in BAD_DTYPES:
        raises_naming(call, make(valid), name)
    for special in (np.nan, np.inf, -np.inf):
        bad = np.array(valid, dtype=float)
        bad[1, 0] = special
        error = raises_naming(call, bad, name)
        assert f"{name}[1, 0]" in str(error)


def same_result(a, b):
    """Results compared bit for bit: arrays by bytes, trajectories and reports field by field."""
    if isinstance(a, tuple):
        return all(same_result(x, y) for x, y in zip(a, b))
    if isinstance(a, list):
        return len(a) == len(b) and all(same_result(x, y) for x, y in zip(a, b))
    if isinstance(a, hs.Trajectory):
        return all(getattr(a, f).tobytes() == getattr(b, f).tobytes()
                   for f in ("positions", "links_in_contact", "min_clearance", "iterations", "link_contacts"))
    if isinstance(a, hs.Chain):
        return a.positions.tobytes() == b.positions.tobytes() and a.lengths.tobytes() == b.lengths.tobytes()
    if isinstance(a, np.ndarray):
        return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()
    return a == b


def views(valid, integer):
    """The same values as other layouts and dtypes: (label, array, the float64 values it holds)."""
    base = np.asarray(valid, dtype=float)
    out = []
    if integer:
        ints = np.round(base * 4).astype(np.int64)  # nearby values that integers hold exactly
        out += [("int64", ints, ints.astype(float)), ("int32", ints.astype(np.int32), ints.astype(float)),
                ("list of ints", ints.tolist(), ints.astype(float))]
    f32 = base.astype(np.float32)
    out.append(("float32", f32, f32.astype(float)))
    padded = np.zeros(base.shape[:-1] + (2 * base.shape[-1],))
    padded[..., ::2] = base
    out.append(("strided", padded[..., ::2], base))
    if base.ndim == 2:
        out.append(("transposed", np.ascontiguousarray(base.T).T, base))
        out.append(("fortran", np.asfortranarray(base), base))
        out.append(("row-strided", np.repeat(base, 2, axis=0)[::2], base))
        out.append(("reversed twice", base[::-1][::-1], base))
    out.append(("reversed view", base[..., ::-1].copy()[..., ::-1], base))
    readonly = base.copy()
    readonly.setflags(write=False)
    out.append(("read-only", readonly, base))
    out.append(("big-endian", base.astype(">f8"), base))
    out.append(("tuple", tuple(map(tuple, base)) if base.ndim == 2 else tuple(base), base))
    return out


@pytest.mark.parametrize("name, call, valid", VECTORS + MATRICES, ids=ids(VECTORS + MATRICES))
@pytest.mark.parametrize("integer", [False, True])
def test_other_layouts_and_real_dtypes_are_accepted_with_identical_results(name, call, valid, integer):
    for label, value, as_float in views(valid, integer):
        try:
            expected = call(np.ascontiguousarray(as_float))
        except hs.InvalidInputError:
            continue  # the rounded values are themselves invalid: nothing to compare
        got = call(value)
        assert same_result(got, expected), f"{label} gave a different result"


def test_integer_and_non_contiguous_inputs_give_the_float_answer():
    # One full simulation from integer and strided inputs throughout.
    scene = hs.Scene([hs.Superellipse(np.array([3, 1]), np.array([1, 1]), 1.0)])
    chain = hs.Chain.from_points(np.array([[0, 0], [-1, 0], [-2, 0]]))
    path = np.repeat(np.array([[k, 0] for k in range(1, 6)]), 2, axis=0)[::2]
    reference = hs.simulate(hs.Scene([hs.Superellipse([3.0, 1.0], [1.0, 1.0], 1.0)]),
                            hs.Chain.from_points([[0.0, 0.0], [-1.0, 0.0], [-2.0, 0.0]]),
                            np.array([[float(k), 0.0] for k in range(1, 6)]))
    assert same_result(hs.simulate(scene, chain, path), reference)
    assert same_result(hs.simulate(scene, chain, path.T.copy().T), reference)


@pytest.mark.parametrize("value", [0.0, 1.0001, np.nan, -0.5, np.inf, 2.0])
def test_exponents_out_of_range(value):
    raises_naming(lambda v: hs.Superellipse([0, 0], [1, 1], v), value, "exponent")
    raises_naming(lambda v: hs.Superellipsoid([0, 0, 0], [1, 1, 1], [v, 1.0]), value, "exponents")
    raises_naming(lambda v: hs.Superellipsoid([0, 0, 0], [1, 1, 1], [1.0, v]), value, "exponents")


@pytest.mark.parametrize("value", [-1.0, -1e-300, 0.0, np.nan, np.inf])
def test_negative_zero_and_non_finite_radii_and_lengths(value):
    raises_naming(lambda v: hs.Superellipse([0, 0], [1, v], 0.5), value, "semi_axes")
    raises_naming(lambda v: hs.Superellipsoid([0, 0, 0], [v, 1, 1], [1, 1]), value, "semi_axes")
    raises_naming(lambda v: hs.Chain.straight([0, 0], [-1, 0], v, 3), value, "length")
    raises_naming(lambda v: hs.solve_link_step(S2, [0, 0], [-1, 0], v), value, "length")
    raises_naming(lambda v: hs.rounded_polyline([[0, 0], [1, 0], [1, 1]], 0.3, v, 10), value, "spacing")
    if value != 0.0:  # a zero radius is valid: sharp corners
        raises_naming(lambda v: hs.rounded_polyline([[0, 0], [1, 0], [1, 1]], v, 0.1, 10), value, "radius")


def test_empty_paths_and_zero_links():
    for path in ([], np.zeros((0, 2)), [[]]):
        with pytest.raises(hs.InvalidInputError, match="path"):
            hs.simulate(S2, C2, path)
    with pytest.raises(hs.InvalidInputError, match="path"):
        hs.simulate_batch([(S2, C2, np.zeros((0, 2)))])
    with pytest.raises(hs.InvalidInputError, match="head"):
        C2.copy().step(S2, [])
    for links in (0, -1, 2.5, "3", None):
        with pytest.raises(hs.InvalidInputError, match="links"):
            hs.Chain.straight([0, 0], [-1, 0], 1.0, links)
    for points in ([], np.zeros((0, 2)), [[0.0, 0.0]], [[1.0, 1.0], [1.0, 1.0]]):
        with pytest.raises(hs.InvalidInputError, match="points|length"):
            hs.Chain.from_points(points)
    with pytest.raises(hs.InvalidInputError, match="corners"):
        hs.rounded_polyline(np.zeros((0, 2)), 0.3, 0.1, 10)
    # An empty query is not an error: no points, no answers.
    assert S2.clearance(np.zeros((0, 2))).shape == (0,)


def finite_or_named(call, name):
    """Huge and tiny values: either an InvalidInputError naming the argument, or an answer with
    no NaN or infinity in it."""
    try:
        result = call()
    except hs.InvalidInputError as error:
        assert name in str(error), f"{str(error)!r} does not name {name!r}"
        return None
    values = result if isinstance(result, tuple) else (result,)
    for value in values:
        if isinstance(value, np.ndarray):
            assert np.isfinite(value).all(), f"{name}: non-finite answer {value}"
        elif isinstance(value, hs.Chain):
            assert np.isfinite(value.positions).all() and np.isfinite(value.lengths).all()
    return result


@pytest.mark.parametrize("big", [1e300, -1e300, 1e-300, -1e-300])
def test_huge_and_tiny_values(big):
    finite_or_named(lambda: hs.Superellipse([big, 0], [1, 1], 0.5).gauge([[0, 0], [big, 1]]), "centre")
    obstacle = finite_or_named(lambda: hs.Superellipse([0, 0], [abs(big), abs(big)], 0.5), "semi_axes")
    if obstacle is not None:
        gauge = obstacle.gauge([[1.0, 1.0], [0.0, 0.0], [abs(big), 0.0]])
        assert not np.isnan(gauge).any(), gauge
    finite_or_named(lambda: hs.Superellipse([0, 0], [1, 1], abs(big)), "exponent")
    finite_or_named(lambda: hs.Superellipsoid([0, 0, big], [1, 1, 1], [1, 1]).gauge([[0, 0, 0]]), "centre")
    finite_or_named(lambda: hs.Chain.straight([big, 0], [-1, 0], 1.0, 3), "length")
    finite_or_named(lambda: hs.Chain.straight([0, 0], [big, 0], 1.0, 3), "direction")
    finite_or_named(lambda: hs.Chain.straight([0, 0], [-1, 0], abs(big), 3), "length")
    finite_or_named(lambda: hs.Chain.from_points([[0, 0], [big, 0]]), "length")
    finite_or_named(lambda: hs.solve_link_step(S2, [0, 0], [-1, 0], abs(big)), "length")
    finite_or_named(lambda: hs.solve_link_step(S2, [0, 0], [big, 0], 1.0), "old_position")
    finite_or_named(lambda: hs.rounded_polyline([[0, 0], [1, 0], [1, 1]], 0.3, abs(big), 10), "spacing")
    finite_or_named(lambda: hs.LinkStepSettings(angle_tolerance=abs(big)), "angle_tolerance")
    finite_or_named(lambda: hs.LinkStepSettings(contact_tolerance=abs(big)), "contact_tolerance")
    # Huge values in the middle of a simulation's obstacles stay finite too.
    scene = finite_or_named(lambda: hs.Scene([hs.Superellipse([abs(big) + 5, 0], [1, 1], 0.5)]), "centre")
    if scene is not None:
        result = hs.simulate(scene, C2, [[0.1, 0.0], [0.2, 0.0]])
        assert np.isfinite(result.positions).all()


def test_settings_out_of_range():
    for field, value in [("angle_tolerance", 0.0), ("angle_tolerance", np.nan), ("angle_tolerance", 1.0),
                         ("contact_tolerance", -1.0), ("contact_tolerance", np.inf),
                         ("max_iterations", 0)]:
        with pytest.raises(hs.InvalidInputError, match=field):
            hs.LinkStepSettings(**{field: value})


def test_rotations_reject_bad_matrices_and_quaternions():
    for rotation in ([0, 0, 0, 0], [np.nan, 0, 0, 0], np.full((3, 3), np.inf), np.eye(3) * 2,
                     np.zeros((2, 2)), np.eye(3).astype(bool), np.array([1, 0, 0, 0], dtype=object)):
        raises_naming(lambda v: hs.Superellipsoid([0, 0, 0], [1, 1, 1], [1, 1], rotation=v), rotation,
                      "rotation")
    # Integer and transposed (still orthonormal) rotations are accepted.
    turn = np.array([[0, -1, 0], [1, 0, 0], [0, 0, 1]])
    a = hs.Superellipsoid([0, 0, 0], [1, 2, 3], [1, 1], rotation=turn)
    b = hs.Superellipsoid([0, 0, 0], [1, 2, 3], [1, 1], rotation=np.asfortranarray(turn.astype(float)))
    assert a == b
    assert np.allclose(a.rotation_matrix, turn)
    # A joint-angle chain's base is named as such (not "rotation").
    for base in (0.5, [0, 0, 0, 0], np.eye(2)):
        raises_naming(lambda v: hs.JointAngles([0, 0, 0], [1.0], [[0.1, 0.2]], base=v), base, "base")


def test_integer_arguments_out_of_range_or_of_the_wrong_type_are_named():
    # pyo3's own conversion raised OverflowError / TypeError without the argument's name.
    chain = hs.Chain.straight([0, 0], [-1, 0], 2.0, 4)
    calls = {
        "max_iterations": lambda v: hs.LinkStepSettings(max_iterations=v),
        "steps": lambda v: hs.rounded_polyline([[0, 0], [1, 0]], 0.1, 0.1, steps=v),
        "max_passes": lambda v: hs.FixedBaseChain(chain, max_passes=v),
        "max_substeps": lambda v: chain.with_max_substeps(v),
        "dim": lambda v: hs.Scene([], dim=v),
        "links": lambda v: hs.Chain.straight([0, 0], [-1, 0], 2.0, v),
        "passes": lambda v: hs.ReachReport("reached", 0.0, v),
        "iterations": lambda v: hs.StepReport(iterations=v),
        "substeps": lambda v: hs.StepReport(substeps=v),
    }
    for name, call in calls.items():
        for value in (-1, 2**70, "3", 2.0, True, np.bool_(True), None if name != "dim" else [2]):
            raises_naming(call, value, name)
    # Large but valid: a path's step count is only an upper bound.
    assert len(hs.rounded_polyline([[0, 0], [1, 0]], 0.1, 0.1, steps=2**64 - 1)) > 1
    # numpy integers are integers.
    assert hs.LinkStepSettings(max_iterations=np.int64(7)).max_iterations == 7
    assert hs.Scene([], dim=np.uint8(3)).dim == 3
    assert hs.Scene([hs.Ball([0, 0], 1.0)], dim=None).dim == 2


def test_trajectories_from_arrays_keep_their_values_or_refuse_them():
    good = dict(positions=np.zeros((2, 2, 2)), lengths=[1.0], links_in_contact=[0], min_clearance=[0.0],
                iterations=[1], fallbacks=[0], link_contacts=[[0]])
    assert hs.Trajectory(**good).steps == 1
    assert hs.Trajectory(**{**good, "min_clearance": [np.inf]}).min_clearance[0] == np.inf
    # Counts that the integer arrays cannot hold (were cast: -1 to 4294967295, 1.5 to 1), and
    # positions, lengths or clearances that are not numbers.
    for field, value in (("links_in_contact", [-1]), ("iterations", [1.5]), ("fallbacks", [2**40]),
                         ("link_contacts", [[300]]), ("positions", np.full((2, 2, 2), np.nan)),
                         ("lengths", [np.inf]), ("lengths", [-1.0]), ("lengths", [0.0]),
                         ("min_clearance", [np.nan])):
        with pytest.raises(hs.InvalidInputError, match=field):
            hs.Trajectory(**{**good, field: value})
    # A trajectory owns read-only copies of its arrays: neither writing into it nor into the
    # array it was made from changes it.
    positions = np.array([[[0.0, 0], [1, 0]], [[0, 0], [0, 1]]])
    trajectory = hs.Trajectory(**{**good, "positions": positions})
    assert trajectory.max_link_length_error() == 0.0
    with pytest.raises(ValueError, match="read-only"):
        trajectory.positions[1, 1, 0] = np.nan
    positions[1, 1, 0] = np.nan
    assert trajectory.max_link_length_error() == 0.0


BATTERY = textwrap.dedent(
    """
    import numpy as np, hypersnake as hs
    import test_bad_input as battery
    count = 0
    for name, call, valid in battery.VECTORS:
        for bad in battery.wrong_vector_shapes(valid) + [m(valid) for _, m in battery.BAD_DTYPES]:
            try:
                call(bad)
            except hs.HypersnakeError:
                count += 1
    for name, call, valid in battery.MATRICES:
        for bad in battery.wrong_matrix_shapes(valid) + [m(valid) for _, m in battery.BAD_DTYPES]:
            try:
                call(bad)
            except hs.HypersnakeError:
                count += 1
    for big in (1e300, -1e300, 1e-300, 5e-324, np.nan, np.inf):
        for call in (lambda: hs.Chain.straight([big, 0], [-1, 0], 1.0, 3),
                     lambda: hs.solve_link_step(battery.S2, [0, 0], [-1, 0], abs(big)),
                     lambda: hs.Superellipse([0, 0], [1, 1], big),
                     lambda: hs.rounded_polyline([[0, 0], [1, 0]], abs(big), 0.1, 10)):
            try:
                call()
            except hs.HypersnakeError:
                pass
            count += 1
    print(count)
    """
)


def test_the_battery_neither_crashes_nor_hangs_a_fresh_interpreter():
    """A crash (abort, segfault) would kill pytest itself; a child process shows it as an exit
    status instead, and the timeout catches a hang."""
    here = str(__import__("pathlib").Path(__file__).resolve().parent)
    done = subprocess.run([sys.executable, "-c", BATTERY], cwd=here, capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0, done.stderr
    expected = sum(len(wrong_vector_shapes(v)) + len(BAD_DTYPES) for _, _, v in VECTORS)
    expected += sum(len(wrong_matrix_shapes(v)) + len(BAD_DTYPES) for _, _, v in MATRICES) + 24
    assert int(done.stdout.split()[-1]) == expected, done.stdout
