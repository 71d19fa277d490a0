#!/usr/bin/env python3
"""Python call overhead on the paper's scenes (a benchmark, not a test).

Times the same work two ways and prints the medians and their ratio:

- Rust: ``hypersnake._core._rust_simulate_seconds(dim, repeats)`` runs the Rust
  ``paper_experiment()`` scene through ``simulate`` inside Rust and times each call with
  ``std::time::Instant`` around the call alone (no Python in the loop);
- Python: ``hypersnake.simulate(scene, chain, path)`` timed with ``time.perf_counter`` around
  the whole Python call: argument conversion (the path from numpy), the copy of the chain,
  releasing and re-taking the GIL, the simulation, and handing the positions and the
  per-step reports back to numpy.

The two are interleaved in rounds so that drift of the machine's speed hits both alike.
Target: Python / Rust <= 1.10 on the 3D scene.

Then the cost of one small call: ``hs.solve_link_step`` on a free 2D step (nothing near, so
the call is nearly all conversion) with its points given as float64 arrays, as lists and as
tuples (best of 5 repeats of 100,000 calls, ``timeit``).

    python3 benches/python_overhead.py [--rounds 7] [--dim 3] [--check]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
import timeit

import numpy as np

import hypersnake as hs
from hypersnake import _core


def measure(dim: int, rounds: int, per_round: int) -> tuple[list[float], list[float]]:
    scene, chain, path = hs.paper_experiment_2d() if dim == 2 else hs.paper_experiment_3d()
    # Warm-up both paths (page faults, caches, lazy imports).
    hs.simulate(scene, chain, path)
    _core._rust_simulate_seconds(dim, 1)
    rust: list[float] = []
    python: list[float] = []
    for _ in range(rounds):
        rust.extend(_core._rust_simulate_seconds(dim, per_round))
        for _ in range(per_round):
            start = time.perf_counter()
            hs.simulate(scene, chain, path)
            python.append(time.perf_counter() - start)
    return rust, python


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--rounds", type=int, default=7, help="interleaved rounds (default 7)")
    parser.add_argument("--per-round", type=int, default=2, help="runs of each per round (default 2)")
    parser.add_argument("--dim", type=int, choices=[2, 3], action="append",
                        help="scene(s) to time (default: 3, then 2)")
    parser.add_argument("--check", action="store_true", help="exit 1 if the 3D ratio exceeds 1.10")
    args = parser.parse_args(argv)
    dims = args.dim or [3, 2]
    worst = 0.0
    for dim in dims:
        rust, python = measure(dim, args.rounds, args.per_round)
        r, p = statistics.median(rust), statistics.median(python)
        ratio = p / r
        scene, chain, path = hs.paper_experiment_2d() if dim == 2 else hs.paper_experiment_3d()
        link_steps = len(path) * chain.links
        print(f"paper {dim}D ({len(path)} steps x {chain.links} links, {len(rust)} runs each):")
        print(f"  Rust   simulate  median {r * 1e3:9.3f} ms   ({r / link_steps * 1e9:7.1f} ns per link step)")
        print(f"  Python simulate  median {p * 1e3:9.3f} ms   ({p / link_steps * 1e9:7.1f} ns per link step)")
        print(f"  ratio Python / Rust      {ratio:9.4f}   (overhead {(p - r) * 1e6:+.1f} us per call)")
        if dim == 3:
            worst = max(worst, ratio)
    scene = hs.Scene([hs.Superellipse([100.0, 100.0], [1.0, 1.0], 1.0)])
    points = {
        "float64 arrays": (np.array([0.0, 0.0]), np.array([0.5, -1.2])),
        "lists": ([0.0, 0.0], [0.5, -1.2]),
        "tuples": ((0.0, 0.0), (0.5, -1.2)),
    }
    print("solve_link_step, one free 2D step per call:")
    for name, (anchor, old) in points.items():
        seconds = min(timeit.repeat(lambda: hs.solve_link_step(scene, anchor, old, 1.0),
                                    number=100_000, repeat=5)) / 100_000
        print(f"  from {name:15} {seconds * 1e6:6.3f} us per call")
    if args.check and worst > 1.10:
        print(f"FAIL: 3D ratio {worst:.4f} > 1.10", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
