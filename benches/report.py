#!/usr/bin/env python3
"""Summarise the criterion benches: median time per link step of every bench, and the
target ratios (of issues 4 and 18), as markdown (for PERFORMANCE.md).

Reads ``$CARGO_TARGET_DIR/criterion/**/new/{benchmark,estimates}.json`` (default target
directory ``target``), written by ``cargo bench -p hypersnake-benches``. The time per link step
is criterion's median time per iteration divided by the iteration's link steps (its
``Throughput::Elements``).

    python3 benches/report.py [--target-dir target]
"""

from __future__ import annotations

import argparse
import json
import os
import pathlib
import sys


def load(root: pathlib.Path) -> dict[str, float]:
    """full id -> median seconds per link step."""
    out: dict[str, float] = {}
    for bench in root.glob("**/new/benchmark.json"):
        meta = json.loads(bench.read_text())
        estimates = json.loads((bench.parent / "estimates.json").read_text())
        elements = (meta.get("throughput") or {}).get("Elements")
        if not elements:
            continue
        out[meta["full_id"]] = estimates["median"]["point_estimate"] * 1e-9 / elements
    return out


def fmt(seconds: float) -> str:
    if seconds >= 1e-3:
        return f"{seconds * 1e3:.3f} ms"
    if seconds >= 1e-6:
        return f"{seconds * 1e6:.3f} µs"
    return f"{seconds * 1e9:.1f} ns"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--target-dir", default=os.environ.get("CARGO_TARGET_DIR", "target"))
    args = parser.parse_args(argv)
    times = load(pathlib.Path(args.target_dir) / "criterion")
    if not times:
        print("no criterion results found: run `cargo bench -p hypersnake-benches` first", file=sys.stderr)
        return 1
    print("| bench | median per link step | link steps / s |")
    print("|---|---:|---:|")
    for name in sorted(times):
        print(f"| `{name}` | {fmt(times[name])} | {1 / times[name]:.3g} |")
    print()
    print("| target (issue 4) | measured | ratio | target | holds |")
    print("|---|---|---:|---|---|")

    def row(label: str, numerator: str, denominator: str, bound: float, at_least: bool) -> None:
        if numerator not in times or denominator not in times:
            return
        ratio = times[numerator] / times[denominator]
        holds = ratio >= bound if at_least else ratio <= bound
        sign = ">=" if at_least else "<="
        print(
            f"| {label} | `{numerator}` / `{denominator}` | {ratio:.3g} | {sign} {bound:g} | "
            f"{'yes' if holds else 'no'} |"
        )

    for dim in ("2d", "3d"):
        for kind in ("free_far", "free_near"):
            row(f"{dim} free step within 3x of the closed form", f"link_step_{dim}/solver/{kind}",
                f"link_step_{dim}/closed_form", 3, False)
        for kind in ("blocked_one", "blocked_wedge"):
            row(f"{dim} blocked step 20x faster than clarabel", f"link_step_{dim}/clarabel/{kind}",
                f"link_step_{dim}/solver/{kind}", 20, True)
        for kind in ("free", "field"):
            row(f"{dim} chain, {kind}: n = 10,000 within 1.5x of n = 100", f"chain_step_{dim}/{kind}/10000",
                f"chain_step_{dim}/{kind}/100", 1.5, False)
        row(f"{dim} broad phase: 10,000 distant obstacles within 2x of 10", f"broad_phase_{dim}/distant/10000",
            f"broad_phase_{dim}/distant/10", 2, False)
    print()
    print("| target (issue 18, `benches/clutter.rs`) | measured | ratio | target | holds |")
    print("|---|---|---:|---|---|")
    for dim in ("2d", "3d"):
        for rule, bound in (("paper", 4), ("body", 10)):
            row(f"{dim} moonshot, {rule}: clutter within {bound}x of empty space", f"moonshot_{dim}/clutter/{rule}",
                f"moonshot_{dim}/empty/{rule}", bound, False)
            row(f"{dim} moonshot, {rule}: guarded within 1.3x of unguarded", f"moonshot_{dim}/clutter/{rule}",
                f"moonshot_{dim}/clutter_unguarded/{rule}", 1.3, False)
        for field in ("field", "field_body", "small_obstacles", "random_field"):
            row(f"{dim} {field}: guarded within 1.3x of unguarded", f"guard_{dim}/{field}/guarded",
                f"guard_{dim}/{field}/unguarded", 1.3, False)
        for workload, bound, at_least in (("free_10000", 1.6, True), ("moonshot", 1.6, True),
                                          ("free_100", 1.0, False), ("free_1000", 1.0, False)):
            # Serial time over parallel time: at least 1.6 for 10,000 links; for small bodies
            # two threads no slower (the serial / parallel ratio at least 1, within noise).
            label = (f"{dim} {workload}: 2 threads {'>= 1.6x' if at_least else 'no slower than 1'}")
            row(label, f"wavefront_{dim}/{workload}/threads_1", f"wavefront_{dim}/{workload}/threads_2",
                bound if at_least else 0.95, True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
