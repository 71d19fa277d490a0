"""Pictures of a simulation, in the style of the paper's figures (matplotlib).

- :func:`plot_snapshots`: the body at chosen steps over the obstacles and the head path
  (2D: the paper's Fig. 3-4; 3D: Fig. 5-6);
- :func:`animate`: the whole motion as a :class:`matplotlib.animation.FuncAnimation`, with a
  camera that follows the body; written as GIF (Pillow), MP4 (where ffmpeg is installed) or
  HTML, or shown in a notebook with ``to_jshtml()``;
- :func:`plot_reach`: a fixed-base arm (:class:`FixedBaseChain`) at its poses for a sequence of
  targets;
- :func:`obstacle_outline` (2D) and :func:`obstacle_surface` (3D): what every obstacle is drawn
  from, :meth:`Obstacle.boundary` (parry's tessellations of its shapes, the paper's
  parametric superquadrics).

Every function takes ``ax=`` to draw into an axes of your own figure (a 3D axes in 3D), and
``body_radius=`` to draw each link as the capsule it is in whole-body mode. Axes are fitted to
the body and what is near it, not to the whole scene. Figures made here use
:class:`matplotlib.figure.Figure` on an Agg canvas, so no global backend is touched and no
display is needed.

Examples
--------
>>> import hypersnake as hs
>>> scene, chain, path = hs.paper_experiment_2d()
>>> fig = hs.plot_snapshots(scene, hs.simulate(scene, chain, path[:80]))
>>> len(fig.axes)
1
"""

from __future__ import annotations

import inspect
import os
from typing import Any, List, Optional, Sequence, Tuple, Union

import numpy as np
from matplotlib.animation import FuncAnimation
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import PatchCollection
from matplotlib.figure import Figure
from matplotlib.patches import Polygon as PolygonPatch
from numpy.typing import ArrayLike, NDArray

from ._core import Capsule, Obstacle, Scene, Trajectory

__all__ = [
    "animate",
    "obstacle_outline",
    "obstacle_surface",
    "plot_reach",
    "plot_snapshots",
    "snapshot_steps",
]

PathLike = Union[str, "os.PathLike[str]"]

#: Obstacles: fill, edge and (3D) opacity.
OBSTACLE_FACE, OBSTACLE_EDGE, OBSTACLE_ALPHA = "0.72", "0.35", 0.35


def snapshot_steps(steps: int, count: int = 8) -> NDArray[np.int64]:
    """``count`` steps spread evenly from 0 to ``steps`` (the paper shows 8 snapshots).

    Examples
    --------
    >>> snapshot_steps(540).tolist()
    [0, 77, 154, 231, 309, 386, 463, 540]
    """
    # No more samples than there are steps: a huge count must not allocate a huge array.
    return np.unique(np.linspace(0, steps, min(max(1, count), steps + 1)).round().astype(np.int64))


def obstacle_outline(obstacle: Obstacle, samples: int = 256) -> NDArray[np.float64]:
    """The boundary of a 2D obstacle as a closed polygon's vertices, shape (m, 2)
    (:meth:`Obstacle.boundary`): a superellipse from its parametric form, a disc or a capsule
    as parry tessellates it with ``samples`` points a turn, a rectangle's corners, a convex
    polygon's hull, a simple polygon's vertices.

    Examples
    --------
    >>> import hypersnake as hs
    >>> outline = obstacle_outline(hs.Capsule([0, 0], [2, 0], 0.5), 64)
    >>> bool(np.allclose(hs.Capsule([0, 0], [2, 0], 0.5).gauge(outline), 1))
    True
    """
    if obstacle.dim != 2:
        raise ValueError(f"obstacle: expected a 2D obstacle, got a {obstacle.dim}D one")
    outline: NDArray[np.float64] = obstacle.boundary(samples)
    return outline


def obstacle_surface(
    obstacle: Obstacle, samples: int = 32
) -> Tuple[NDArray[np.float64], NDArray[np.int64]]:
    """The surface of a 3D obstacle as ``(vertices (n, 3), triangles (m, 3))``, for
    ``plot_trisurf`` (:meth:`Obstacle.boundary`): superellipsoids from their parametric form,
    balls, capsules, cylinders and boxes as parry tessellates them (``samples`` points a turn),
    a polytope's convex hull (parry's), a mesh's own triangles.

    Examples
    --------
    >>> import hypersnake as hs
    >>> rod = hs.Cylinder([0, 0, 0], [0, 0, 2], 0.5)
    >>> vertices, triangles = obstacle_surface(rod, 16)
    >>> bool(np.allclose(rod.gauge(vertices), 1)), triangles.shape[1]
    (True, 3)
    """
    if obstacle.dim != 3:
        raise ValueError(f"obstacle: expected a 3D obstacle, got a {obstacle.dim}D one")
    vertices, triangles = obstacle.boundary(samples)
    return vertices, triangles


def _colours(count: int) -> List[Any]:
    from matplotlib import colormaps

    cmap = colormaps["viridis"]
    return [cmap(x) for x in np.linspace(0.0, 0.9, max(count, 1))]


def _supports_clip(function: Any) -> bool:
    """Whether a 3D plotting method takes ``axlim_clip`` (matplotlib 3.10 and later)."""
    try:
        return "axlim_clip" in inspect.signature(function).parameters
    except (TypeError, ValueError):
        return False


def _clip(ax: Any, name: str) -> dict:
    return {"axlim_clip": True} if _supports_clip(getattr(ax, name)) else {}


def _draw_scene(ax: Any, scene: Scene, samples: int) -> None:
    for obstacle in scene.obstacles:
        if scene.dim == 2:
            outline = obstacle_outline(obstacle, samples)
            ax.fill(outline[:, 0], outline[:, 1], facecolor=OBSTACLE_FACE, edgecolor=OBSTACLE_EDGE,
                    linewidth=1.0, zorder=1)
        else:
            vertices, triangles = obstacle_surface(obstacle, samples)
            ax.plot_trisurf(vertices[:, 0], vertices[:, 1], vertices[:, 2], triangles=triangles,
                            color="tab:gray", alpha=OBSTACLE_ALPHA, linewidth=0, shade=True,
                            **_clip(ax, "plot_trisurf"))


def _capsules(body: NDArray[np.float64], radius: float, samples: int) -> List[NDArray[np.float64]]:
    """Each link of ``body`` as the capsule of ``radius`` round it: 2D outlines, or 3D
    triangles (k, 3, 3) (parry's tessellation, :meth:`Obstacle.boundary`)."""
    shapes = []
    for a, b in zip(body[:-1], body[1:]):
        boundary = Capsule(a, b, radius).boundary(samples)
        if body.shape[1] == 2:
            shapes.append(boundary)
        else:
            vertices, triangles = boundary
            shapes.append(vertices[triangles])
    return shapes


class _Body:
    """The artists of one body (a polyline with its joints, and its capsules when the body
    has a radius), redrawn in place for each frame of an animation."""

    def __init__(self, ax: Any, dim: int, colour: Any, radius: float, label: Optional[str],
                 markersize: float = 2.2, linewidth: float = 1.6, zorder: int = 3) -> None:
        self.ax, self.dim, self.colour, self.radius = ax, dim, colour, radius
        empty: List[List[float]] = [[] for _ in range(dim)]
        (self.line,) = ax.plot(*empty, "-o", color=colour, markersize=markersize, linewidth=linewidth,
                               label=label, zorder=zorder, **(_clip(ax, "plot") if dim == 3 else {}))
        self.solid: Any = None
        self.zorder = zorder

    def show(self, body: NDArray[np.float64]) -> None:
        if self.dim == 2:
            self.line.set_data(body[:, 0], body[:, 1])
        else:
            self.line.set_data_3d(body[:, 0], body[:, 1], body[:, 2])
        if self.radius <= 0:
            return
        if self.solid is not None:
            self.solid.remove()
        if self.dim == 2:
            patches = [PolygonPatch(outline, closed=True) for outline in _capsules(body, self.radius, 24)]
            self.solid = PatchCollection(patches, facecolor=self.colour, edgecolor="none", alpha=0.45,
                                         zorder=self.zorder - 1)
            self.ax.add_collection(self.solid)
        else:
            from mpl_toolkits.mplot3d.art3d import Poly3DCollection

            faces = np.concatenate(_capsules(body, self.radius, 8))
            self.solid = Poly3DCollection(faces, facecolor=self.colour, edgecolor="none", alpha=0.6,
                                          **_clip(self.ax, "plot"))
            self.ax.add_collection3d(self.solid)


def _box(points: NDArray[np.float64], pad: float) -> NDArray[np.float64]:
    """``[lower, upper]`` of ``points`` (any shape (..., dim)), widened by ``pad`` plus 5% of
    the largest extent on every side."""
    flat = points.reshape(-1, points.shape[-1])
    lo, hi = flat.min(axis=0), flat.max(axis=0)
    margin = pad + 0.05 * float(np.max(hi - lo))
    return np.stack([lo - margin, hi + margin])


def _neighbourhood(points: NDArray[np.float64], scene: Scene, pad: float) -> NDArray[np.float64]:
    """The box of ``points`` (:func:`_box`), grown to hold every obstacle that reaches into
    it, so that what the body passes is drawn whole and the rest of the scene is left out."""
    view = _box(points, pad)
    for obstacle in scene.obstacles:
        bounds = obstacle.bounds
        if np.all(bounds[0] <= view[1]) and np.all(bounds[1] >= view[0]):
            view = np.stack([np.minimum(view[0], bounds[0]), np.maximum(view[1], bounds[1])])
    return view


def _apply_limits(ax: Any, limits: NDArray[np.float64]) -> None:
    limits = np.asarray(limits, dtype=np.float64)
    ax.set_xlim(limits[0, 0], limits[1, 0])
    ax.set_ylim(limits[0, 1], limits[1, 1])
    if limits.shape[1] == 3:
        ax.set_zlim(limits[0, 2], limits[1, 2])
    ax.set_aspect("equal")


def _axes(ax: Any, dim: int, figsize: Tuple[float, float], dpi: int) -> Any:
    """``ax``, checked for the dimension, or a new axes on a new Agg figure."""
    if ax is not None:
        is_3d = getattr(ax, "name", "") == "3d"
        if is_3d != (dim == 3):
            raise ValueError(f"ax: a {dim}D picture needs {'a 3D' if dim == 3 else 'a 2D'} axes")
        return ax
    fig = Figure(figsize=figsize, dpi=dpi)
    FigureCanvasAgg(fig)
    return fig.add_subplot(1, 1, 1, projection="3d" if dim == 3 else None)


def _finish(ax: Any, dim: int, title: Optional[str], legend: bool) -> None:
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    if dim == 3:
        ax.set_zlabel("z")
        ax.view_init(elev=24, azim=-58)
    else:
        ax.grid(True, alpha=0.25)
    if legend:
        ax.legend(loc="best", fontsize=7, ncol=2)
    if title:
        ax.set_title(title)


def plot_snapshots(
    scene: Scene,
    result: Trajectory,
    steps: Optional[Union[Sequence[int], NDArray[np.integer[Any]]]] = None,
    *,
    path: Optional[ArrayLike] = None,
    body_radius: float = 0.0,
    ax: Any = None,
    limits: Optional[ArrayLike] = None,
    out: Optional[PathLike] = None,
    title: Optional[str] = None,
    legend: bool = True,
    figsize: Optional[Tuple[float, float]] = None,
    dpi: int = 120,
) -> Figure:
    """The body at chosen steps, the head path and the obstacles (the paper's Fig. 3-6).

    Parameters
    ----------
    scene : Scene
        The obstacles, drawn filled (2D) or as surfaces (3D).
    result : Trajectory
        The simulation.
    steps : sequence of int, optional
        The steps to show (0 is the start); default 8 spread evenly.
    path : array_like, optional
        The head path to draw dashed, shape (k, dim); default the head's positions.
    body_radius : float
        Draws each link as a capsule of this radius (whole-body mode); 0 draws lines.
    ax : matplotlib axes, optional
        Draws into this axes (a 3D axes for a 3D scene) instead of a new figure.
    limits : array_like, optional
        ``[lower, upper]`` corners of the view, shape (2, dim); default: fitted to the bodies
        shown, the head path and the obstacles that reach into their box.
    out : path-like, optional
        Writes the figure there (PNG, or any format matplotlib knows).
    title : str, optional
    legend : bool
        Whether to add a legend of the steps.
    figsize : (float, float), optional
    dpi : int

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn on.

    Examples
    --------
    >>> import hypersnake as hs, tempfile, os
    >>> scene, chain, path = hs.paper_experiment_3d()
    >>> result = hs.simulate(scene, chain, path[:40])
    >>> with tempfile.TemporaryDirectory() as d:
    ...     _ = hs.plot_snapshots(scene, result, [0, 20, 40], out=os.path.join(d, "s.png"))
    ...     os.path.getsize(os.path.join(d, "s.png")) > 0
    True
    """
    positions = result.positions
    dim = positions.shape[-1]
    chosen = snapshot_steps(result.steps) if steps is None else np.asarray(list(steps), dtype=np.int64)
    if chosen.size == 0 or np.any(chosen < 0) or np.any(chosen > result.steps):
        raise ValueError(f"steps: expected step numbers in [0, {result.steps}], got {chosen.tolist()}")
    head_path = positions[:, 0, :] if path is None else np.asarray(path, dtype=np.float64)
    if limits is None:
        view = _neighbourhood(np.concatenate([positions[chosen].reshape(-1, dim), head_path]), scene, body_radius)
    else:
        view = np.asarray(limits, dtype=np.float64)
    if figsize is None:
        width, height = (view[1] - view[0])[:2]
        aspect = float(np.clip(height / max(width, 1e-12), 0.3, 1.5)) if dim == 2 else 0.85
        figsize = (10.0, 10.0 * aspect + 1.0) if dim == 2 else (9.0, 8.0)
    ax = _axes(ax, dim, figsize, dpi)
    _draw_scene(ax, scene, 128 if dim == 2 else 40)
    ax.plot(*[head_path[:, i] for i in range(dim)], "--", color="0.25", linewidth=1.0, label="head path",
            zorder=2, **(_clip(ax, "plot") if dim == 3 else {}))
    for colour, k in zip(_colours(len(chosen)), chosen):
        _Body(ax, dim, colour, body_radius, f"step {k}").show(positions[k])
    _apply_limits(ax, view)
    _finish(ax, dim, title, legend)
    fig = ax.figure
    if out is not None:
        fig.savefig(os.fspath(out), bbox_inches="tight")
    return fig


def plot_reach(
    scene: Scene,
    poses: ArrayLike,
    targets: ArrayLike,
    *,
    reached: Optional[Sequence[bool]] = None,
    body_radius: float = 0.0,
    ax: Any = None,
    limits: Optional[ArrayLike] = None,
    out: Optional[PathLike] = None,
    title: Optional[str] = None,
    figsize: Optional[Tuple[float, float]] = None,
    dpi: int = 120,
) -> Figure:
    """A fixed-base arm at its poses for a sequence of targets, over the obstacles.

    Each pose is coloured in sequence, its target a cross of the same colour (an open circle
    where ``reached`` says it was missed); the base (the poses' last joint) is a black square.

    Parameters
    ----------
    scene : Scene
    poses : array_like
        Shape (k, links + 1, dim), head first, as :meth:`FixedBaseChain.reach_path` returns.
    targets : array_like
        Shape (k, dim).
    reached : sequence of bool, optional
        Which targets were reached (default: all).
    body_radius : float
        Draws each link as a capsule of this radius; 0 draws lines.
    ax : matplotlib axes, optional
        Draws into this axes instead of a new figure.
    limits : array_like, optional
        ``[lower, upper]`` of the view, shape (2, dim); default fitted to the poses and targets.
    out : path-like, optional
        Writes the figure there.
    title : str, optional
    figsize : (float, float), optional
    dpi : int

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> import hypersnake as hs
    >>> arm = hs.FixedBaseChain(hs.Chain.straight([0, 2], [0, -1], 2.0, 4))
    >>> poses, reports = arm.reach_path(hs.Scene([], dim=2), [[1, 1], [-1, 1]])
    >>> len(hs.plot_reach(hs.Scene([], dim=2), poses, [[1, 1], [-1, 1]]).axes)
    1
    """
    poses = np.asarray(poses, dtype=np.float64)
    targets = np.asarray(targets, dtype=np.float64)
    if poses.ndim != 3 or targets.shape != (poses.shape[0], poses.shape[2]):
        raise ValueError(
            f"poses, targets: expected shapes (k, links + 1, dim) and (k, dim), got {poses.shape} and {targets.shape}"
        )
    hits = [True] * len(poses) if reached is None else [bool(r) for r in reached]
    if len(hits) != len(poses):
        raise ValueError(f"reached: expected {len(poses)} flags, got {len(hits)}")
    dim = poses.shape[2]
    if limits is None:
        view = _neighbourhood(np.concatenate([poses.reshape(-1, dim), targets]), scene, body_radius)
    else:
        view = np.asarray(limits, dtype=np.float64)
    width, height = (view[1] - view[0])[:2]
    aspect = float(np.clip(height / max(width, 1e-12), 0.3, 1.5)) if dim == 2 else 0.9
    ax = _axes(ax, dim, figsize or (8.0, 8.0 * aspect + 0.6), dpi)
    _draw_scene(ax, scene, 128 if dim == 2 else 40)
    for k, (colour, pose, target, hit) in enumerate(zip(_colours(len(poses)), poses, targets, hits)):
        _Body(ax, dim, colour, body_radius, f"target {k + 1}", markersize=2.5, linewidth=1.8).show(pose)
        point = [[t] for t in target]
        if hit:
            ax.scatter(*point, color=colour, marker="x", s=60, linewidths=2, zorder=5)
        else:
            ax.scatter(*point, edgecolors=[colour], facecolors="none", marker="o", s=60, linewidths=2, zorder=5)
    ax.scatter(*[[b] for b in poses[-1, -1]], color="black", marker="s", s=50, zorder=6, label="base")
    _apply_limits(ax, view)
    _finish(ax, dim, title, legend=True)
    fig = ax.figure
    if out is not None:
        fig.savefig(os.fspath(out), bbox_inches="tight")
    return fig


def _smooth(values: NDArray[np.float64], window: int) -> NDArray[np.float64]:
    """A moving average of ``values`` (frames, ...) over ``window`` frames, ends held."""
    kernel = np.ones(window) / window
    padded = np.pad(values, [(window // 2, window // 2)] + [(0, 0)] * (values.ndim - 1), mode="edge")
    flat = padded.reshape(len(padded), -1)
    smooth = np.stack([np.convolve(flat[:, i], kernel, mode="valid") for i in range(flat.shape[1])], axis=1)
    return smooth.reshape(values.shape)


def _camera(positions: NDArray[np.float64], chosen: NDArray[np.int64], pad: float) -> NDArray[np.float64]:
    """The view of each frame, shape (frames, 2, dim): a cube centred on the body, as wide as
    the body's largest extent over the neighbouring frames (so that the body stays inside),
    centre and width smoothed over those frames so that the camera glides."""
    bodies = positions[chosen]
    lo, hi = bodies.min(axis=1), bodies.max(axis=1)
    window = max(1, len(chosen) // 10) | 1
    extent = np.max(hi - lo, axis=1)
    padded = np.pad(extent, window // 2, mode="edge")
    widest = np.array([padded[k : k + window].max() for k in range(len(extent))])
    half = 0.5 * 1.15 * _smooth(widest, window) + pad
    centres = _smooth(0.5 * (lo + hi), window)
    return np.stack([centres - half[:, None], centres + half[:, None]], axis=1)


def animate(
    scene: Scene,
    result: Trajectory,
    out: Optional[PathLike] = None,
    *,
    frames: int = 60,
    fps: int = 15,
    body_radius: float = 0.0,
    follow: bool = True,
    trail: bool = True,
    ax: Any = None,
    title: Optional[str] = None,
    dpi: int = 90,
) -> FuncAnimation:
    """The motion as a :class:`~matplotlib.animation.FuncAnimation` of ``frames`` frames
    spread over the steps, written to ``out`` when given.

    The obstacles are drawn once and the body (and the trail of its tail) redrawn per frame;
    with ``follow`` the camera follows the body (a box of the body's largest extent, centred on
    it), else the view holds the whole motion. In a notebook, show it with
    ``IPython.display.HTML(animation.to_jshtml())``.

    Parameters
    ----------
    scene : Scene
    result : Trajectory
    out : path-like, optional
        ``.gif`` (Pillow), ``.mp4`` (needs ffmpeg on the PATH) or ``.html`` (a standalone page
        with the frames and player controls).
    frames : int
        Frames, spread evenly from step 0 to the last (at least 2).
    fps : int
        Frames per second.
    body_radius : float
        Draws each link as a capsule of this radius; 0 draws lines.
    follow : bool
        Whether the camera follows the body.
    trail : bool
        Whether to draw the path the tail has taken so far.
    ax : matplotlib axes, optional
        Draws into this axes (its figure is animated) instead of a new figure.
    title : str, optional
        Shown with the step number of each frame.
    dpi : int

    Returns
    -------
    matplotlib.animation.FuncAnimation

    Raises
    ------
    ValueError
        For an ``out`` of another kind.
    RuntimeError
        For ``.mp4`` without ffmpeg.

    Examples
    --------
    >>> import hypersnake as hs, tempfile, os
    >>> scene, chain, path = hs.paper_experiment_2d()
    >>> result = hs.simulate(scene, chain, path[:60])
    >>> with tempfile.TemporaryDirectory() as d:
    ...     _ = hs.animate(scene, result, os.path.join(d, "a.gif"), frames=5)
    ...     open(os.path.join(d, "a.gif"), "rb").read(6)
    b'GIF89a'
    """
    from matplotlib import animation

    positions = result.positions
    dim = positions.shape[-1]
    kind = os.path.splitext(os.fspath(out))[1].lower() if out is not None else None
    if kind not in (None, ".gif", ".mp4", ".html"):
        raise ValueError(f"out: expected a .gif, .mp4 or .html file, got {os.fspath(out)!r}")  # type: ignore[arg-type]
    if kind == ".mp4" and not animation.writers.is_available("ffmpeg"):
        raise RuntimeError("out: an .mp4 needs ffmpeg on the PATH (or write a .gif)")
    # No more frames than there are steps (`frames=10**9` must not allocate gigabytes).
    chosen = np.unique(np.linspace(0, result.steps, max(2, min(frames, result.steps + 1))).round().astype(np.int64))
    if follow:
        views = _camera(positions, chosen, body_radius)
    else:
        views = np.repeat(_box(positions, body_radius)[None], len(chosen), axis=0)
    ax = _axes(ax, dim, (6.0, 5.6) if dim == 2 else (7.0, 7.0), dpi)
    fig = ax.figure
    _draw_scene(ax, scene, 96 if dim == 2 else 20)
    head = positions[:, 0, :]
    ax.plot(*[head[:, i] for i in range(dim)], "--", color="0.6", linewidth=0.8,
            **(_clip(ax, "plot") if dim == 3 else {}))
    empty: List[List[float]] = [[] for _ in range(dim)]
    (trace,) = ax.plot(*empty, "-", color="tab:orange", linewidth=0.8, alpha=0.7,
                       **(_clip(ax, "plot") if dim == 3 else {}))
    body = _Body(ax, dim, "tab:blue", body_radius, None, markersize=2.5 if dim == 2 else 3.0,
                 linewidth=1.8 if dim == 2 else 2.6, zorder=4)
    _finish(ax, dim, None, legend=False)
    label = ax.set_title(title or "")

    def draw(frame: int) -> List[Any]:
        k = int(chosen[frame])
        body.show(positions[k])
        if trail:
            tail = positions[: k + 1, -1, :]
            if dim == 2:
                trace.set_data(tail[:, 0], tail[:, 1])
            else:
                trace.set_data_3d(tail[:, 0], tail[:, 1], tail[:, 2])
        _apply_limits(ax, views[frame])
        label.set_text(f"{title + ': ' if title else ''}step {k} of {result.steps}")
        return [body.line, trace, label]

    motion = FuncAnimation(fig, draw, frames=len(chosen), interval=1000 / max(fps, 1), blit=False)
    if kind == ".gif":
        motion.save(os.fspath(out), writer=animation.PillowWriter(fps=fps), dpi=dpi)  # type: ignore[arg-type]
    elif kind == ".mp4":
        motion.save(os.fspath(out), writer=animation.FFMpegWriter(fps=fps), dpi=dpi)  # type: ignore[arg-type]
    elif kind == ".html":
        with open(os.fspath(out), "w", encoding="utf-8") as handle:  # type: ignore[arg-type]
            handle.write(motion.to_jshtml(fps=fps))
    return motion
