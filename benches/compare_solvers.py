#!/usr/bin/env python3
"""Blocked link steps: hypersnake's solver against its clarabel fallback, scipy's SLSQP and the
bare closed-form free step, on one set of seeded random problems (a benchmark with a
correctness gate).

The problems (2D and 3D) are those of ``tests/support``: a link of length l in [0.2, 2) from
an anchor within 1 of the origin, an old position 0.3-2 l from it, 1-4 random superquadrics
(semi-axes l x [0.1, 1.5), eps in [0.1, 1], random rotation), the first containing the free
point, the others about the sphere of reach; kept when the anchor is clear and the free
point blocked. Every method solves every problem of the set in each round; the rounds are
interleaved so that drift of the machine's speed hits all alike. Methods:

- ``hypersnake (Rust-timed)``: ``hypersnake._core._time_link_steps(..., "solver")``, one
  ``LinkStepSolver`` over the set, timed in Rust around the loop alone; hypersnake runs the
  paper's joints-only rule (``LinkStepSettings.paper()``), the formulation the references
  solve;
- ``hypersnake (Python loop)``: ``hypersnake.solve_link_step`` called once per problem from a
  Python loop (``time.perf_counter`` around the loop): what a Python user pays per call;
- ``clarabel SOCP (Rust-timed)``: the solver's fallback, ``solve_link_step_socp``, started
  from the free direction (``_time_link_steps(..., "socp")``);
- ``scipy SLSQP``: ``scipy.optimize.minimize(method="SLSQP")`` on the paper's formulation,
  ``min |x - q|^2`` s.t. ``|x - a|^2 = l^2`` and ``g_j(x) >= 1`` (the superquadric gauge, in
  numpy, with analytic gradients for the objective and every constraint; ``ftol`` 1e-12),
  started from the free solution: what a Python user would write;
- ``scipy SLSQP, K starts`` (with ``--slsqp-starts K``): the same from the free solution and
  ``K - 1`` more points spread over the sphere of reach (a Fibonacci lattice in 3D, even
  spacing on the circle in 2D), the best feasible answer kept. One
  start is a local method and ends at a worse local minimum, or infeasible, on some problems;
  this is what SLSQP costs when asked for hypersnake's (global) answer;
- ``closed form (Rust-timed)``: ``a + l (q - a)/|q - a|`` (``_time_link_steps(..., "free")``),
  which ignores the obstacles: the floor;
- ``hypersnake whole body``: the default rule (every link a capsule of radius 1e-3 l) on the
  same problems, one step a call so that each step is timed in Rust on its own: the mean, the
  median step and the largest step (each step's median over the rounds). No reference solves
  this problem; its answers are checked clear of the radius by the scene's certified segment
  distance, and never nearer the old position than the joints-only answer.

Printed: the median over rounds of the time per link step of each, the ratios to hypersnake
(Rust-timed), and, for each reference (clarabel, SLSQP), how its answers compare with
hypersnake's in ``|x - q|``: feasible (``||x - a| - l| <= 1e-8 l`` and every ``g >= 1 - 1e-8``)
or not, equal within 1e-6 l, worse (a worse local minimum or a stop short of one), and the
largest amount by which a feasible reference that is not better than hypersnake is worse.
Exits 1, loudly, if hypersnake's answer is infeasible, or if its ``|x - q|`` exceeds a feasible
reference's by more than 1e-6 l, or if it calls a step infeasible that a reference solved.
``--check-targets`` also exits 1 if a speed target of issue 4 is missed (SLSQP / hypersnake
>= 1000, clarabel / hypersnake >= 20).

    python3 benches/compare_solvers.py [--problems 256] [--rounds 5] [--dim 2 --dim 3] [--check-targets] [--slsqp-starts K]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
import warnings
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import minimize

import hypersnake as hs
from hypersnake import _core

FEASIBILITY = 1e-8  # relative length error and gauge deficit accepted as feasible
AGREEMENT = 1e-6  # in units of l
# SLSQP and clarabel solve the paper's formulation (only the joints keep out), so hypersnake
# runs the paper's rule here too; the whole-body default would answer a different problem.
PAPER = hs.LinkStepSettings.paper()
# The whole-body rows: the default rule with this body radius, in units of each link's length.
BODY_RADIUS = 1e-3


# ---------------------------------------------------------------------------------------
# Problems


def random_unit(rng: np.random.Generator, dim: int) -> np.ndarray:
    while True:
        v = rng.uniform(-1.0, 1.0, dim)
        n = float(np.linalg.norm(v))
        if 0.1 < n <= 1.0:
            return v / n


@dataclass
class Obstacle:
    """A superquadric in numpy: centre, rotation matrix (columns: its axes), semi-axes,
    exponents; ``gauge`` and ``gradient`` as in the paper's eq. (8) (``g = F^(eps/2)``)."""

    centre: np.ndarray
    rotation: np.ndarray
    axes: np.ndarray
    exponents: np.ndarray
    wrapped: object = field(repr=False)

    def scaled(self, x: np.ndarray) -> np.ndarray:
        return (self.rotation.T @ (x - self.centre)) / self.axes

    def gauge(self, x: np.ndarray) -> float:
        s = np.abs(self.scaled(x))
        if len(s) == 2:
            p = 2.0 / self.exponents[0]
            return float((s[0] ** p + s[1] ** p) ** (1.0 / p))
        p1, p2 = 2.0 / self.exponents[0], 2.0 / self.exponents[1]
        inner = (s[0] ** p1 + s[1] ** p1) ** (1.0 / p1)
        return float((inner**p2 + s[2] ** p2) ** (1.0 / p2))

    def gradient(self, x: np.ndarray) -> np.ndarray:
        s = self.scaled(x)
        a = np.abs(s)
        g = self.gauge(x)
        if g == 0.0:
            return np.zeros_like(x)
        if len(s) == 2:
            p = 2.0 / self.exponents[0]
            local = (a / g) ** (p - 1.0) * np.sign(s)
        else:
            p1, p2 = 2.0 / self.exponents[0], 2.0 / self.exponents[1]
            inner = (a[0] ** p1 + a[1] ** p1) ** (1.0 / p1)
            local = np.zeros(3)
            if inner > 0.0:
                local[:2] = (inner / g) ** (p2 - 1.0) * (a[:2] / inner) ** (p1 - 1.0) * np.sign(s[:2])
            local[2] = (a[2] / g) ** (p2 - 1.0) * np.sign(s[2])
        return self.rotation @ (local / self.axes)


def make_obstacle(rng: np.random.Generator, dim: int, centre: np.ndarray, axes: np.ndarray) -> Obstacle:
    if dim == 2:
        eps = np.array([rng.uniform(0.1, 1.0)])
        angle = rng.uniform(0.0, np.pi)
        wrapped = hs.Superellipse(centre, axes, float(eps[0]), angle=angle)
    else:
        eps = rng.uniform(0.1, 1.0, 2)
        axis, turn = random_unit(rng, 3), rng.uniform(0.0, 3.1)
        quaternion = np.concatenate([[np.cos(turn / 2)], np.sin(turn / 2) * axis])
        wrapped = hs.Superellipsoid(centre, axes, eps, rotation=quaternion)
    return Obstacle(np.array(centre, float), np.asarray(wrapped.rotation_matrix), axes, eps, wrapped)


@dataclass
class Problems:
    dim: int
    obstacles: list[list[Obstacle]]
    scenes: list[hs.Scene]
    anchors: np.ndarray
    olds: np.ndarray
    lengths: np.ndarray


def make_problems(dim: int, count: int, seed: int) -> Problems:
    rng = np.random.default_rng(seed)
    obstacles, anchors, olds, lengths = [], [], [], []
    while len(obstacles) < count:
        length = rng.uniform(0.2, 2.0)
        anchor = random_unit(rng, dim) * rng.uniform(0.0, 1.0)
        d = random_unit(rng, dim)
        old = anchor + d * length * rng.uniform(0.3, 2.0)
        free = anchor + d * length
        group = []
        for k in range(int(rng.integers(1, 5))):
            axes = length * rng.uniform(0.1, 1.5, dim)
            if k == 0:
                # Contains the free point (most of the time): the step is blocked.
                offset = rng.uniform(-0.7, 0.7, dim) * axes / (1.0 if dim == 2 else np.sqrt(3.0))
                centre = free + offset
            else:
                centre = anchor + random_unit(rng, dim) * length * rng.uniform(0.6, 1.4)
            group.append(make_obstacle(rng, dim, centre, axes))
        if all(o.gauge(anchor) > 1.0 for o in group) and any(o.gauge(free) < 1.0 for o in group):
            obstacles.append(group)
            anchors.append(anchor)
            olds.append(old)
            lengths.append(length)
    scenes = [hs.Scene([o.wrapped for o in group]) for group in obstacles]
    return Problems(dim, obstacles, scenes, np.array(anchors), np.array(olds), np.array(lengths))


def check_gauges(problems: Problems, rng: np.random.Generator) -> None:
    """The numpy gauge (SLSQP's constraint) is the Rust one: a mistake here would make the
    comparison meaningless."""
    worst = 0.0
    for group, anchor, length in zip(problems.obstacles, problems.anchors, problems.lengths):
        points = anchor + rng.normal(size=(8, problems.dim)) * length
        for o in group:
            rust = o.wrapped.gauge(points)  # type: ignore[attr-defined]
            mine = np.array([o.gauge(p) for p in points])
            worst = max(worst, float(np.max(np.abs(rust - mine) / np.maximum(1.0, rust))))
            h = 1e-7
            p = points[0]
            numeric = np.array(
                [(o.gauge(p + h * e) - o.gauge(p - h * e)) / (2 * h) for e in np.eye(problems.dim)]
            )
            assert np.allclose(o.gradient(p), numeric, rtol=1e-4, atol=1e-6), "gauge gradient"
    assert worst < 1e-12, f"numpy gauge differs from Rust's by {worst:e}"


# ---------------------------------------------------------------------------------------
# Methods


def start_directions(d: np.ndarray, count: int) -> np.ndarray:
    """``count`` unit directions spread evenly over the circle (2D) or the sphere (3D, a
    Fibonacci lattice, from near the free direction outwards), turned so that the lattice's pole
    is ``d``: the extra starts of the multi-start SLSQP."""
    i = np.arange(count) + 0.5
    if len(d) == 2:
        turn = 2.0 * np.pi * i / count
        return np.stack([d[0] * np.cos(turn) - d[1] * np.sin(turn), d[1] * np.cos(turn) + d[0] * np.sin(turn)], 1)
    z = 1.0 - 2.0 * i / count
    r = np.sqrt(1.0 - z * z)
    phi = np.pi * (1.0 + 5.0**0.5) * i
    least = np.eye(3)[int(np.argmin(np.abs(d)))]
    first = np.cross(d, least)
    first /= np.linalg.norm(first)
    second = np.cross(d, first)
    return np.outer(r * np.cos(phi), first) + np.outer(r * np.sin(phi), second) + np.outer(z, d)


def slsqp(
    group: list[Obstacle], a: np.ndarray, q: np.ndarray, l: float, starts: int = 1
) -> tuple[np.ndarray, bool]:
    """SLSQP from the free solution and, with ``starts > 1``, from ``starts - 1`` more points
    of the sphere of reach (``start_directions``): the feasible answer nearest ``q``, or the
    first start's when none is feasible."""
    d = (q - a) / np.linalg.norm(q - a)
    first, first_ok = slsqp_from(group, a, q, l, a + l * d)
    if starts == 1:
        return first, first_ok
    best, best_ok = first, first_ok
    best_distance = np.linalg.norm(first - q) if feasible(group, a, first, l) else np.inf
    for u in start_directions(d, starts - 1):
        x, ok = slsqp_from(group, a, q, l, a + l * u)
        if feasible(group, a, x, l) and np.linalg.norm(x - q) < best_distance:
            best, best_ok, best_distance = x, ok, np.linalg.norm(x - q)
    return best, best_ok


def slsqp_from(
    group: list[Obstacle], a: np.ndarray, q: np.ndarray, l: float, x0: np.ndarray
) -> tuple[np.ndarray, bool]:
    constraints = [
        {"type": "eq", "fun": lambda x: (x - a) @ (x - a) - l * l, "jac": lambda x: 2.0 * (x - a)}
    ]
    for o in group:
        constraints.append(
            {"type": "ineq", "fun": lambda x, o=o: o.gauge(x) - 1.0, "jac": lambda x, o=o: o.gradient(x)}
        )
    result = minimize(
        lambda x: (x - q) @ (x - q),
        x0,
        jac=lambda x: 2.0 * (x - q),
        method="SLSQP",
        constraints=constraints,
        options={"ftol": 1e-12, "maxiter": 200},
    )
    return np.asarray(result.x, float), bool(result.success)


def run_slsqp(problems: Problems, starts: int = 1) -> tuple[np.ndarray, list[bool], float]:
    positions = np.empty_like(problems.anchors)
    successes = []
    start = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for k, group in enumerate(problems.obstacles):
            x, ok = slsqp(group, problems.anchors[k], problems.olds[k], float(problems.lengths[k]), starts)
            positions[k] = x
            successes.append(ok)
    return positions, successes, time.perf_counter() - start


def run_python_loop(problems: Problems) -> tuple[np.ndarray, list[str], float]:
    positions = np.empty_like(problems.anchors)
    statuses = []
    solve = hs.solve_link_step
    scenes, anchors, olds, lengths = problems.scenes, problems.anchors, problems.olds, problems.lengths.tolist()
    start = time.perf_counter()
    for k in range(len(scenes)):
        x, status = solve(scenes[k], anchors[k], olds[k], lengths[k], settings=PAPER)
        positions[k] = x
        statuses.append(status)
    return positions, statuses, time.perf_counter() - start


def run_rust(problems: Problems, method: str) -> tuple[np.ndarray, list[str], float]:
    positions, statuses, seconds = _core._time_link_steps(
        problems.scenes, problems.anchors, problems.olds, problems.lengths, method, 1, PAPER
    )
    return positions, statuses, seconds[0]


def run_rust_body(problems: Problems) -> tuple[np.ndarray, list[str], np.ndarray]:
    """The whole-body default on the same problems, body radius ``BODY_RADIUS`` l: one call a
    problem (its settings carry its own radius), each step timed in Rust alone."""
    count = len(problems.scenes)
    positions = np.empty_like(problems.anchors)
    statuses: list[str] = []
    seconds = np.empty(count)
    for k in range(count):
        length = float(problems.lengths[k])
        settings = hs.LinkStepSettings(body_radius=BODY_RADIUS * length)
        x, status, t = _core._time_link_steps(
            [problems.scenes[k]],
            problems.anchors[k : k + 1],
            problems.olds[k : k + 1],
            problems.lengths[k : k + 1],
            "solver",
            1,
            settings,
        )
        positions[k] = x[0]
        statuses.append(status[0])
        seconds[k] = t[0]
    return positions, statuses, seconds


def check_body(problems: Problems, body_x: np.ndarray, body_status: list[str], paper_x: np.ndarray) -> list[str]:
    """The whole-body answers: each link's segment at least the radius from every obstacle (the
    scene's certified segment distance), and never nearer the old position than the
    joints-only answer (checked above against clarabel and SLSQP), whose problem has fewer
    constraints."""
    failures = []
    for k in range(len(problems.scenes)):
        if body_status[k] == "infeasible":
            continue
        a, q, l = problems.anchors[k], problems.olds[k], float(problems.lengths[k])
        gap = float(problems.scenes[k].segment_distance(a[None, :], body_x[k][None, :])[0]) - BODY_RADIUS * l
        if gap < -1e-7 * BODY_RADIUS * l - 1e-9 * l:
            failures.append(f"problem {k}: the whole-body answer is {gap:.3e} inside the radius")
        better = (np.linalg.norm(paper_x[k] - q) - np.linalg.norm(body_x[k] - q)) / l
        if better > AGREEMENT:
            failures.append(f"problem {k}: the whole-body answer is {better:.3e} l nearer than the joints-only one")
    return failures


# ---------------------------------------------------------------------------------------
# Accuracy


def feasible(group: list[Obstacle], a: np.ndarray, x: np.ndarray, l: float) -> bool:
    if not np.all(np.isfinite(x)):
        return False
    if abs(np.linalg.norm(x - a) - l) > FEASIBILITY * l:
        return False
    return all(o.gauge(x) >= 1.0 - FEASIBILITY for o in group)


@dataclass
class Agreement:
    name: str
    infeasible: int = 0
    equal: int = 0
    worse: int = 0
    better: int = 0  # better than hypersnake by more than AGREEMENT: a failure
    largest_shortfall: float = 0.0  # largest (|x_ref - q| - |x_hs - q|) / l, feasible and not better
    largest_excess: float = 0.0  # largest (|x_hs - q| - |x_ref - q|) / l over feasible references
    failures: list[str] = field(default_factory=list)


def compare(problems: Problems, hs_x: np.ndarray, hs_status: list[str], name: str, ref_x: np.ndarray) -> Agreement:
    out = Agreement(name)
    for k, group in enumerate(problems.obstacles):
        a, q, l = problems.anchors[k], problems.olds[k], float(problems.lengths[k])
        if not feasible(group, a, ref_x[k], l):
            out.infeasible += 1
            continue
        if hs_status[k] == "infeasible":
            out.failures.append(f"problem {k}: hypersnake says infeasible, {name} found a clear point")
            continue
        difference = (np.linalg.norm(hs_x[k] - q) - np.linalg.norm(ref_x[k] - q)) / l
        out.largest_excess = max(out.largest_excess, difference)
        if difference > AGREEMENT:
            out.better += 1
            out.failures.append(f"problem {k}: hypersnake's |x - q| exceeds {name}'s by {difference:.3e} l")
        else:
            out.largest_shortfall = max(out.largest_shortfall, -difference)
            if -difference > AGREEMENT:
                out.worse += 1
            else:
                out.equal += 1
    return out


# ---------------------------------------------------------------------------------------


def measure(dim: int, count: int, rounds: int, seed: int, starts: int = 1) -> tuple[dict[str, float], list[str]]:
    problems = make_problems(dim, count, seed)
    check_gauges(problems, np.random.default_rng(seed + 1))
    # Warm-up (page faults, lazy imports, the first solver's scratch storage).
    run_rust(problems, "solver")
    run_python_loop(problems)
    run_rust_body(problems)
    times: dict[str, list[float]] = {k: [] for k in ("solver", "body", "python", "socp", "slsqp", "multistart", "free")}
    body_steps = []
    for _ in range(rounds):
        hs_x, hs_status, t = run_rust(problems, "solver")
        times["solver"].append(t)
        body_x, body_status, body_seconds = run_rust_body(problems)
        times["body"].append(float(body_seconds.sum()))
        body_steps.append(body_seconds)
        loop_x, _, t = run_python_loop(problems)
        times["python"].append(t)
        socp_x, socp_status, t = run_rust(problems, "socp")
        times["socp"].append(t)
        slsqp_x, slsqp_ok, t = run_slsqp(problems)
        times["slsqp"].append(t)
        if starts > 1:
            multistart_x, _, t = run_slsqp(problems, starts)
            times["multistart"].append(t)
        _, _, t = run_rust(problems, "free")
        times["free"].append(t)
    per_step = {k: statistics.median(v) / count for k, v in times.items() if v}
    # Each whole-body step's median over the rounds: the median and the largest single step.
    body_step = np.median(np.array(body_steps), axis=0)
    per_step["body median"] = float(np.median(body_step))
    per_step["body largest"] = float(body_step.max())
    failures: list[str] = check_body(problems, body_x, body_status, hs_x)
    if not np.array_equal(hs_x, loop_x):
        failures.append("the Python loop's answers differ from the Rust-timed batch's")
    statuses = {s: hs_status.count(s) for s in sorted(set(hs_status))}
    for k, group in enumerate(problems.obstacles):
        if hs_status[k] != "infeasible" and not feasible(group, problems.anchors[k], hs_x[k], float(problems.lengths[k])):
            failures.append(f"problem {k}: hypersnake's answer is infeasible ({hs_status[k]})")
    agreements = [
        compare(problems, hs_x, hs_status, "clarabel", socp_x),
        compare(problems, hs_x, hs_status, "SLSQP", slsqp_x),
    ]
    if starts > 1:
        agreements.append(compare(problems, hs_x, hs_status, f"SLSQP x{starts}", multistart_x))
    base = per_step["solver"]
    rows = [
        ("hypersnake (Rust-timed)", "solver"),
        (f"hypersnake whole body r = {BODY_RADIUS:g} l, mean", "body"),
        ("  the same, median step", "body median"),
        ("  the same, largest step", "body largest"),
        ("hypersnake (Python loop)", "python"),
        ("clarabel SOCP (Rust-timed)", "socp"),
        ("scipy SLSQP", "slsqp"),
        (f"scipy SLSQP, {starts} starts", "multistart"),
        ("closed form, the floor (Rust-timed)", "free"),
    ]
    rows = [(label, key) for label, key in rows if key in per_step]
    print(f"{dim}D: {count} blocked link steps, {rounds} rounds (median time per link step)")
    print(f"  hypersnake statuses: {statuses}")
    print(f"  {'method':38} {'per link step':>14} {'x hypersnake':>14}")
    for label, key in rows:
        print(f"  {label:38} {format_time(per_step[key]):>14} {per_step[key] / base:14.4g}")
    print(f"  SLSQP reported success on {sum(slsqp_ok)} of {count}; clarabel solved {socp_status.count('solved')} of {count}")
    for agreement in agreements:
        print(
            f"  {agreement.name:10}: infeasible {agreement.infeasible}, equal to hypersnake within "
            f"{AGREEMENT:g} l {agreement.equal}, worse (local minimum or short stop) {agreement.worse}, "
            f"better {agreement.better}; largest shortfall {agreement.largest_shortfall:.3e} l, "
            f"largest excess of hypersnake {agreement.largest_excess:.3e} l"
        )
        failures.extend(f"{dim}D: {f}" for f in agreement.failures)
    body_statuses = {s: body_status.count(s) for s in sorted(set(body_status))}
    print(f"  whole-body statuses: {body_statuses}")
    print(
        f"  whole body: SLSQP (joints-only problem) / hypersnake whole body {per_step['slsqp'] / per_step['body']:.4g} "
        f"(mean), {per_step['slsqp'] / per_step['body median']:.4g} (median step); largest step "
        f"{format_time(per_step['body largest'])}"
    )
    print(
        f"  ratios: SLSQP / hypersnake {per_step['slsqp'] / base:.4g} (target >= 1000), "
        f"clarabel / hypersnake {per_step['socp'] / base:.4g} (target >= 20), "
        f"hypersnake / closed form {base / per_step['free']:.4g}"
    )
    if starts > 1:
        multistart = agreements[-1]
        accuracy = (
            "at equal accuracy (no start set worse or infeasible)"
            if multistart.worse == multistart.infeasible == 0
            else "not yet at equal accuracy"
        )
        print(f"  SLSQP with {starts} starts / hypersnake {per_step['multistart'] / base:.4g}, {accuracy}")
    return per_step, failures


def format_time(seconds: float) -> str:
    if seconds >= 1e-3:
        return f"{seconds * 1e3:.3f} ms"
    if seconds >= 1e-6:
        return f"{seconds * 1e6:.3f} us"
    return f"{seconds * 1e9:.1f} ns"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--problems", type=int, default=256, help="problems per dimension (default 256)")
    parser.add_argument("--rounds", type=int, default=5, help="interleaved rounds (default 5)")
    parser.add_argument("--seed", type=int, default=4, help="problem seed (default 4)")
    parser.add_argument("--dim", type=int, choices=[2, 3], action="append", help="dimension(s) (default 2 and 3)")
    parser.add_argument("--check-targets", action="store_true", help="also fail when a speed target is missed")
    parser.add_argument(
        "--slsqp-starts",
        type=int,
        default=1,
        help="also time SLSQP from this many starts (the free solution and points spread over "
        "the sphere of reach), keeping the best feasible answer: SLSQP at hypersnake's accuracy",
    )
    args = parser.parse_args(argv)
    if args.slsqp_starts < 1:
        parser.error(f"--slsqp-starts must be at least 1, got {args.slsqp_starts}")
    failures: list[str] = []
    missed: list[str] = []
    for dim in args.dim or [2, 3]:
        per_step, found = measure(dim, args.problems, args.rounds, args.seed + dim, args.slsqp_starts)
        failures.extend(found)
        if per_step["slsqp"] / per_step["solver"] < 1000:
            missed.append(f"{dim}D: SLSQP / hypersnake {per_step['slsqp'] / per_step['solver']:.4g} < 1000")
        if per_step["socp"] / per_step["solver"] < 20:
            missed.append(f"{dim}D: clarabel / hypersnake {per_step['socp'] / per_step['solver']:.4g} < 20")
        print()
    for line in missed:
        print(f"target missed: {line}")
    if failures:
        print(f"FAIL: {len(failures)} disagreement(s) beyond {AGREEMENT:g} l:", file=sys.stderr)
        for line in failures:
            print(f"  {line}", file=sys.stderr)
        return 1
    print(f"OK: hypersnake is never worse than a feasible reference by more than {AGREEMENT:g} l")
    if args.check_targets and missed:
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
