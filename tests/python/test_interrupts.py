"""Ctrl-C: the GIL-free loops (``simulate``, also in chunks for a progress bar or a per-step
callback and on several threads, ``simulate_batch``, ``Chain.step``, reaches) run Python's
signal handlers every few milliseconds of work, so that SIGINT stops them within 0.5 s with an
``hs.Interrupted`` (a ``KeyboardInterrupt``) that carries the steps completed; the same for the
command line (exit status 130, one line).

Each case runs in a fresh interpreter, which says when it is about to start the long call; the
test waits a moment, sends SIGINT, and the child reports when it caught the interrupt (the
monotonic clock is the machine's, the same in both processes) and what it kept.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest

LATENCY = 0.5  # seconds from SIGINT to the exception in the caller's hands

HARNESS = r"""
import json, os, sys, time
import numpy as np
import hypersnake as hs
def ready():
    sys.stdout.write("READY\n"); sys.stdout.flush()
def report(**kw):
    sys.stdout.write("RESULT " + json.dumps(kw) + "\n"); sys.stdout.flush()
exec(compile(os.environ["HYPERSNAKE_CASE"], "<case>", "exec"))
"""

CASES = {
    "simulate": """
        scene, chain, path = hs.paper_experiment_3d()
        long_path = np.concatenate([path] * 200)       # minutes of work
        ready()
        try:
            hs.simulate(scene, chain, long_path)
        except hs.Interrupted as error:
            caught = time.monotonic()
            partial = error.partial
            again = hs.simulate(scene, chain, long_path[:partial.steps]) if partial.steps else None
            report(caught=caught, steps=partial.steps, step=error.step, keyboard=isinstance(error, KeyboardInterrupt),
                   cause=type(error.__cause__).__name__,
                   same=bool(again is None or again.positions.tobytes() == partial.positions.tobytes()))
    """,
    "simulate_with_a_callback": """
        scene, chain, path = hs.paper_experiment_3d()
        long_path = np.concatenate([path] * 200)
        seen = []
        ready()
        try:
            hs.simulate(scene, chain, long_path, callback=lambda step, body: seen.append(step))
        except hs.Interrupted as error:
            caught = time.monotonic()
            partial = error.partial
            again = hs.simulate(scene, chain, long_path[:partial.steps]) if partial.steps else None
            report(caught=caught, steps=partial.steps, keyboard=isinstance(error, KeyboardInterrupt),
                   same=bool((again is None or again.positions.tobytes() == partial.positions.tobytes())
                             and seen == list(range(1, len(seen) + 1)) and len(seen) <= partial.steps))
    """,
    "simulate_with_a_progress_bar": """
        import io
        scene, chain, path = hs.paper_experiment_3d()
        long_path = np.concatenate([path] * 200)
        ready()
        try:
            hs.simulate(scene, chain, long_path, progress={"file": io.StringIO(), "mininterval": 0.1})
        except hs.Interrupted as error:
            caught = time.monotonic()
            partial = error.partial
            again = hs.simulate(scene, chain, long_path[:partial.steps]) if partial.steps else None
            report(caught=caught, steps=partial.steps, keyboard=isinstance(error, KeyboardInterrupt),
                   same=bool(again is None or again.positions.tobytes() == partial.positions.tobytes()))
    """,
    "simulate_on_two_threads": """
        # A long whole body between two rows of balls 0.005 clear of it, on two threads (a
        # wavefront): several seconds of work.
        balls = [hs.Ball([0.25 * k, side * 0.25], 0.08) for k in range(-130, 530) for side in (-1, 1)]
        scene = hs.Scene(balls)
        chain = hs.Chain.straight([0, 0], [-1, 0], 30.0, 3000, settings=hs.LinkStepSettings(body_radius=0.165))
        long_path = np.stack([0.01 * np.arange(1, 10001), np.zeros(10000)], axis=1)
        ready()
        try:
            hs.simulate(scene, chain, long_path, threads=2)
        except hs.Interrupted as error:
            caught = time.monotonic()
            partial = error.partial
            again = hs.simulate(scene, chain, long_path[:partial.steps]) if partial.steps else None
            report(caught=caught, steps=partial.steps, step=error.step, keyboard=isinstance(error, KeyboardInterrupt),
                   same=bool(error.step == partial.steps + 1
                             and (again is None or again.positions.tobytes() == partial.positions.tobytes())))
    """,
    "simulate_batch": """
        scene, chain, path = hs.paper_experiment_3d()
        long_path = np.concatenate([path] * 200)
        ready()
        try:
            hs.simulate_batch([(scene, chain, long_path)] * 4)
        except hs.Interrupted as error:
            caught = time.monotonic()
            steps = [r.steps for r in error.partial]   # the jobs not yet started have 0
            busiest = max(range(len(steps)), key=steps.__getitem__)
            again = hs.simulate(scene, chain, long_path[:steps[busiest]])
            report(caught=caught, steps=max(steps), keyboard=isinstance(error, KeyboardInterrupt), jobs=len(steps),
                   same=bool(again.positions.tobytes() == error.partial[busiest].positions.tobytes()))
    """,
    "step": """
        chain = hs.Chain.straight([0, 0, 0], [-1, 0, 0], 1000.0, 5_000_000)
        before = chain.positions.copy()
        ready()
        try:
            for k in range(1, 1000):
                chain.step(hs.Scene([], dim=3), [0.01 * k, 0.01 * k, 0.0])
        except hs.Interrupted as error:
            caught = time.monotonic()
            report(caught=caught, steps=chain.steps_taken, keyboard=True,
                   same=bool(chain.steps_taken > 0 or (chain.positions == before).all()))
    """,
    "reach": """
        obstacles = [hs.Ball([2.0 + 0.3 * k, 1.0 + 0.2 * (k % 3)], 0.1) for k in range(20)]
        arm = hs.FixedBaseChain(hs.Chain.straight([0, 0], [-1, 0], 50.0, 50_000), tolerance=1e-15, max_passes=10**9)
        before = arm.positions.copy()
        ready()
        try:
            arm.reach(hs.Scene(obstacles), [-20.0, 30.0])
        except hs.Interrupted as error:
            caught = time.monotonic()
            report(caught=caught, steps=arm.steps_taken, keyboard=True, same=bool((arm.positions == before).all()))
    """,
    "clearance": """
        scene = hs.Scene([hs.Superellipse([0.1 * k, 0.5], [0.04, 0.3], 0.3) for k in range(60)])
        points = np.random.default_rng(1).uniform(0, 6, size=(10_000_000, 2))
        ready()
        try:
            scene.clearance(points)
        except KeyboardInterrupt:
            report(caught=time.monotonic(), steps=0, keyboard=True, same=True)
    """,
}


def _start(code: str) -> subprocess.Popen:
    env = dict(os.environ, HYPERSNAKE_CASE=textwrap.dedent(code), MPLBACKEND="Agg", OPENBLAS_NUM_THREADS="1")
    return subprocess.Popen([sys.executable, "-c", HARNESS], env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE)


def _interrupt(child: subprocess.Popen, wait: float) -> float:
    assert child.stdout.readline().strip() == b"READY", child.stderr.read()
    time.sleep(wait)
    assert child.poll() is None, "the call ended before the interrupt"
    sent = time.monotonic()
    child.send_signal(signal.SIGINT)
    return sent


@pytest.mark.parametrize("case", sorted(CASES))
def test_ctrl_c_stops_within_half_a_second_and_keeps_the_work(case: str) -> None:
    child = _start(CASES[case])
    try:
        sent = _interrupt(child, 1.0)
        out, err = child.communicate(timeout=120)
    finally:
        child.kill()
    lines = [line for line in out.decode().splitlines() if line.startswith("RESULT ")]
    assert lines, err.decode()[-3000:]
    result = json.loads(lines[-1][len("RESULT "):])
    latency = result["caught"] - sent
    assert 0 <= latency < LATENCY, f"{case}: {latency:.3f} s from SIGINT to the exception"
    assert result["keyboard"] and result["same"], result
    if case.startswith("simulate"):
        assert result["steps"] > 0, result     # a second of work was kept, bit for bit


def test_ctrl_c_stops_the_command_line(tmp_path) -> None:
    scene = tmp_path / "long.json"
    corners = [[0, 0], [400, 0]]
    scene.write_text(json.dumps({
        "dim": 2, "name": "long", "obstacles": [{"centre": [5, 1.5], "semi_axes": [1, 1], "exponents": [1]}],
        "chain": {"straight": {"head": [0, 0], "direction": [-1, 0], "length": 5, "links": 2000}},
        "path": {"rounded_polyline": {"corners": corners, "radius": 0, "spacing": 0.01, "steps": 40000}},
    }))
    child = subprocess.Popen([sys.executable, "-m", "hypersnake", "run", str(scene), "--out", str(tmp_path / "out"), "--no-gif"],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=dict(os.environ, MPLBACKEND="Agg"))
    try:
        time.sleep(3.0)   # imports, parsing, the warm-up: then the long run
        assert child.poll() is None, child.stderr.read()
        sent = time.monotonic()
        child.send_signal(signal.SIGINT)
        _, err = child.communicate(timeout=60)
        ended = time.monotonic()
    finally:
        child.kill()
    stderr = err.decode()
    assert child.returncode == 130, stderr
    assert "Traceback" not in stderr and len(stderr.strip().splitlines()) == 1, stderr
    assert stderr.startswith("hypersnake: interrupted"), stderr
    assert ended - sent < LATENCY + 0.5, ended - sent   # the process has to exit, too
