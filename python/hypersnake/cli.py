"""The ``hypersnake`` command (also ``python -m hypersnake``).

- ``hypersnake paper --out DIR``: runs the paper's 2D and 3D experiments, writes snapshot
  figures (PNG) and an animation (GIF) of each into DIR, and prints the figures of merit.
- ``hypersnake run SCENE.json --out DIR``: the same for a scene file.

>>> import hypersnake.cli, tempfile, contextlib, io
>>> with tempfile.TemporaryDirectory() as d, contextlib.redirect_stdout(io.StringIO()):
...     status = hypersnake.cli.main(["run", "examples/scenes/corridor_2d.json", "--out", d, "--frames", "3"])
>>> status
0
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from typing import List, Optional, Sequence

import numpy as np

from ._core import (
    Chain,
    HypersnakeError,
    Scene,
    load_scene_file,
    paper_experiment_2d,
    paper_experiment_3d,
    simulate,
)
from .metrics import figures_of_merit

__all__ = ["main", "run_experiment"]


def run_experiment(
    name: str,
    scene: Scene,
    chain: Chain,
    path: np.ndarray,
    out: str,
    *,
    frames: int = 60,
    snapshots: int = 8,
    gif: bool = True,
) -> List[str]:
    """Simulates, writes ``NAME_snapshots.png`` and ``NAME.gif`` into ``out``, prints the
    figures of merit and returns the paths written.

    >>> import hypersnake as hs, tempfile, contextlib, io
    >>> scene, chain, path = hs.paper_experiment_2d()
    >>> with tempfile.TemporaryDirectory() as d, contextlib.redirect_stdout(io.StringIO()):
    ...     files = run_experiment("p", scene, chain, path[:30], d, frames=3)
    >>> [os.path.basename(f) for f in files]
    ['p_snapshots.png', 'p.gif']
    """
    from .plotting import animate, plot_snapshots, snapshot_steps

    os.makedirs(out, exist_ok=True)
    simulate(scene, chain, path[: min(len(path), 5)])  # warm-up: first-call costs out of the timing
    start = time.perf_counter()
    result = simulate(scene, chain, path)
    seconds = time.perf_counter() - start
    merit = figures_of_merit(scene, result, seconds)
    print(f"== {name}: {scene.dim}D, {len(scene)} obstacles, {chain.links} links, {result.steps} steps")
    for line in merit.lines():
        print("   " + line)
    written = []
    png = os.path.join(out, f"{name}_snapshots.png")
    plot_snapshots(scene, result, snapshot_steps(result.steps, snapshots), path=path, out=png, title=f"{name}: snapshots")
    written.append(png)
    if gif:
        gif_path = os.path.join(out, f"{name}.gif")
        animate(scene, result, gif_path, frames=frames, title=name)
        written.append(gif_path)
    for path_written in written:
        print(f"   wrote {path_written}")
    return written


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="hypersnake",
        description="Obstacle-avoiding follow-the-leader motion of snake robots and ropes.",
    )
    sub = parser.add_subparsers(dest="command", required=True)

    def common(p: argparse.ArgumentParser) -> None:
        p.add_argument("--out", default="out", help="directory for the figures (default: out)")
        p.add_argument("--frames", type=int, default=60, help="frames of each GIF (default: 60)")
        p.add_argument("--snapshots", type=int, default=8, help="snapshots per figure (default: 8)")
        p.add_argument("--no-gif", action="store_true", help="skip the animations")

    paper = sub.add_parser("paper", help="run both experiments of the paper (Fig. 3-6)")
    common(paper)
    paper.add_argument("--only", choices=["2d", "3d"], help="run only one of the two")
    run = sub.add_parser("run", help="run a scene file (JSON)")
    run.add_argument("scene", help="the scene file")
    common(run)
    return parser


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Entry point of the ``hypersnake`` command; returns the exit status (0 on success, 1
    when the scene is invalid or the motion impossible, with the error on stderr).

    >>> import contextlib, io
    >>> with contextlib.redirect_stderr(io.StringIO()) as err:
    ...     main(["run", "no-such-scene.json"])
    1
    >>> "no-such-scene.json" in err.getvalue()
    True
    """
    import matplotlib

    matplotlib.use("Agg")
    args = _parser().parse_args(argv)
    try:
        if args.command == "paper":
            experiments = []
            if args.only in (None, "2d"):
                experiments.append(("paper-2d", *paper_experiment_2d()))
            if args.only in (None, "3d"):
                experiments.append(("paper-3d", *paper_experiment_3d()))
        else:
            scene, chain, path = load_scene_file(args.scene)
            with open(args.scene, encoding="utf-8") as handle:
                name = json.load(handle).get("name") or os.path.splitext(os.path.basename(args.scene))[0]
            name = "".join(c if c.isalnum() or c in "-_" else "_" for c in str(name))
            experiments = [(name, scene, chain, path)]
        for name, scene, chain, path in experiments:
            run_experiment(
                name, scene, chain, path, args.out,
                frames=args.frames, snapshots=args.snapshots, gif=not args.no_gif,
            )
    except HypersnakeError as error:
        print(f"hypersnake: error: {error}", file=sys.stderr)
        return 1
    except OSError as error:
        print(f"hypersnake: error: {error}", file=sys.stderr)
        return 1
    return 0
