"""The hostile-input suite: what a careless or malicious caller can hand the package (wrong
types, hostile ``__float__``/``__index__``/``__array__``, weird numpy dtypes and strides, huge
and degenerate shapes, huge allocations, scene files and pickles made by hand, threads, the
command line). Every probe runs in a fresh interpreter under a timeout and a memory cap, so
that a crash, an abort, a hang or a runaway allocation is a failed probe and not a dead test
run; the probes run in parallel, one interpreter each.

Each probe is a snippet of Python with ``np`` and ``hs`` imported, and the outcome expected:
``ok`` (it returns; its own asserts hold), or the exception class it must raise (found in the
exception's MRO, so ``"MemoryError"`` matches a ``TooLargeError``) and words its message must
contain. No probe may raise ``PanicException`` or die of a signal. Ctrl-C, which needs a
signal sent from outside at the right moment, is in ``test_interrupts.py``.
"""

from __future__ import annotations

import json
import os
import resource
import subprocess
import sys
import textwrap
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import Dict, List, Optional

import pytest

GIB = 1 << 30


@dataclass
class Probe:
    name: str
    code: str
    raises: Optional[str] = None  # None: must return normally
    contains: List[str] = field(default_factory=list)
    timeout: float = 60.0
    memory: int = 2 * GIB  # address-space cap of the interpreter
    alone: bool = False  # True: never batched with others (allocations, threads, signals)


SETUP = """
E2 = hs.Scene([], dim=2)
E3 = hs.Scene([], dim=3)
C2 = hs.Chain.straight([0, 0], [-1, 0], 1.0, 4)
C3 = hs.Chain.straight([0, 0, 0], [-1, 0, 0], 1.0, 4)
PATH2 = [[0.1 * k, 0.0] for k in range(1, 6)]
class Hostile:
    # A number whose conversions raise what the test asks for.
    def __init__(self, error): self.error = error
    def __float__(self): raise self.error
    def __index__(self): raise self.error
    def __repr__(self): return "Hostile()"
def scene_text(obstacles="[]", extra=""):
    return ('{"dim": 2, "obstacles": ' + obstacles + ', "chain": {"straight": {"head": [0, 0], "direction": [-1, 0], '
            '"length": 1, "links": 4}}, "path": {"points": [[0.1, 0], [0.2, 0]]}' + extra + '}')
"""


def P(name, code, raises=None, contains=(), **kw) -> Probe:
    return Probe(name, textwrap.dedent(code), raises, list(contains), **kw)


SCENE_HEAD = '{"dim": 2, "chain": {"straight": {"head": [0, 0], "direction": [-1, 0], "length": 1, "links": 4}}, "path": {"points": [[0.1, 0], [0.2, 0]]}'

PROBES: List[Probe] = [
    # -- wrong Python types where a number, a flag, a string or an object belongs
    P("length_str", "hs.Chain.straight([0, 0], [-1, 0], '1', 4)", "InvalidInputError", ["length"]),
    P("length_none", "hs.Chain.straight([0, 0], [-1, 0], None, 4)", "InvalidInputError", ["length"]),
    P("length_bool", "hs.Chain.straight([0, 0], [-1, 0], True, 4)", "InvalidInputError", ["length"]),
    P("length_complex", "hs.Chain.straight([0, 0], [-1, 0], 1j, 4)", "InvalidInputError", ["length"]),
    P("length_huge_int", "hs.Chain.straight([0, 0], [-1, 0], 10**400, 4)", "InvalidInputError", ["length"]),
    P("length_numbers_accepted", """
        from fractions import Fraction
        from decimal import Decimal
        for value in (np.float32(1.0), np.float64(1.0), np.array(1.0), Fraction(1, 1), Decimal("1"), 1, np.int8(1)):
            assert hs.Chain.straight([0, 0], [-1, 0], value, 4).lengths.tolist() == [0.25] * 4, value
    """),
    P("ball_radius_str", "hs.Ball([0, 0], 'a')", "InvalidInputError", ["radius"]),
    P("superellipse_exponent_none", "hs.Superellipse([0, 0], [1, 1], None)", "InvalidInputError", ["exponent"]),
    P("superellipse_angle_str", "hs.Superellipse([0, 0], [1, 1], 0.5, angle='x')", "InvalidInputError", ["angle"]),
    P("cuboid_angle_list", "hs.Cuboid([0, 0], [1, 1], angle=[1])", "InvalidInputError", ["angle"]),
    P("capsule_radius_none", "hs.Capsule([0, 0], [1, 0], None)", "InvalidInputError", ["radius"]),
    P("cylinder_radius_str", "hs.Cylinder([0, 0, 0], [1, 0, 0], 'r')", "InvalidInputError", ["radius"]),
    P("settings_body_radius_str", "hs.LinkStepSettings(body_radius='0.1')", "InvalidInputError", ["body_radius"]),
    P("settings_fallback_str", "hs.LinkStepSettings(fallback='yes')", "InvalidInputError", ["fallback"]),
    P("settings_clearance_int", "hs.LinkStepSettings(clearance=3)", "InvalidInputError", ["clearance"]),
    P("settings_tolerance_none", "hs.LinkStepSettings(angle_tolerance=None)", "InvalidInputError", ["angle_tolerance"]),
    P("follow_none", "hs.Chain.straight([0, 0], [-1, 0], 1.0, 4, follow=None)", "InvalidInputError", ["follow"]),
    P("polyline_spacing_none", "hs.rounded_polyline([[0, 0], [1, 0]], 0.1, None, 5)", "InvalidInputError", ["spacing"]),
    P("simulate_scene_str", "hs.simulate('scene', C2, PATH2)", "InvalidInputError", ["scene"]),
    P("simulate_chain_list", "hs.simulate(E2, [1, 2], PATH2)", "InvalidInputError", ["chain"]),
    P("simulate_settings_int", "hs.simulate(E2, C2, PATH2, settings=1)", "InvalidInputError", ["settings"]),
    P("step_scene_none", "C2.step(None, [0.1, 0])", "InvalidInputError", ["scene"]),
    P("arm_chain_int", "hs.FixedBaseChain(3)", "InvalidInputError", ["chain"]),
    P("arm_tolerance_str", "hs.FixedBaseChain(C2, tolerance='tight')", "InvalidInputError", ["tolerance"]),
    P("step_report_clearance_str", "hs.StepReport(min_clearance='a')", "InvalidInputError", ["min_clearance"]),
    P("reach_report_status_int", "hs.ReachReport(1, 0.0, 1)", "InvalidInputError", ["status"]),
    P("batch_flag_str", "hs.simulate_batch([], return_exceptions='no')", "InvalidInputError", ["return_exceptions"]),
    P("max_bend_str", "C2.with_max_bend('a')", "InvalidInputError", ["max_bend"]),
    P("max_bend_item_str", "C2.with_max_bend([0.1, 'x', 0.2])", "InvalidInputError", ["max_bend[1]"]),
    P("parse_scene_none", "hs.parse_scene_file(None)", "InvalidInputError", ["text"]),
    P("load_scene_none", "hs.load_scene_file(None)", "InvalidInputError", ["path"]),
    P("link_step_length_str", "hs.solve_link_step(E2, [0, 0], [1, 0], 'l')", "InvalidInputError", ["length"]),
    # -- hostile conversions: an interrupt or MemoryError passes through, other failures are named
    P("float_raises_keyboardinterrupt", "hs.Chain.straight([0, 0], [-1, 0], Hostile(KeyboardInterrupt()), 4)", "KeyboardInterrupt"),
    P("float_raises_memoryerror", "hs.Ball([0, 0], Hostile(MemoryError()))", "MemoryError"),
    P("float_raises_systemexit", "hs.Ball([0, 0], Hostile(SystemExit(3)))", "SystemExit"),
    P("float_raises_runtimeerror", "hs.Ball([0, 0], Hostile(RuntimeError('boom')))", "InvalidInputError", ["radius"]),
    P("index_raises_keyboardinterrupt", "hs.Chain.straight([0, 0], [-1, 0], 1.0, Hostile(KeyboardInterrupt()))", "KeyboardInterrupt"),
    P("index_raises_memoryerror", "hs.rounded_polyline([[0, 0], [1, 0]], 0.1, 0.1, Hostile(MemoryError()))", "MemoryError"),
    P("index_huge", """
        class Big:
            def __index__(self): return 10**30
        hs.Chain.straight([0, 0], [-1, 0], 1.0, Big())
    """, "InvalidInputError", ["links"]),
    P("repr_raises_keyboardinterrupt", """
        class Bad:
            def __index__(self): raise TypeError("no")
            def __repr__(self): raise KeyboardInterrupt
        hs.Chain.straight([0, 0], [-1, 0], 1.0, Bad())
    """, "KeyboardInterrupt"),
    P("path_getitem_keyboardinterrupt", """
        class Boom:
            def __len__(self): return 2
            def __getitem__(self, i): raise KeyboardInterrupt
        hs.simulate(E2, C2, Boom())
    """, "KeyboardInterrupt"),
    P("path_array_memoryerror", """
        class Boom:
            def __array__(self, *args, **kwargs): raise MemoryError
        hs.simulate(E2, C2, Boom())
    """, "MemoryError"),
    P("path_len_runtimeerror", """
        class Boom:
            def __len__(self): raise RuntimeError("lying length")
            def __getitem__(self, i): return [0.1, 0.0]
        hs.simulate(E2, C2, Boom())
    """, "InvalidInputError", ["path"]),
    P("points_array_keyboardinterrupt", """
        class Boom:
            def __array__(self, *args, **kwargs): raise KeyboardInterrupt
        hs.ConvexPolytope(Boom())
    """, "KeyboardInterrupt"),
    P("triangles_keyboardinterrupt", """
        class Boom:
            def __array__(self, *args, **kwargs): raise KeyboardInterrupt
        hs.TriangleMesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], Boom())
    """, "KeyboardInterrupt"),
    P("obstacles_generator_keyboardinterrupt", """
        def obstacles():
            yield hs.Ball([0, 0], 1.0)
            raise KeyboardInterrupt
        hs.Scene(obstacles())
    """, "KeyboardInterrupt"),
    P("obstacles_iter_keyboardinterrupt", """
        class Boom:
            def __iter__(self): raise KeyboardInterrupt
        hs.Scene(Boom())
    """, "KeyboardInterrupt"),
    P("jobs_generator_keyboardinterrupt", """
        def jobs():
            yield (E2, C2, PATH2)
            raise KeyboardInterrupt
        hs.simulate_batch(jobs())
    """, "KeyboardInterrupt"),
    P("jobs_generator_valueerror_is_the_callers", """
        def jobs():
            yield (E2, C2, PATH2)
            raise ZeroDivisionError("the caller's own")
        hs.simulate_batch(jobs())
    """, "ZeroDivisionError"),
    P("max_bend_keyboardinterrupt", "C2.with_max_bend([0.1, Hostile(KeyboardInterrupt())])", "KeyboardInterrupt"),
    # -- numpy dtypes, layouts and shapes
    P("path_dtypes_accepted", """
        path = np.array(PATH2)
        want = hs.simulate(E2, C2, path).positions
        for variant in (path.astype(np.float16).astype(np.longdouble), np.broadcast_to(path[:1], (5, 2)),
                        path[::-1].copy()[::-1], np.asfortranarray(path), path.astype('>f8')):
            got = hs.simulate(E2, C2, variant).positions
            assert got.shape == want.shape
        zero_strides = hs.simulate(E2, C2, np.broadcast_to(np.array([0.1, 0.0]), (5, 2)))
        assert zero_strides.steps == 5
    """),
    P("path_datetime", "hs.simulate(E2, C2, np.array(PATH2).astype('datetime64[s]'))", "InvalidInputError", ["path"]),
    P("path_timedelta", "hs.simulate(E2, C2, np.array(PATH2).astype('timedelta64[s]'))", "InvalidInputError", ["path"]),
    P("path_structured", "hs.simulate(E2, C2, np.zeros(5, dtype=[('x', 'f8'), ('y', 'f8')]))", "InvalidInputError", ["path"]),
    P("path_bytes", "hs.simulate(E2, C2, np.array([[b'1', b'2']]))", "InvalidInputError", ["path"]),
    P("path_ragged", "hs.simulate(E2, C2, [[0.1, 0], [0.2]])", "InvalidInputError", ["path"]),
    P("path_deeply_nested", """
        nested = [0.1, 0.0]
        for _ in range(100_000):
            nested = [nested]
        hs.simulate(E2, C2, nested)
    """, "InvalidInputError", ["path"]),
    P("path_empty", "hs.simulate(E2, C2, np.zeros((0, 2)))", "InvalidInputError", ["path"]),
    P("path_huge_ints", "hs.simulate(E2, C2, [[10**30, 0]])", "InvalidInputError", ["path"]),
    P("path_int_beyond_float", "hs.simulate(E2, C2, [[10**400, 0]])", "InvalidInputError", ["path"]),
    P("head_subnormal_and_huge", """
        for head in ([5e-324, 0.0], [1e-300, -1e-300], [1e300, 0.0], [-1.7e308, 1e308]):
            try:
                C2.copy().step(E2, head)
            except hs.HypersnakeError:
                pass
    """),
    # -- degenerate convex polytopes (parry's hull panicked on them) and other shapes
    P("polytope_coincident", "hs.ConvexPolytope([[0, 0], [0, 0], [0, 0]])", "InvalidInputError", ["points"]),
    P("polytope_tiny_spread", "hs.ConvexPolytope([[0, 0], [1e-300, 0], [0, 1e-300]])", "InvalidInputError", ["points"]),
    P("polytope_far_offset", "hs.ConvexPolytope([[1e17, 1e17], [1e17 + 1, 1e17], [1e17, 1e17 + 1]])", "InvalidInputError", ["points"]),
    P("polytope_collinear", "hs.ConvexPolytope([[0, 0], [1, 1], [2, 2], [3, 3]])", "InvalidInputError", ["points"]),
    P("polytope_nearly_collinear", "hs.ConvexPolytope([[0, 0], [1, 1e-17], [2, 0], [3, -1e-17]])", "InvalidInputError", ["points"]),
    P("polytope_3d_coplanar", "hs.ConvexPolytope([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]])", "InvalidInputError", ["points"]),
    P("polytope_3d_coincident", "hs.ConvexPolytope([[1, 2, 3]] * 5)", "InvalidInputError", ["points"]),
    P("polytope_3d_far_offset", "hs.ConvexPolytope(np.eye(4, 3) + 1e17)", "InvalidInputError", ["points"]),
    P("polytope_3d_tiny_spread", "hs.ConvexPolytope(np.eye(4, 3) * 1e-300)", "InvalidInputError", ["points"]),
    P("polytope_duplicates_fine", """
        square = [[0, 0], [1, 0], [1, 1], [0, 1]]
        assert hs.ConvexPolytope(square * 50 + [[0.5, 0.5]] * 10).contains([0.5, 0.5])
    """),
    P("polytope_at_1e7_fine", """
        triangle = np.array([[0, 0], [1, 0], [0, 1]]) + 1e7
        assert hs.ConvexPolytope(triangle).contains(triangle.mean(axis=0))
    """),
    P("polytope_random_degenerate_no_panic", """
        rng = np.random.default_rng(5)
        for trial in range(3000):
            n = int(rng.integers(3, 9))
            base = rng.normal(size=(n, 2)) * 10.0 ** rng.integers(-200, 200)
            kind = trial % 4
            if kind == 0:
                base[:, 1] = base[:, 0] * rng.normal()   # on a line
            elif kind == 1:
                base[rng.integers(0, n, n)] = base[0]     # repeated
            elif kind == 2:
                base += 10.0 ** rng.integers(0, 25)      # far from the origin
            try:
                hs.ConvexPolytope(base)
            except hs.InvalidInputError:
                pass
    """),
    P("polygon_self_intersecting", "hs.Polygon([[0, 0], [1, 1], [1, 0], [0, 1]])", "InvalidInputError", ["vertices"]),
    P("polygon_coincident", "hs.Polygon([[0, 0], [0, 0], [0, 0]])", "InvalidInputError"),
    P("polygon_far_offset", "hs.Polygon(np.array([[0, 0], [1, 0], [0, 1]]) + 1e17)", "InvalidInputError"),
    P("mesh_index_out_of_range", "hs.TriangleMesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], [[0, 1, 9], [0, 1, 3], [0, 3, 2], [1, 2, 3]])", "InvalidInputError", ["triangles"]),
    P("mesh_negative_index", "hs.TriangleMesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], [[0, 1, -1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])", "InvalidInputError", ["triangles"]),
    P("mesh_degenerate", "hs.TriangleMesh([[0, 0, 0]] * 4, [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])", "InvalidInputError"),
    P("polygon_repr_summarised", """
        t = np.linspace(0, 2 * np.pi, 100_000, endpoint=False)
        polygon = hs.Polygon(np.c_[np.cos(t), np.sin(t)])
        text = repr(polygon)
        assert len(text) < 400 and "100000" in text, text
        polytope = hs.ConvexPolytope(np.c_[np.cos(t[::10]), np.sin(t[::10])])
        assert len(repr(polytope)) < 400
    """),
    # -- allocations too large: a typed error that names the size, never an abort
    P("trajectory_too_large", """
        chain = hs.Chain.straight([0, 0], [-1, 0], 1e5, 10**7)
        path = np.c_[np.arange(1, 10_001) * 0.1, np.zeros(10_000)]
        try:
            hs.simulate(hs.Scene([], dim=2), chain, path)
        except hs.TooLargeError as error:
            assert isinstance(error, MemoryError) and error.partial.steps == 0
            assert "path" in str(error) and "bytes" in str(error), str(error)
            raise
    """, "TooLargeError", ["bytes"], memory=4 * GIB),
    P("trajectory_too_large_under_a_tight_cap", """
        chain = hs.Chain.straight([0, 0], [-1, 0], 10.0, 100_000)
        path = np.c_[np.arange(1, 5_001) * 1e-3, np.zeros(5_000)]
        hs.simulate(hs.Scene([], dim=2), chain, path)   # 8 GB of positions under a 1.5 GiB cap
    """, "TooLargeError", ["8.5"], memory=3 * GIB // 2),
    P("batch_too_large", """
        chain = hs.Chain.straight([0, 0], [-1, 0], 1e5, 10**7)
        path = np.c_[np.arange(1, 1_001) * 0.1, np.zeros(1_000)]
        results = hs.simulate_batch([(E2, C2, PATH2), (E2, chain, path)], return_exceptions=True)
        assert results[0].steps == 5
        assert isinstance(results[1], hs.TooLargeError) and results[1].job == 1
    """, memory=4 * GIB),
    P("polyline_too_many_points", "hs.rounded_polyline([[0, 0], [1e9, 0]], 0.1, 1e-2, 10**11)", "InvalidInputError", ["steps"]),
    P("polyline_large_under_a_cap", "hs.rounded_polyline([[0, 0], [1e7, 0]], 0.1, 0.1, 10**8)", "MemoryError", memory=GIB),
    # -- far offsets and numbers at the edge
    P("straight_at_offset_1e7", """
        chain = hs.Chain.straight([1e7, 1e7], [-1, 0], 0.6, 4)
        result = hs.simulate(hs.Scene([], dim=2), chain, [[1e7 + 0.01 * k, 1e7] for k in range(1, 20)])
        assert result.max_link_length_error() < 1e-6
        hs.Chain.straight([1e7, 1e7, -1e7], [0, 0, 1], 0.15, 10)
    """),
    P("direction_tiny_and_huge", """
        for direction in ([1e-160, 0], [5e-324, 0], [1e200, 1e200], [-1.7e308, 1.7e308]):
            chain = hs.Chain.straight([0, 0], direction, 1.0, 4)
            assert np.allclose(np.linalg.norm(np.diff(chain.positions, axis=0), axis=1), 0.25), direction
    """),
    P("direction_zero", "hs.Chain.straight([0, 0], [0, 0], 1.0, 4)", "InvalidInputError", ["direction"]),
    P("far_reach_names_the_target", """
        arm = hs.FixedBaseChain(hs.Chain.straight([0, 0], [-1, 0], 1.0, 4))
        try:
            arm.reach(E2, [1e200, 0])
        except hs.InvalidInputError as error:
            assert "target" in str(error) and "previous_direction" not in str(error) and "old_position" not in str(error)
            raise
    """, "InvalidInputError", ["target"]),
    P("far_head_names_the_head", """
        try:
            C2.copy().step(E2, [1e200, 0])
        except hs.InvalidInputError as error:
            assert "previous_direction" not in str(error) and "old_position" not in str(error), str(error)
            raise
    """, "InvalidInputError", ["head"]),
    # -- numbering: a run's step k moves the head to path[k - 1]
    P("numbering_of_a_failing_run", """
        scene = hs.Scene([hs.Ball([3.0, 0.0], 0.5)])
        path = [[0.05 * k, 0.0] for k in range(1, 200)]
        chain = C2.copy()
        chain.step(E2, [0.0, 0.0])         # a chain that has stepped before: the run counts from 1
        try:
            hs.simulate(scene, chain, path)
        except hs.HeadInsideObstacleError as error:
            index = next(k for k, p in enumerate(path) if scene.deepest_containing(p))
            assert error.step == index + 1 == error.partial.steps + 1, (error.step, index)
            assert f"path[{index}]" in str(error) and f"step {index + 1}" in str(error), str(error)
            raise
    """, "HeadInsideObstacleError", ["path["]),
    # -- a head that jumps across a thin wall between two clear samples
    P("head_jumps_a_thin_wall", """
        wall = hs.Superellipse([0.5, 0.0], [0.02, 2.0], 0.2)
        try:
            hs.simulate(hs.Scene([wall]), hs.Chain.straight([0, 0], [-1, 0], 1.0, 10), [[0.3, 0], [0.7, 0], [0.8, 0]])
        except hs.HeadInsideObstacleError as error:
            assert (error.step, error.obstacle, error.partial.steps) == (2, 0, 1)
            assert "passes through obstacle 0" in str(error) and "0.4" in str(error).replace("3.9999999999999997e-1", "0.4")
            raise
    """, "HeadInsideObstacleError", ["step 2", "path[1]"]),
    # -- results are read-only, and a trajectory made from arrays owns copies of them
    P("trajectory_read_only", """
        result = hs.simulate(E2, C2, PATH2)
        for name in ("positions", "lengths", "links_in_contact", "min_clearance", "iterations", "fallbacks", "link_contacts"):
            assert not getattr(result, name).flags.writeable, name
        try:
            result.positions[0, 0, 0] = 99.0
        except ValueError:
            pass
        else:
            raise AssertionError("positions were writable")
        positions = result.positions.copy()
        again = hs.Trajectory(positions, result.lengths, result.links_in_contact, result.min_clearance,
                              result.iterations, result.fallbacks, result.link_contacts)
        positions[0, 0, 0] = 99.0
        assert again.positions[0, 0, 0] == 0.0 and not again.positions.flags.writeable
    """),
    # -- scene files
    P("scene_file_type_error_has_the_path", """
        obstacles = '[{"shape": "ball", "centre": [5, 5], "radius": 1}, {"shape": "ball", "centre": [9, 9], "radius": 1}, {"centre": [0, 3], "semi_axes": "wide", "exponents": [1]}]'
        hs.parse_scene_file(scene_text(obstacles))
    """, "InvalidInputError", ["obstacles[2].semi_axes", "line 1"]),
    P("scene_file_unknown_field_path", """hs.parse_scene_file(scene_text(extra=', "settings": {"max_iteration": 3}'))""", "InvalidInputError", ["settings", "max_iteration"]),
    P("scene_file_degenerate_hull", """
        hs.parse_scene_file(scene_text('[{"shape": "convex_hull", "points": [[1e17, 1e17], [1e17, 1e17], [1e17, 1e17]]}]'))
    """, "InvalidInputError", ["obstacles[0]", "points"]),
    P("scene_file_deep_nesting", "hs.parse_scene_file('[' * 100_000 + ']' * 100_000)", "InvalidInputError", ["scene file"]),
    P("scene_file_number_out_of_range", "hs.parse_scene_file(scene_text().replace('[0.1, 0]', '[1e400, 0]'))", "InvalidInputError", ["scene file"]),
    P("scene_file_duplicate_key", """hs.parse_scene_file(scene_text().replace('"dim": 2', '"dim": 2, "dim": 3'))""", "InvalidInputError", ["dim"]),
    P("scene_file_negative_links", """hs.parse_scene_file(scene_text().replace('"links": 4', '"links": -4'))""", "InvalidInputError", ["chain.straight.links"]),
    P("scene_file_triangle_index_huge", """
        head = '{"dim": 3, "obstacles": [{"shape": "triangle_mesh", "vertices": [[0, 0, 5], [1, 0, 5], [0, 1, 5], [0, 0, 6]], "triangles": [[0, 2, 4294967296], [0, 1, 3], [0, 3, 2], [1, 2, 3]]}], '
        hs.parse_scene_file(head + '"chain": {"points": [[0, 0, 0], [-1, 0, 0]]}, "path": {"points": [[0.1, 0, 0]]}}')
    """, "InvalidInputError", ["obstacles[0].triangles"]),
    P("scene_file_dev_zero_is_capped", "hs.load_scene_file('/dev/zero')", "InvalidInputError", ["larger than"], memory=GIB, timeout=60),
    P("scene_file_binary", """
        import tempfile
        with tempfile.NamedTemporaryFile(suffix='.json', delete=False) as handle:
            handle.write(b'{"dim": 2, \\xff\\xfe}')
        hs.load_scene_file(handle.name)
    """, "InvalidInputError", ["UTF-8"]),
    P("scene_file_directory", "hs.load_scene_file('/')", "InvalidInputError", ["cannot read"]),
    P("scene_file_too_large_trajectory", """
        text = ('{"dim": 2, "chain": {"straight": {"head": [0, 0], "direction": [-1, 0], "length": 100000, "links": 10000000}},'
                ' "path": {"rounded_polyline": {"corners": [[0, 0], [2000, 0]], "radius": 0, "spacing": 0.1, "steps": 10000}}}')
        scene, chain, path = hs.parse_scene_file(text)
        hs.simulate(scene, chain, path)
    """, "TooLargeError", ["path"], memory=4 * GIB),
    # -- results kept, files written and read back, mesh files, progress and callbacks
    P("trajectory_load_none", "hs.Trajectory.load(None)", "InvalidInputError", ["trajectory file"]),
    P("trajectory_load_not_a_zip", """
        import tempfile
        with tempfile.NamedTemporaryFile(suffix='.npz', delete=False) as handle:
            handle.write(b'PK\\x03\\x04 not really a zip archive')
        hs.Trajectory.load(handle.name)
    """, "InvalidInputError", ["trajectory file"]),
    P("trajectory_load_one_array", """
        import io
        buffer = io.BytesIO()
        np.save(buffer, np.zeros(3))
        buffer.seek(0)
        hs.Trajectory.load(buffer)
    """, "InvalidInputError", ["not a hypersnake trajectory"]),
    P("trajectory_load_object_array_is_no_pickle", """
        import io
        buffer = io.BytesIO()
        np.savez(buffer, format=np.array('hypersnake.trajectory/1'), positions=np.array([object()], dtype=object),
                 lengths=[1.0], links_in_contact=[0], min_clearance=[0.0], iterations=[0], fallbacks=[0], link_contacts=[[0]])
        buffer.seek(0)
        hs.Trajectory.load(buffer)
    """, "InvalidInputError", ["trajectory file"]),
    P("trajectory_load_inconsistent_arrays", """
        import io
        result = hs.simulate(E2, C2, PATH2)
        arrays = {name: getattr(result, name) for name in ('positions', 'links_in_contact', 'min_clearance', 'iterations', 'fallbacks', 'link_contacts')}
        buffer = io.BytesIO()
        np.savez(buffer, format=np.array('hypersnake.trajectory/1'), lengths=[1.0, -1.0], **arrays)
        buffer.seek(0)
        hs.Trajectory.load(buffer)
    """, "InvalidInputError", ["lengths"]),
    P("trajectory_load_attrs_not_json", """
        import io
        result = hs.simulate(E2, C2, PATH2)
        arrays = {name: getattr(result, name) for name in ('positions', 'lengths', 'links_in_contact', 'min_clearance', 'iterations', 'fallbacks', 'link_contacts')}
        buffer = io.BytesIO()
        np.savez(buffer, format=np.array('hypersnake.trajectory/1'), attrs=np.array('{not json'), **arrays)
        buffer.seek(0)
        hs.Trajectory.load(buffer, attrs=True)
    """, "InvalidInputError", ["attrs"]),
    P("trajectory_save_attrs_not_json", """
        import io
        hs.simulate(E2, C2, PATH2).save(io.BytesIO(), attrs={"a": object()})
    """, "InvalidInputError", ["attrs"]),
    P("to_json_chain_none", "E2.to_json(None, PATH2)", "InvalidInputError", ["chain"]),
    P("to_json_name_int", "E2.to_json(C2, PATH2, name=3)", "InvalidInputError", ["name"]),
    P("to_json_path_of_the_other_dimension", "E2.to_json(C2, [[0.1, 0.0, 0.0]])", "InvalidInputError", ["path"]),
    P("save_scene_file_scene_str", """
        import os, tempfile
        target = os.path.join(tempfile.mkdtemp(), 'never.json')
        try:
            hs.save_scene_file(target, 'scene', C2, PATH2)
        finally:
            assert not os.path.exists(target)
    """, "InvalidInputError", ["scene"]),
    P("save_scene_file_path_none", "hs.save_scene_file(None, E2, C2, PATH2)", "InvalidInputError", ["path"]),
    P("boundary_resolution_str", "hs.Ball([0, 0], 1.0).boundary('fine')", "InvalidInputError", ["resolution"]),
    P("boundary_resolution_negative", "hs.Ball([0, 0], 1.0).boundary(-1)", "InvalidInputError", ["resolution"]),
    P("segment_queries_mismatched", "E2.segment_distance([[0, 0], [1, 1]], [[1, 0]])", "InvalidInputError", ["ends"]),
    P("mesh_from_file_none", "hs.TriangleMesh.from_file(None)", "InvalidInputError", ["path"]),
    P("scene_file_mesh_file_is_a_device", """
        hs.parse_scene_file('{"dim": 3, "obstacles": [{"shape": "triangle_mesh", "file": "/dev/zero"}], '
                            '"chain": {"points": [[0, 0, 0], [-1, 0, 0]]}, "path": {"points": [[0.1, 0, 0]]}}')
    """, "InvalidInputError", ["obstacles[0].file", "regular file"]),
    P("scene_file_deep_nesting_naming_a_file", """hs.parse_scene_file('[' * 100_000 + '"file"' + ']' * 100_000)""", "InvalidInputError", ["scene file"]),
    P("scene_file_duplicate_key_beside_a_mesh_file", """
        hs.parse_scene_file('{"dim": 3, "dim": 2, "obstacles": [{"shape": "triangle_mesh", "file": "x.stl"}], '
                            '"chain": {"points": [[0, 0, 0], [-1, 0, 0]]}, "path": {"points": [[0.1, 0, 0]]}}')
    """, "InvalidInputError", ["dim"]),
    P("simulate_callback_not_callable", "hs.simulate(E2, C2, PATH2, callback=3)", "InvalidInputError", ["callback"]),
    P("simulate_progress_wrong_type", "hs.simulate(E2, C2, PATH2, progress='yes')", "InvalidInputError", ["progress"]),
    P("simulate_callback_steps_the_chain_it_watches", """
        def step_the_original(step, body):
            C2.step(E2, [0.01 * step, 0.0])     # the run works on a copy: the chain is free
        assert hs.simulate(E2, C2, PATH2, callback=step_the_original).steps == 5
        assert C2.steps_taken == 5
    """),
    P("simulate_callback_raises_keyboardinterrupt", """
        def stop(step, body):
            if step == 3:
                raise KeyboardInterrupt
        try:
            hs.simulate(E2, C2, PATH2, callback=stop)
        except hs.Interrupted as error:
            assert error.partial.steps == 3 and error.step == 4, (error.partial.steps, error.step)
            assert type(error.__cause__) is KeyboardInterrupt
            raise
    """, "KeyboardInterrupt", ["step 4"]),
    P("trajectory_too_large_with_a_callback", """
        chain = hs.Chain.straight([0, 0], [-1, 0], 10.0, 100_000)
        path = np.c_[np.arange(1, 5_001) * 1e-3, np.zeros(5_000)]
        try:
            hs.simulate(hs.Scene([], dim=2), chain, path, callback=lambda step, body: None)
        except hs.TooLargeError as error:
            assert error.partial.steps == 0
            raise
    """, "TooLargeError", ["8.5"], memory=3 * GIB // 2),
    # -- pickles made by hand
    P("pickle_chain_lengths_mismatch", "hs._core._restore_chain([[0, 0], [-1, 0]], [2.0], hs.LinkStepSettings(), 0)", "InvalidInputError", ["link 0"]),
    P("pickle_chain_nan_length", "hs._core._restore_chain([[0, 0], [-1, 0]], [float('nan')], hs.LinkStepSettings(), 0)", "InvalidInputError"),
    P("pickle_chain_settings_wrong", "hs._core._restore_chain([[0, 0], [-1, 0]], [1.0], 'fast', 0)", "InvalidInputError", ["settings"]),
    P("pickle_chain_steps_negative", "hs._core._restore_chain([[0, 0], [-1, 0]], [1.0], hs.LinkStepSettings(), -1)", "InvalidInputError", ["steps"]),
    P("pickle_chain_huge_step_count", """
        chain = hs._core._restore_chain([[0, 0], [-1, 0]], [1.0], hs.LinkStepSettings(), 2**64 - 1)
        scene = hs.Scene([hs.Ball([3, 0], 0.5)])
        try:
            chain.step(scene, [3, 0])
        except hs.HeadInsideObstacleError as error:
            assert error.step == 2**64 - 1, error.step
            raise
    """, "HeadInsideObstacleError"),
    P("pickle_obstacle_bad_rotation", "hs._core._restore_obstacle([0, 0], [1, 1], [0.5], [0.0, 0.0])", "InvalidInputError", ["rotation"]),
    P("pickle_obstacle_huge_rotation", "hs._core._restore_obstacle([0, 0, 0], [1, 1, 1], [0.5, 1], [1e300, 0, 0, 0])", "InvalidInputError", ["rotation"]),
    P("pickle_shape_inconsistent", "hs._core._restore_shape('Ball', 2, {'centre': [0, 0, 0], 'radius': 1.0})", "InvalidInputError"),
    P("pickle_shape_unknown", "hs._core._restore_shape('Blob', 2, {})", "InvalidInputError"),
    P("pickle_trajectory_nan", "hs.Trajectory(np.full((2, 3, 2), np.nan), [1.0, 1.0], [0], [0.0], [0], [0], [[0, 0]])", "InvalidInputError", ["positions"]),
    P("pickle_arm_lengths_mismatch", "hs._core._restore_fixed_base([[0, 0], [-1, 0]], [3.0], hs.LinkStepSettings(), 1e-9, 10, 0)", "InvalidInputError"),
    # -- threads: one chain used from several at once
    P("one_chain_many_threads", """
        import threading
        chain = hs.Chain.straight([0, 0], [-1, 0], 50.0, 100_000)
        errors, reads = [], []
        def stepper():
            try:
                for k in range(1, 4):
                    chain.step(E2, [0.01 * k, 0.0])
            except BaseException as error:
                errors.append(error)
        def reader():
            import pickle, copy
            try:
                for _ in range(30):
                    reads.append((chain.positions.shape, chain.steps_taken, len(pickle.dumps(chain)) > 0, copy.copy(chain).links))
            except BaseException as error:
                errors.append(error)
        threads = [threading.Thread(target=stepper)] + [threading.Thread(target=reader) for _ in range(3)]
        for t in threads: t.start()
        for t in threads: t.join()
        assert not errors, errors
        assert chain.steps_taken == 3 and len(reads) == 90
    """, timeout=120, alone=True),
    P("arm_many_threads", """
        import threading
        arm = hs.FixedBaseChain(hs.Chain.straight([0, 0], [-1, 0], 50.0, 20_000), max_passes=5)
        errors = []
        def reach():
            try:
                arm.reach(E2, [-10.0, 20.0])
            except BaseException as error:
                errors.append(error)
        def read():
            try:
                for _ in range(20):
                    arm.positions, arm.steps_taken, repr(arm)
            except BaseException as error:
                errors.append(error)
        threads = [threading.Thread(target=reach), threading.Thread(target=read), threading.Thread(target=read)]
        for t in threads: t.start()
        for t in threads: t.join()
        assert not errors, errors
    """, timeout=120, alone=True),
    P("signal_handler_touching_its_own_chain", """
        import signal
        chain = hs.Chain.straight([0, 0], [-1, 0], 50.0, 2_000_000)
        def handler(signum, frame):
            chain.positions          # the chain is inside its own step in this thread
        signal.signal(signal.SIGALRM, handler)
        signal.setitimer(signal.ITIMER_REAL, 0.05)
        chain.step(E2, [0.01, 0.0])
    """, "InvalidInputError", ["same thread"], timeout=120, alone=True),
]

# -- the command line: expected failures are one line on stderr and a non-zero status
CLI = [
    # (name, arguments, stdin, expected status, words of stderr's one line)
    ("cli_frames_negative", ["run", "{scene}", "--frames", "-1"], b"", 2, ["--frames", "at least 1"]),
    ("cli_snapshots_zero", ["paper", "--snapshots", "0"], b"", 2, ["--snapshots"]),
    ("cli_frames_not_a_number", ["paper", "--frames", "many"], b"", 2, ["--frames"]),
    ("cli_missing_file", ["run", "no-such-file.json", "--out", "{out}"], b"", 1, ["no-such-file.json"]),
    ("cli_bad_scene", ["run", "-", "--out", "{out}"], b'{"dim": 2, "obstacles": [{"centre": "x"}]}', 1, ["obstacles[0].centre"]),
    ("cli_binary_scene", ["run", "-", "--out", "{out}"], b"\xff\xfe\x00garbage", 1, ["UTF-8"]),
    ("cli_impossible_motion", ["run", "-", "--out", "{out}", "--no-gif"],
     (SCENE_HEAD.replace('"dim": 2,', '"dim": 2, "obstacles": [{"shape": "ball", "centre": [0.2, 0], "radius": 0.05}],') + "}").encode(),
     1, ["step 2", "path[1]"]),
    ("cli_out_is_a_file", ["run", "{scene}", "--out", "{scene}"], b"", 1, ["hypersnake: error"]),
    ("cli_too_large", ["run", "-", "--out", "{out}", "--no-gif"],
     b'{"dim": 2, "chain": {"straight": {"head": [0, 0], "direction": [-1, 0], "length": 100000, "links": 10000000}},'
     b' "path": {"rounded_polyline": {"corners": [[0, 0], [2000, 0]], "radius": 0, "spacing": 0.1, "steps": 10000}}}', 1, ["bytes"]),
]

# (name, arguments, stdin): must succeed, reading the scene once from a pipe or /dev/stdin
CLI_OK = [
    ("cli_scene_from_dash", ["run", "-", "--out", "{out}", "--frames", "2", "--snapshots", "2"], "SCENE"),
    ("cli_scene_from_dev_stdin", ["run", "/dev/stdin", "--out", "{out}", "--no-gif"], "SCENE"),
    ("cli_frames_a_billion", ["run", "{scene}", "--out", "{out}", "--frames", "1000000000", "--snapshots", "1000000000"], ""),
]

SMALL_SCENE = (SCENE_HEAD.replace('"dim": 2,', '"dim": 2, "name": "tiny",') + "}")


def _limit(memory: int):
    def apply() -> None:
        resource.setrlimit(resource.RLIMIT_AS, (memory, memory))
    return apply


HARNESS = r"""
import json, os, sys
def report(**kw):
    sys.stdout.write("\nRESULT " + json.dumps(kw) + "\n")
    sys.stdout.flush()
import numpy as np
import hypersnake as hs
for index, code in enumerate(json.loads(os.environ["HYPERSNAKE_PROBES"])):
    try:
        exec(compile(code, "<probe>", "exec"), {"np": np, "hs": hs})
    except BaseException as error:
        report(index=index, outcome="raised", mro=[c.__name__ for c in type(error).__mro__], message=str(error)[:4000])
    else:
        report(index=index, outcome="ok")
"""

# Cheap probes (validation only: no big allocation, thread or signal) share an interpreter in
# batches of this many, which saves most of the imports; a batch whose interpreter dies or hangs
# is run again one probe an interpreter, so that the culprit is named.
BATCH = 8


def _run_probes(probes: List[Probe]) -> Dict[str, dict]:
    """Runs the probes in one fresh interpreter (under the smallest of their caps, the sum of
    their timeouts); a probe that did not report is run again alone if there were others."""
    env = dict(os.environ, HYPERSNAKE_PROBES=json.dumps([SETUP + p.code for p in probes]),
               MPLBACKEND="Agg", OPENBLAS_NUM_THREADS="1", RUST_BACKTRACE="0")
    start = time.monotonic()
    try:
        done = subprocess.run(
            [sys.executable, "-c", HARNESS], env=env, capture_output=True,
            timeout=sum(p.timeout for p in probes), preexec_fn=_limit(min(p.memory for p in probes)),
        )
        stdout, stderr, status = done.stdout.decode(errors="replace"), done.stderr.decode(errors="replace"), done.returncode
    except subprocess.TimeoutExpired as expired:
        stdout = (expired.stdout or b"").decode(errors="replace")
        stderr, status = "", "timeout"
    results: Dict[str, dict] = {}
    for line in stdout.splitlines():
        if line.startswith("RESULT "):
            result = json.loads(line[len("RESULT "):])
            result["stderr"] = stderr[-3000:] if len(probes) == 1 else ""
            results[probes[result.pop("index")].name] = result
    missing = [p for p in probes if p.name not in results]
    if missing and len(probes) > 1:
        for probe in missing:
            results.update(_run_probes([probe]))
    elif missing:
        outcome = "timeout" if status == "timeout" else "died"
        results[probes[0].name] = {"outcome": outcome, "status": status, "stderr": stderr[-3000:]}
    if status not in (0, "timeout") and len(probes) == 1:
        results[probes[0].name] = {"outcome": "died", "status": status, "stderr": stderr[-3000:]}
    for result in results.values():
        result.setdefault("seconds", time.monotonic() - start)
    return results


def _run_cli(args: List[str], stdin: bytes, tmp: str) -> subprocess.CompletedProcess:
    scene = os.path.join(tmp, "tiny.json")
    with open(scene, "w") as handle:
        handle.write(SMALL_SCENE)
    args = [a.format(scene=scene, out=os.path.join(tmp, "out")) for a in args]
    return subprocess.run(
        [sys.executable, "-m", "hypersnake", *args], input=stdin, capture_output=True, timeout=120,
        env=dict(os.environ, MPLBACKEND="Agg", OPENBLAS_NUM_THREADS="1"), preexec_fn=_limit(4 * GIB), cwd=tmp,
    )


@pytest.fixture(scope="module")
def outcomes(request, tmp_path_factory) -> Dict[str, object]:
    """Runs every selected probe (each in its own interpreter), in parallel."""
    wanted = {item.callspec.params["name"] for item in request.session.items
              if item.module is request.module and hasattr(item, "callspec") and "name" in item.callspec.params}
    tasks = {}
    with ThreadPoolExecutor(max_workers=max(2, os.cpu_count() or 2)) as pool:
        chosen = [probe for probe in PROBES if probe.name in wanted]
        alone = [[probe] for probe in chosen if probe.alone or probe.memory != 2 * GIB]
        cheap = [probe for probe in chosen if not (probe.alone or probe.memory != 2 * GIB)]
        batches = alone + [cheap[k:k + BATCH] for k in range(0, len(cheap), BATCH)]
        batch_tasks = [pool.submit(_run_probes, batch) for batch in batches]
        for name, args, stdin, *_ in CLI:
            if name in wanted:
                tasks[name] = pool.submit(_run_cli, args, stdin, str(tmp_path_factory.mktemp(name)))
        for name, args, stdin in CLI_OK:
            if name in wanted:
                data = SMALL_SCENE.encode() if stdin == "SCENE" else b""
                tasks[name] = pool.submit(_run_cli, args, data, str(tmp_path_factory.mktemp(name)))
        results: Dict[str, object] = {name: task.result() for name, task in tasks.items()}
        for task in batch_tasks:
            results.update(task.result())
        return results


@pytest.mark.parametrize("name", [probe.name for probe in PROBES])
def test_probe(name: str, outcomes) -> None:
    probe = next(p for p in PROBES if p.name == name)
    result = outcomes[name]
    assert result["outcome"] not in ("timeout", "died"), f"{name}: {result}"
    if result["outcome"] == "raised":
        assert "PanicException" not in result["mro"], f"{name} panicked: {result['message']}"
        assert probe.raises is not None, f"{name} raised {result['mro'][0]}: {result['message']}"
        assert probe.raises in result["mro"], f"{name}: expected {probe.raises}, got {result['mro']}: {result['message']}"
        for word in probe.contains:
            assert word in result["message"], f"{name}: {word!r} not in {result['message']!r}"
    else:
        assert probe.raises is None, f"{name}: expected {probe.raises}, returned normally"
    assert "panicked" not in result.get("stderr", ""), f"{name}: {result['stderr']}"


@pytest.mark.parametrize("name", [case[0] for case in CLI])
def test_cli_failure_is_one_line(name: str, outcomes) -> None:
    _, _, _, status, words = next(case for case in CLI if case[0] == name)
    done = outcomes[name]
    stderr = done.stderr.decode(errors="replace")
    assert done.returncode == status, (done.returncode, stderr)
    assert "Traceback" not in stderr and len(stderr.strip().splitlines()) == 1, stderr
    assert stderr.startswith("hypersnake: "), stderr
    for word in words:
        assert word in stderr, (word, stderr)


@pytest.mark.parametrize("name", [case[0] for case in CLI_OK])
def test_cli_reads_its_scene_once(name: str, outcomes) -> None:
    done = outcomes[name]
    stderr = done.stderr.decode(errors="replace")
    assert done.returncode == 0, stderr
    assert "== tiny:" in done.stdout.decode(), done.stdout
