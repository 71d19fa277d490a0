#!/usr/bin/env python3
"""One chain step with the tunnelling guard and without it, timed in turn (interleaved, so that
both see the same machine): sub-steps made, median times and their ratio.

The step comes from a JSON file: ``points`` (the chain's joints, head first), ``head`` (the
head's next position) and ``obstacles`` (superellipses: ``centre``, ``semi_axes``,
``exponent``, ``angle``), 2D; the chain runs the default whole-body rule.

    python3 benches/guard_step.py STEP.json [--rounds 200]
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

import numpy as np

import hypersnake as hs


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("step", help="the JSON file of the step")
    parser.add_argument("--rounds", type=int, default=200)
    args = parser.parse_args()
    with open(args.step) as handle:
        data = json.load(handle)
    scene = hs.Scene(
        [hs.Superellipse(o["centre"], o["semi_axes"], o["exponent"], angle=o["angle"]) for o in data["obstacles"]]
    )
    points, head = np.array(data["points"]), np.array(data["head"])
    chains = {"guarded": hs.Chain.from_points(points), "unguarded": hs.Chain.from_points(points).with_max_substeps(1)}
    times: dict[str, list[float]] = {name: [] for name in chains}
    substeps = {}
    for _ in range(args.rounds):
        for name, chain in chains.items():
            fresh = chain.copy()
            start = time.perf_counter()
            report = fresh.step(scene, head)
            times[name].append(time.perf_counter() - start)
            substeps[name] = report.substeps
    guarded, unguarded = (statistics.median(times[name]) for name in ("guarded", "unguarded"))
    print(
        f"{len(points) - 1} links, {len(data['obstacles'])} obstacles: guarded {substeps['guarded']} sub-steps, "
        f"{guarded * 1e3:.3f} ms; unguarded {unguarded * 1e3:.3f} ms (medians of {args.rounds} interleaved); "
        f"ratio {guarded / unguarded:.3f}"
    )


if __name__ == "__main__":
    main()
