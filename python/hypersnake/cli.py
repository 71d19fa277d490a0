"""The ``hypersnake`` command (also ``python -m hypersnake``).

- ``hypersnake paper --out DIR``: runs the paper's 2D and 3D experiments, writes snapshot
  figures (PNG) and an animation (GIF) of each into DIR, and prints the figures of merit.
- ``hypersnake run SCENE.json --out DIR``: the same for a scene file (``-`` reads it from
  standard input).
- ``--save`` also writes each run's trajectory to ``DIR/NAME.npz`` (:meth:`Trajectory.load`
  reads it), the completed steps of a run that fails or is interrupted too; a run longer than a
  second shows a progress bar on a terminal; ``hypersnake --version`` prints the version.

Expected failures (a bad scene file, an impossible motion, a directory that cannot be
written, Ctrl-C) print one line, ``hypersnake: error: ...``, and exit non-zero (1; 2 for bad
arguments; 130 for Ctrl-C).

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
import os
import sys
import time
from typing import TYPE_CHECKING, List, Optional, Sequence, Tuple

if TYPE_CHECKING:
    from typing import NoReturn

import numpy as np

from ._core import (
    MAX_SCENE_FILE_BYTES,
    Chain,
    HypersnakeError,
    LinkStepSettings,
    Scene,
    Trajectory,
    __version__,
    _scene_file_name,
    paper_experiment_2d,
    paper_experiment_3d,
    simulate,
)
from .metrics import figures_of_merit, segment_clipping
from .scene_files import parse_scene_file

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
    ``save`` the trajectory, ``NAME.npz``, also of a run that fails or is interrupted: the steps
    it completed),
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
    # Warm-up: first-call costs (tqdm's import among them) out of the timing. A failure shows
    # again in the run itself, which keeps (and with --save writes) its completed steps.
    try:
        simulate(scene, chain, path[: min(len(path), 5)], progress=progress)
    except HypersnakeError:
        pass
    start = time.perf_counter()
    saved = os.path.join(out, f"{name}.npz")
    try:
        result = simulate(scene, chain, path, progress=progress)
    except (HypersnakeError, KeyboardInterrupt) as error:
        # A failed or interrupted run (`hs.Interrupted` carries its steps too) keeps its work.
        if save and isinstance(getattr(error, "partial", None), Trajectory):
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


class _Parser(argparse.ArgumentParser):
    """argparse, with a usage error on one line (``hypersnake: error: ...``), exit status 2."""

    def error(self, message: str) -> "NoReturn":  # type: ignore[override]
        self.exit(2, f"hypersnake: error: {message} (see hypersnake --help)\n")


def _positive(text: str) -> int:
    """An argument that is a whole number of at least 1."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected at least 1, got {value}")
    return value


def _read_scene(name: str) -> str:
    """The scene file's text, read once (``-``: standard input; a pipe or ``/dev/stdin`` works
    too), at most ``MAX_SCENE_FILE_BYTES``."""
    if name == "-":
        data = sys.stdin.buffer.read(MAX_SCENE_FILE_BYTES + 1)
        name = "standard input"
    else:
        with open(name, "rb") as handle:
            data = handle.read(MAX_SCENE_FILE_BYTES + 1)
    if len(data) > MAX_SCENE_FILE_BYTES:
        raise ValueError(f"scene file: {name} is larger than {MAX_SCENE_FILE_BYTES} bytes, the most a scene file may hold")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as error:
        raise ValueError(f"scene file: {name} is not UTF-8 text (invalid byte at offset {error.start})") from None


def _parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="hypersnake",
        description="Obstacle-avoiding follow-the-leader motion of snake robots and ropes.",
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    def common(p: argparse.ArgumentParser) -> None:
        p.add_argument("--out", default="out", help="directory for the figures (default: out)")
        p.add_argument("--frames", type=_positive, default=60, help="frames of each GIF, at least 1 (default: 60)")
        p.add_argument("--snapshots", type=_positive, default=8, help="snapshots per figure, at least 1 (default: 8)")
        p.add_argument("--no-gif", action="store_true", help="skip the animations")
        p.add_argument("--save", action="store_true",
                       help="also write each trajectory to OUT/NAME.npz (the completed steps of a run that fails or is interrupted too)")

    paper = sub.add_parser("paper", help="run both experiments of the paper (Fig. 3-6)")
    common(paper)
    paper.add_argument("--only", choices=["2d", "3d"], help="run only one of the two")
    run = sub.add_parser("run", help="run a scene file (JSON)")
    run.add_argument("scene", help="the scene file (- for standard input)")
    common(run)
    return parser


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Entry point of the ``hypersnake`` command; returns the exit status (0 on success, 1
    when the scene is invalid or the motion impossible, 130 on Ctrl-C, with one line on
    stderr).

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
            text = _read_scene(args.scene)
            # Mesh files named in the scene file are found next to it.
            folder = None if args.scene == "-" else os.path.dirname(os.path.abspath(args.scene))
            scene, chain, path = parse_scene_file(text, base=folder)
            stem = "scene" if args.scene == "-" else os.path.splitext(os.path.basename(args.scene))[0]
            name = _scene_file_name(text) or stem
            name = "".join(c if c.isalnum() or c in "-_" else "_" for c in str(name))[:100]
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
    except KeyboardInterrupt as error:
        partial = getattr(error, "partial", None)
        step = getattr(error, "step", None)
        done = f" at step {step} ({partial.steps} steps completed)" if isinstance(partial, Trajectory) else ""
        print(f"hypersnake: interrupted{done}", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # The reader of our output went away (`hypersnake paper | head`): nothing to report.
        sys.stderr.close()
        return 1
    except (HypersnakeError, OSError, ValueError, MemoryError, ImportError) as error:
        message = " ".join(str(error).split()) or type(error).__name__
        print(f"hypersnake: error: {message}", file=sys.stderr)
        return 1
    return 0
