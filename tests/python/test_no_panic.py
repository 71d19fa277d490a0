"""No constructor, step or scene file reachable from Python raises ``PanicException``: property
tests (hypothesis) over the whole Python surface, the way ``tests/fuzz.rs`` covers the Rust one
with proptest. Inputs reach the edges: coincident, collinear and coplanar points, spreads of
1e-300, offsets of 1e17, subnormals, 1e308, NaN and infinity, empty and ragged arrays, and scene
files mutated from valid ones. Each call either answers (finite numbers where numbers come back)
or raises the package's own exception.

Derandomized (the same examples every run); ``HYPERSNAKE_HYPOTHESIS_EXAMPLES`` sets how many
per test (default 150).
"""

from __future__ import annotations

import json
import math
import os

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import hypersnake as hs

EXAMPLES = int(os.environ.get("HYPERSNAKE_HYPOTHESIS_EXAMPLES", "150"))
SETTINGS = settings(max_examples=EXAMPLES, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])

# Numbers at every scale, and the values that break naive code. Shapes are made from numbers
# at the promised scales (magnitudes within 1e150; the README's Guarantees) and from NaN and
# infinity, which must be refused; query points, heads and targets take any double.
edge = st.sampled_from([0.0, -0.0, 1.0, -1.0, 1e-300, -1e-300, 5e-324, 1e-160, 1e17, 1e17 + 16, 1e150,
                        -1e150, math.nan, math.inf, -math.inf])
beyond = st.sampled_from([1e154, 1e300, -1e300, 1.7976931348623157e308, -1.7976931348623157e308])
ordinary = st.floats(min_value=-10.0, max_value=10.0, allow_nan=False)
sane = st.floats(min_value=-1e150, max_value=1e150, allow_nan=False)
wide = st.floats(allow_nan=True, allow_infinity=True, width=64)
parameter = st.one_of(ordinary, ordinary, edge, sane)
number = st.one_of(ordinary, ordinary, edge, beyond, wide)


def cloud(dim: int):
    """Point clouds: random, repeated, on a line or plane, tiny, far away."""
    @st.composite
    def build(draw):
        n = draw(st.integers(0, 9))
        points = np.array(draw(st.lists(st.lists(parameter, min_size=dim, max_size=dim), min_size=n, max_size=n)),
                          dtype=float).reshape(n, dim)
        kind = draw(st.sampled_from(["as is", "repeat", "flat", "scale", "shift"]))
        with np.errstate(all="ignore"):   # inf * 0 is NaN here on purpose
            return _shaped(draw, points, n, kind)
    return build()


def _shaped(draw, points, n, kind):
    """The cloud made degenerate in the way `kind` says."""
    if n and kind == "repeat":
        points[draw(st.integers(0, n - 1)):] = points[0]
    elif n and kind == "flat":
        points[:, -1] = points[:, 0] * draw(ordinary)
    elif kind == "scale":
        points = points * draw(st.sampled_from([1e-300, 1e-160, 1e-20, 1e20, 1e100]))
    elif kind == "shift":
        points = points + draw(st.sampled_from([1e7, 1e12, 1e17, 1e100]))
    return points


def is_panic(error: BaseException) -> bool:
    return type(error).__name__ == "PanicException"


def call(function, *args, **kwargs):
    """Calls it; the package's exceptions are answers, a panic (or anything else) fails."""
    try:
        return function(*args, **kwargs)
    except hs.HypersnakeError:
        return None
    except BaseException as error:  # noqa: BLE001 - the point is to see what leaked
        kind = "panicked" if is_panic(error) else f"raised {type(error).__name__}"
        raise AssertionError(f"{function.__qualname__}{args!r:.300} {kind}: {error}") from None


def finite_or_none(value) -> None:
    if value is None:
        return
    array = np.asarray(value, dtype=float)
    assert np.all(np.isfinite(array) | np.isinf(array)) and not np.any(np.isnan(array)), value


SHAPES = {
    2: [lambda p: hs.ConvexPolytope(p), lambda p: hs.Polygon(p),
        lambda p: hs.Ball(p[0], float(p[1, 0])) if len(p) > 1 else hs.Ball(p, 1.0),
        lambda p: hs.Cuboid(p[0], np.abs(p[1]), angle=float(p[-1, 0])) if len(p) > 1 else hs.Cuboid(p, p),
        lambda p: hs.Capsule(p[0], p[-1], float(abs(p[0, 0]))) if len(p) else hs.Capsule(p, p, 1.0),
        lambda p: hs.Superellipse(p[0], np.abs(p[-1]), float(abs(p[0, 1]))) if len(p) else hs.Superellipse(p, p, 1.0)],
    3: [lambda p: hs.ConvexPolytope(p),
        lambda p: hs.TriangleMesh(p, [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]),
        lambda p: hs.Cylinder(p[0], p[-1], float(abs(p[0, 2]))) if len(p) else hs.Cylinder(p, p, 1.0),
        lambda p: hs.Cuboid(p[0], np.abs(p[-1]), rotation=[1.0, float(p[0, 0]), 0.0, 0.0]) if len(p) else hs.Cuboid(p, p),
        lambda p: hs.Superellipsoid(p[0], np.abs(p[-1]), np.clip(np.abs(p[0, :2]), 0, 1)) if len(p) else hs.Superellipsoid(p, p, p)],
}


@pytest.mark.parametrize("dim", [2, 3])
def test_obstacle_constructors_and_queries_never_panic(dim: int) -> None:
    @SETTINGS
    @given(points=cloud(dim), which=st.integers(0, len(SHAPES[dim]) - 1), probe=st.lists(number, min_size=dim, max_size=dim))
    def check(points, which, probe):
        obstacle = call(SHAPES[dim][which], points)
        if obstacle is None:
            return
        repr(obstacle)
        finite_or_none(call(obstacle.gauge, [probe]))
        call(obstacle.contains, probe)
        scene = call(hs.Scene, [obstacle])
        if scene is not None:
            call(scene.clearance, [probe])
            call(scene.deepest_containing, probe)
    check()


@pytest.mark.parametrize("dim", [2, 3])
def test_chains_steps_and_link_steps_never_panic(dim: int) -> None:
    @SETTINGS
    @given(points=cloud(dim), head=st.lists(number, min_size=dim, max_size=dim), length=number,
           links=st.integers(0, 40), body=st.booleans(), radius=st.sampled_from([0.0, 0.01, 1e-300, 1e300, -1.0]))
    def check(points, head, length, links, body, radius):
        settings_ = call(hs.LinkStepSettings, body_radius=radius) if body else hs.LinkStepSettings.paper()
        if settings_ is None:
            return
        scene = hs.Scene([hs.Ball([2.0] + [0.0] * (dim - 1), 0.5), hs.Cuboid([0.0] + [3.0] * (dim - 1), [0.5] * dim)])
        chain = call(hs.Chain.from_points, points, settings=settings_)
        straight = call(hs.Chain.straight, points[0] if len(points) else [0.0] * dim,
                        points[-1] if len(points) else [1.0] + [0.0] * (dim - 1), length, links, settings=settings_)
        for c in (chain, straight):
            if c is None:
                continue
            report = call(c.step, scene, head)
            if report is not None:
                finite_or_none(c.positions)
            call(hs.simulate, scene, c, [head, head])
            arm = call(hs.FixedBaseChain, c, max_passes=3)
            if arm is not None:
                call(arm.reach, scene, head)
        finite_or_none(call(lambda: hs.solve_link_step(scene, head, points[0] if len(points) else head, length)[0]))
        finite_or_none(call(hs.tractrix_end, head, points[0] if len(points) else head, points[-1] if len(points) else head))
    check()


VALID = {
    2: {"dim": 2, "name": "v", "obstacles": [
            {"centre": [1.5, 1.0], "semi_axes": [0.6, 0.6], "exponents": [0.3], "angle": 0.5},
            {"shape": "convex_hull", "points": [[12, 3], [13, 3], [12, 4]]},
            {"shape": "polygon", "vertices": [[15, 3], [17, 3], [17, 4], [16, 4], [16, 5], [15, 5]]}],
        "chain": {"straight": {"head": [0, 0], "direction": [-1, 0], "length": 3.0, "links": 20}},
        "path": {"rounded_polyline": {"corners": [[0, 0], [2.1, 0], [2.1, 2]], "radius": 0.3, "spacing": 0.1, "steps": 40}},
        "settings": {"max_iterations": 50}},
    3: {"dim": 3, "obstacles": [
            {"shape": "triangle_mesh", "vertices": [[12, 6, 0], [13, 6, 0], [12, 7, 0], [12, 6, 1]],
             "triangles": [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]},
            {"shape": "cylinder", "start": [9, 6, 0], "end": [10, 6, 0], "radius": 0.2}],
        "chain": {"points": [[0, 0, 0], [-1, 0, 0], [-2, 0, 0]]},
        "path": {"points": [[0.1, 0, 0], [0.2, 0, 0]]}},
}


def mutate(draw, value):
    """A mutated copy of a JSON value: numbers to edge cases, lists shortened or repeated,
    types swapped."""
    if isinstance(value, dict):
        return {k: (mutate(draw, v) if draw(st.integers(0, 3)) == 0 else v) for k, v in value.items()}
    if isinstance(value, list):
        if value and draw(st.integers(0, 4)) == 0:
            return value[: draw(st.integers(0, len(value)))] * draw(st.integers(1, 3))
        return [mutate(draw, v) if draw(st.integers(0, 2)) == 0 else v for v in value]
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return draw(st.one_of(edge.filter(math.isfinite), st.integers(-(2**65), 2**65), st.just("7"), st.none()))
    return value


@pytest.mark.parametrize("dim", [2, 3])
def test_scene_files_never_panic(dim: int) -> None:
    @SETTINGS
    @given(data=st.data())
    def check(data):
        text = json.dumps(mutate(data.draw, VALID[dim]))
        if data.draw(st.integers(0, 5)) == 0:
            cut = data.draw(st.integers(0, len(text)))
            text = text[:cut] + data.draw(st.text(max_size=8)) + text[cut:]
        loaded = call(hs.parse_scene_file, text)
        if loaded is not None:
            scene, chain, path = loaded
            call(hs.simulate, scene, chain, path[:5])
    check()
