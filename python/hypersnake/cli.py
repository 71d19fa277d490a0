"""The ``hypersnake`` command (also ``python -m hypersnake``).

- ``hypersnake paper --out DIR``: runs the paper's 2D and 3D experiments, writes snapshot
  figures (PNG) and an animation (GIF) of each into DIR, and prints the figures of merit.
- ``hypersnake run SCENE.json --out DIR``: the same for a scene file.
- ``--save`` also writes each run's trajectory to ``DIR/NAME.npz`` (:meth:`Trajectory.load`
  reads it), the completed steps of a run that fails too; a run longer than a second shows a
  progress bar on a terminal; ``hypersnake --version`` prints the version.

Examples
--------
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
from typing import List, Optional, Sequence, Tuple

import numpy as np

from ._core import (
    Chain,
    HypersnakeError,
    LinkStepSettings,
    Scene,
    Trajectory,
    __version__,
    paper_experiment_2d,
    paper_experiment_3d,
    simulate,
)
from .metrics import figures_of_merit, segment_clipping
from .scene_files import load_scene_file

__all__ = ["main", "run_experiment", "compare_whole_body"]

#: The body radius of the whole-body runs of the paper's scenes (the head paths keep further
#: than this from every obstacle).
PAPER_BODY_RADIUS = {"paper-2d": 0.02, "paper-3d": 0.1}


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
    save: bool = False,
) -> List[str]:
    """Simulates, writes ``NAME_snapshots.png`` and ``NAME.gif`` into ``out`` (and with
    ``save`` the trajectory, ``NAME.npz``, also of a run that fails: the steps it completed),
    prints the figures of merit and returns the paths written.

    Examples
    --------
    >>> import hypersnake as hs, tempfile, contextlib, io
    >>> scene, chain, path = hs.paper_experiment_2d()
    >>> with tempfile.TemporaryDirectory() as d, contextlib.redirect_stdout(io.StringIO()):
    ...     files = run_experiment("p", scene, chain, path[:30], d, frames=3)
    >>> [os.path.basename(f) for f in files]
    ['p_snapshots.png', 'p.gif']
    """
    from .plotting import animate, plot_snapshots, snapshot_steps

    os.makedirs(out, exist_ok=True)
    # A bar only on a terminal and only for a run longer than a second.
    progress = {"delay": 1.0, "disable": None, "desc": name, "leave": False}
    # Warm-up: first-call costs (tqdm's import among them) out of the timing.
    simulate(scene, chain, path[: min(len(path), 5)], progress=progress)
    start = time.perf_counter()
    saved = os.path.join(out, f"{name}.npz")
    try:
        result = simulate(scene, chain, path, progress=progress)
    except HypersnakeError as error:
        if save and error.partial is not None:
            attrs = {"name": name, "complete": False, "error": str(error), "steps_requested": len(path)}
            error.partial.save(saved, attrs=attrs)
            print(f"   saved the {error.partial.steps} completed steps of {len(path)} to {saved}")
        raise
    seconds = time.perf_counter() - start
    merit = figures_of_merit(scene, result, seconds)
    print(f"== {name}: {scene.dim}D, {len(scene)} obstacles, {chain.links} links, {result.steps} steps")
    for line in merit.lines():
        print("   " + line)
    written = []
    if save:
        result.save(saved, attrs={"name": name, "complete": True, "figures_of_merit": merit.to_dict()})
        written.append(saved)
    png = os.path.join(out, f"{name}_snapshots.png")
    plot_snapshots(scene, result, snapshot_steps(result.steps, snapshots), path=path, out=png, title=f"{name}: snapshots")
    written.append(png)
    if gif:
        from matplotlib import animation

        gif_path = os.path.join(out, f"{name}.gif")
        motion = animate(scene, result, gif_path, frames=frames, title=name)
        written.append(gif_path)
        if animation.writers.is_available("ffmpeg"):
            mp4_path = os.path.join(out, f"{name}.mp4")
            motion.save(mp4_path, writer=animation.FFMpegWriter(fps=15))
            written.append(mp4_path)
    for path_written in written:
        print(f"   wrote {path_written}")
    return written


def compare_whole_body(
    name: str,
    scene: Scene,
    chain: Chain,
    path: np.ndarray,
    radius: float,
    out: Optional[str] = None,
) -> Tuple[int, float, float]:
    """Runs the experiment twice, with the paper's joints-only rule and in whole-body mode with
    body radius ``radius``, prints how the segments stand to the obstacles in each (by the
    exact segment distances, :func:`segment_clipping`) and returns (steps after which a
    segment of the joints-only body meets an obstacle, the smallest segment-to-obstacle
    distance of the joints-only run, the whole-body run's smallest segment distance minus the
    radius). In 2D with ``out`` given, also writes ``NAME_whole_body.png``: both bodies at the
    step where the most segments of the joints-only body meet an obstacle.

    Examples
    --------
    >>> import hypersnake as hs, contextlib, io
    >>> scene, chain, path = hs.paper_experiment_2d()
    >>> with contextlib.redirect_stdout(io.StringIO()):
    ...     clipping, deepest, gap = compare_whole_body("p", scene, chain, path[:200], 0.02)
    >>> clipping > 0, deepest == 0.0, gap >= -1e-9
    (True, True, True)
    """
    joints = simulate(scene, chain, path)
    clipping, deepest = segment_clipping(scene, joints)
    body_chain = Chain.from_points(chain.positions, settings=LinkStepSettings(body_radius=radius))
    start = time.perf_counter()
    body = simulate(scene, body_chain, path)
    seconds = time.perf_counter() - start
    body_clipping, body_distance = segment_clipping(scene, body)
    gap = body_distance - radius
    per_link = seconds / max(1, body.steps * body.links)
    if out is not None and scene.dim == 2:
        picture = os.path.join(out, f"{name}_whole_body.png")
        _plot_whole_body(scene, joints, body, radius, picture)
        print(f"   wrote {picture}")
    print(f"   joints only (the paper's rule): segments cut into obstacles at {clipping} of {joints.steps} steps")
    print(f"   whole body, radius {radius}: min segment clearance - r = {gap:.3e}, segments inside at {body_clipping} steps, "
          f"links in contact at {int(np.count_nonzero(body.links_in_contact))} steps, {1e6 * per_link:.2f} us per link step")
    return clipping, deepest, gap


def _plot_whole_body(scene: Scene, joints: Trajectory, body: Trajectory, radius: float, out: str) -> None:
    """Both bodies at the step where the most segments of the joints-only one meet an
    obstacle, zoomed there: the paper's rule (red, joints as dots) and the whole body (its
    capsules of the body radius, drawn to scale)."""
    from .plotting import _colours, plot_snapshots

    positions = joints.positions
    starts, ends = positions[1:, :-1].reshape(-1, 2), positions[1:, 1:].reshape(-1, 2)
    meets = scene.segment_meets(starts, ends).reshape(positions.shape[0] - 1, -1)
    step = int(np.argmax(meets.sum(axis=1))) + 1
    first = int(np.argmax(meets[step - 1]))
    centre = 0.5 * (positions[step, first] + positions[step, first + 1])
    figure = plot_snapshots(scene, body, [step], body_radius=radius, figsize=(6.0, 6.0),
                            limits=[centre - 0.6, centre + 0.6], legend=False,
                            title=f"step {step}: the same head path, two clearance rules")
    axes = figure.axes[0]
    (joints_line,) = axes.plot(*positions[step].T, "-o", color="tab:red", ms=3, lw=1.2, zorder=6)
    (body_line,) = axes.plot([], [], color=_colours(1)[0], lw=6, alpha=0.6)
    axes.legend([joints_line, body_line], ["joints only (the paper): segments cut in",
                                           f"whole body, capsules of radius {radius}"],
                loc="upper left", fontsize=8)
    figure.savefig(out, bbox_inches="tight")


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="hypersnake",
        description="Obstacle-avoiding follow-the-leader motion of snake robots and ropes.",
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)

    def common(p: argparse.ArgumentParser) -> None:
        p.add_argument("--out", default="out", help="directory for the figures (default: out)")
        p.add_argument("--frames", type=int, default=60, help="frames of each GIF (default: 60)")
        p.add_argument("--snapshots", type=int, default=8, help="snapshots per figure (default: 8)")
        p.add_argument("--no-gif", action="store_true", help="skip the animations")
        p.add_argument("--save", action="store_true",
                       help="also write each trajectory to OUT/NAME.npz (the completed steps of a run that fails too)")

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

    Examples
    --------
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
                save=args.save,
            )
            if name in PAPER_BODY_RADIUS:
                compare_whole_body(
                    name, scene, chain, path, PAPER_BODY_RADIUS[name], out=args.out
                )
    except HypersnakeError as error:
        print(f"hypersnake: error: {error}", file=sys.stderr)
        return 1
    except OSError as error:
        print(f"hypersnake: error: {error}", file=sys.stderr)
        return 1
    return 0
