"""Pictures of a simulation, in the style of the paper's figures (matplotlib, Agg).

- :func:`plot_snapshots`: 2D (Fig. 3-4): the obstacles filled, the head path, and the body at
  chosen steps in a colour sequence; 3D (Fig. 5-6): the obstacles' surfaces and the bodies.
- :func:`obstacle_outline` (2D) and :func:`obstacle_surface` (3D): the points every obstacle
  shape is drawn from (superquadrics parametric, balls, capsules and cylinders as surfaces of
  revolution, boxes, polygons, convex polytopes and meshes as polygons / triangles).
- :func:`animate`: the whole motion as a GIF (Pillow).
- :func:`plot_reach`: a fixed-base arm (:class:`FixedBaseChain`) at its poses for a sequence
  of targets, with the base and the targets marked.

Figures are made with :class:`matplotlib.figure.Figure` and drawn on an Agg canvas, so no
global backend is touched and no display is needed.

>>> import hypersnake as hs
>>> scene, chain, path = hs.paper_experiment_2d()
>>> fig = hs.plot_snapshots(scene, hs.simulate(scene, chain, path[:80]))
>>> len(fig.axes)
1
"""

from __future__ import annotations

import os
from typing import Any, Optional, Sequence, Union

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from numpy.typing import ArrayLike, NDArray

from ._core import (
    Ball,
    Capsule,
    ConvexPolytope,
    Cuboid,
    Cylinder,
    Obstacle,
    Polygon,
    Scene,
    Superellipse,
    Superellipsoid,
    Trajectory,
    TriangleMesh,
)

__all__ = [
    "animate",
    "obstacle_outline",
    "obstacle_surface",
    "plot_reach",
    "plot_snapshots",
    "snapshot_steps",
    "superellipse_boundary",
    "superellipsoid_surface",
]

PathLike = Union[str, "os.PathLike[str]"]


def _signed_power(values: NDArray[np.float64], exponent: float) -> NDArray[np.float64]:
    return np.sign(values) * np.abs(values) ** exponent


def superellipse_boundary(obstacle: Superellipse, samples: int = 256) -> NDArray[np.float64]:
    """Points on a superellipse's boundary, shape (samples, 2), from the parametric form
    ``x = a1 sgn(cos t)|cos t|^eps``, ``y = a2 sgn(sin t)|sin t|^eps``, posed in the world.

    >>> import hypersnake as hs
    >>> points = superellipse_boundary(hs.Superellipse([1, 0], [2, 1], 0.5), 64)
    >>> points.shape, bool(np.allclose(hs.Superellipse([1, 0], [2, 1], 0.5).gauge(points), 1))
    ((64, 2), True)
    """
    t = np.linspace(0.0, 2.0 * np.pi, samples, endpoint=False)
    a1, a2 = obstacle.semi_axes
    eps = obstacle.exponent
    local = np.stack([a1 * _signed_power(np.cos(t), eps), a2 * _signed_power(np.sin(t), eps)], axis=1)
    return local @ obstacle.rotation_matrix.T + obstacle.centre


def superellipsoid_surface(
    obstacle: Superellipsoid, samples: int = 32
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Grids ``(X, Y, Z)`` of shape (samples, 2 * samples) on a superellipsoid's surface,
    from ``x = a1 c(eta)^eps2 c(w)^eps1``, ``y = a2 c(eta)^eps2 s(w)^eps1``,
    ``z = a3 s(eta)^eps2`` (signed powers), posed in the world.

    >>> import hypersnake as hs
    >>> body = hs.Superellipsoid([0, 0, 1], [1, 2, 3], [0.5, 0.3])
    >>> X, Y, Z = superellipsoid_surface(body, 16)
    >>> bool(np.allclose(body.gauge(np.stack([X.ravel(), Y.ravel(), Z.ravel()], 1)), 1))
    True
    """
    eta = np.linspace(-np.pi / 2, np.pi / 2, samples)[:, None]
    omega = np.linspace(-np.pi, np.pi, 2 * samples)[None, :]
    a1, a2, a3 = obstacle.semi_axes
    eps1, eps2 = obstacle.exponents
    ce = _signed_power(np.cos(eta), eps2)
    x = a1 * ce * _signed_power(np.cos(omega), eps1)
    y = a2 * ce * _signed_power(np.sin(omega), eps1)
    z = np.broadcast_to(a3 * _signed_power(np.sin(eta), eps2), x.shape)
    local = np.stack([x, y, z], axis=-1)
    world = local @ obstacle.rotation_matrix.T + obstacle.centre
    return world[..., 0], world[..., 1], world[..., 2]


def snapshot_steps(steps: int, count: int = 8) -> NDArray[np.int64]:
    """``count`` steps spread evenly from 0 to ``steps`` (the paper shows 8 snapshots).

    >>> snapshot_steps(540).tolist()
    [0, 77, 154, 231, 309, 386, 463, 540]
    """
    # No more samples than there are steps: a huge count must not allocate a huge array.
    return np.unique(np.linspace(0, steps, min(max(1, count), steps + 1)).round().astype(np.int64))


def _colours(count: int) -> list[Any]:
    from matplotlib import colormaps

    cmap = colormaps["viridis"]
    return [cmap(x) for x in np.linspace(0.0, 0.9, max(count, 1))]


def _hull_2d(points: NDArray[np.float64]) -> NDArray[np.float64]:
    """The convex hull of 2D points, counter-clockwise (Andrew's monotone chain)."""
    unique = np.unique(np.asarray(points, dtype=np.float64), axis=0)
    if len(unique) < 3:
        return unique

    def half(ordered: NDArray[np.float64]) -> list[NDArray[np.float64]]:
        chain: list[NDArray[np.float64]] = []
        for p in ordered:
            while len(chain) >= 2:
                a, b = chain[-2], chain[-1]
                if (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]) > 0:
                    break
                chain.pop()
            chain.append(p)
        return chain

    lower = half(unique)
    upper = half(unique[::-1])
    return np.array(lower[:-1] + upper[:-1])


def _hull_3d(points: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """The convex hull of 3D points as (vertices, outward triangles): each plane through three
    points with every point on one side is a facet, whose points are fanned in angular order.
    Cubic in the number of points: for the few points of a drawn polytope."""
    pts = np.unique(np.asarray(points, dtype=np.float64), axis=0)
    n = len(pts)
    centre = pts.mean(axis=0)
    scale = float(np.max(np.abs(pts - centre))) or 1.0
    tol = 1e-9 * scale
    planes: list[tuple[NDArray[np.float64], float]] = []
    triangles: list[list[int]] = []
    for i in range(n):
        for j in range(i + 1, n):
            for k in range(j + 1, n):
                normal = np.cross(pts[j] - pts[i], pts[k] - pts[i])
                length = float(np.linalg.norm(normal))
                if length <= 1e-12 * scale * scale:
                    continue
                normal = normal / length
                offset = float(normal @ pts[i])
                side = pts @ normal - offset
                if np.all(side <= tol):
                    pass
                elif np.all(side >= -tol):
                    normal, offset, side = -normal, -offset, -side
                else:
                    continue
                if any(abs(offset - o) <= tol and float(normal @ m) > 1 - 1e-9 for m, o in planes):
                    continue
                planes.append((normal, offset))
                on = np.flatnonzero(np.abs(side) <= tol)
                face = pts[on]
                middle = face.mean(axis=0)
                u = face[0] - middle
                u = u / np.linalg.norm(u)
                v = np.cross(normal, u)
                order = on[np.argsort(np.arctan2((face - middle) @ v, (face - middle) @ u))]
                for a, b in zip(order[1:-1], order[2:]):
                    triangles.append([int(order[0]), int(a), int(b)])
    return pts, np.asarray(triangles, dtype=np.int64).reshape(-1, 3)


def obstacle_outline(obstacle: Obstacle, samples: int = 256) -> NDArray[np.float64]:
    """The boundary of a 2D obstacle as a closed polygon's vertices, shape (m, 2): a
    superellipse from its parametric form, a disc or a capsule (stadium) sampled by angle, a
    rectangle's corners, a convex polygon's hull, a simple polygon's vertices; any other convex shape from its surface points
    over ``samples`` directions.

    >>> import hypersnake as hs
    >>> outline = obstacle_outline(hs.Capsule([0, 0], [2, 0], 0.5), 64)
    >>> bool(np.allclose(hs.Capsule([0, 0], [2, 0], 0.5).gauge(outline), 1))
    True
    >>> obstacle_outline(hs.Cuboid([0, 0], [2.0, 1.0])).tolist()
    [[-2.0, -1.0], [2.0, -1.0], [2.0, 1.0], [-2.0, 1.0]]
    """
    if obstacle.dim != 2:
        raise ValueError(f"obstacle: expected a 2D obstacle, got a {obstacle.dim}D one")
    if isinstance(obstacle, Superellipse):
        return superellipse_boundary(obstacle, samples)
    if isinstance(obstacle, Cuboid):
        return obstacle.corners
    if isinstance(obstacle, ConvexPolytope):
        return _hull_2d(obstacle.points)
    if isinstance(obstacle, Polygon):
        return obstacle.vertices
    if isinstance(obstacle, Capsule):
        axis = obstacle.end - obstacle.start
        angle = float(np.arctan2(axis[1], axis[0])) if np.any(axis) else 0.0
        half = max(samples // 2, 4)
        t = np.linspace(-np.pi / 2, np.pi / 2, half)
        arc = np.stack([np.cos(t), np.sin(t)], axis=1) * obstacle.radius
        turn = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
        return np.concatenate([obstacle.end + arc @ turn.T, obstacle.start - arc @ turn.T])
    t = np.linspace(0.0, 2.0 * np.pi, samples, endpoint=False)
    return obstacle.surface_points(np.stack([np.cos(t), np.sin(t)], axis=1))


def _revolution(
    start: NDArray[np.float64], end: NDArray[np.float64], profile: NDArray[np.float64], samples: int
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Grids of the surface swept by ``profile`` (rows ``(height along the axis, radius)``,
    heights from ``start``) turned about the axis from ``start`` to ``end``."""
    axis = end - start
    length = float(np.linalg.norm(axis))
    w = axis / length if length > 0 else np.array([0.0, 0.0, 1.0])
    helper = np.array([1.0, 0.0, 0.0]) if abs(w[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    u = np.cross(w, helper)
    u /= np.linalg.norm(u)
    v = np.cross(w, u)
    phi = np.linspace(0.0, 2.0 * np.pi, 2 * samples)[None, :, None]
    height = profile[:, 0][:, None, None]
    radius = profile[:, 1][:, None, None]
    world = start + height * w + radius * (np.cos(phi) * u + np.sin(phi) * v)
    return world[..., 0], world[..., 1], world[..., 2]


def obstacle_surface(
    obstacle: Obstacle, samples: int = 32
) -> Union[
    tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]],
    tuple[NDArray[np.float64], NDArray[np.int64]],
]:
    """What a 3D obstacle is drawn from: grids ``(X, Y, Z)`` (for ``plot_surface``) of a
    superellipsoid, ball, capsule or cylinder, or ``(vertices, triangles)`` (for
    ``plot_trisurf`` / ``Poly3DCollection``) of a box, a convex polyhedron (its hull) or a
    triangle mesh.

    >>> import hypersnake as hs
    >>> rod = hs.Cylinder([0, 0, 0], [0, 0, 2], 0.5)
    >>> X, Y, Z = obstacle_surface(rod, 16)
    >>> bool(np.allclose(rod.gauge(np.stack([X.ravel(), Y.ravel(), Z.ravel()], 1)), 1))
    True
    >>> vertices, triangles = obstacle_surface(hs.Cuboid([0, 0, 0], [1, 1, 1]))
    >>> vertices.shape, triangles.shape
    ((8, 3), (12, 3))
    """
    if obstacle.dim != 3:
        raise ValueError(f"obstacle: expected a 3D obstacle, got a {obstacle.dim}D one")
    if isinstance(obstacle, Superellipsoid):
        return superellipsoid_surface(obstacle, samples)
    if isinstance(obstacle, TriangleMesh):
        return obstacle.vertices, obstacle.triangles
    if isinstance(obstacle, Cuboid):
        return _hull_3d(obstacle.corners)
    if isinstance(obstacle, ConvexPolytope):
        return _hull_3d(obstacle.points)
    if isinstance(obstacle, (Capsule, Cylinder, Ball)):
        if isinstance(obstacle, Ball):
            start = end = obstacle.centre
        else:
            start, end = obstacle.start, obstacle.end
        r = obstacle.radius
        length = float(np.linalg.norm(end - start))
        if isinstance(obstacle, Cylinder):
            profile = np.array([[0.0, 0.0], [0.0, r], [length, r], [length, 0.0]])
        else:
            t = np.linspace(-np.pi / 2, 0.0, max(samples // 2, 3))
            cap = np.stack([r * np.sin(t), r * np.cos(t)], axis=1)
            profile = np.concatenate([cap, (cap * [-1.0, 1.0])[::-1] + [length, 0.0]])
        return _revolution(start, end, profile, samples)
    eta = np.linspace(-np.pi / 2, np.pi / 2, samples)[:, None]
    omega = np.linspace(-np.pi, np.pi, 2 * samples)[None, :]
    directions = np.stack(np.broadcast_arrays(np.cos(eta) * np.cos(omega), np.cos(eta) * np.sin(omega), np.sin(eta)), axis=-1)
    world = obstacle.surface_points(directions.reshape(-1, 3)).reshape(directions.shape)
    return world[..., 0], world[..., 1], world[..., 2]


def _draw_scene_2d(ax: Any, scene: Scene) -> None:
    for obstacle in scene.obstacles:
        boundary = obstacle_outline(obstacle)
        ax.fill(boundary[:, 0], boundary[:, 1], facecolor="0.72", edgecolor="0.35", linewidth=1.0, zorder=1)


def _draw_scene_3d(ax: Any, scene: Scene, samples: int = 24) -> None:
    for obstacle in scene.obstacles:
        surface = obstacle_surface(obstacle, samples)
        if len(surface) == 3:
            X, Y, Z = surface
            ax.plot_surface(X, Y, Z, color="tab:gray", alpha=0.5, linewidth=0, antialiased=True, shade=True)
        else:
            vertices, triangles = surface
            ax.plot_trisurf(
                vertices[:, 0], vertices[:, 1], vertices[:, 2], triangles=triangles,
                color="tab:gray", alpha=0.5, linewidth=0.2, edgecolor="0.4", antialiased=True, shade=True,
            )


def _limits(points: NDArray[np.float64], scene: Scene, margin: float = 0.05) -> NDArray[np.float64]:
    corners = [points.reshape(-1, points.shape[-1])]
    for obstacle in scene.obstacles:
        corners.append(obstacle.bounds)
    allpoints = np.concatenate(corners)
    lo, hi = allpoints.min(axis=0), allpoints.max(axis=0)
    pad = margin * float(np.max(hi - lo))
    return np.stack([lo - pad, hi + pad])


def _equal_3d(ax: Any, limits: NDArray[np.float64]) -> None:
    centre = limits.mean(axis=0)
    half = float(np.max(limits[1] - limits[0])) / 2
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))


def plot_snapshots(
    scene: Scene,
    result: Trajectory,
    steps: Optional[Union[Sequence[int], NDArray[np.integer[Any]]]] = None,
    *,
    path: Optional[ArrayLike] = None,
    out: Optional[PathLike] = None,
    title: Optional[str] = None,
    figsize: Optional[tuple[float, float]] = None,
    dpi: int = 120,
) -> Figure:
    """The body at chosen steps (default: 8 spread evenly), the head path and the obstacles.

    2D: obstacles filled grey, the head path dashed, each snapshot a polyline with its joints
    marked, coloured in sequence (as the paper's Fig. 3-4). 3D: the obstacles' surfaces (of
    every shape, see :func:`obstacle_surface`) and the bodies (Fig. 5-6). ``path`` defaults to the head's positions in ``result``.
    Writes the figure to ``out`` (PNG, or any format matplotlib knows) when given; returns it.

    >>> import hypersnake as hs, tempfile, os
    >>> scene, chain, path = hs.paper_experiment_3d()
    >>> result = hs.simulate(scene, chain, path[:40])
    >>> with tempfile.TemporaryDirectory() as d:
    ...     _ = hs.plot_snapshots(scene, result, [0, 20, 40], out=os.path.join(d, "s.png"))
    ...     os.path.getsize(os.path.join(d, "s.png")) > 0
    True
    """
    positions = result.positions
    chosen = snapshot_steps(result.steps) if steps is None else np.asarray(list(steps), dtype=np.int64)
    if np.any(chosen < 0) or np.any(chosen > result.steps):
        raise ValueError(f"steps: expected step numbers in [0, {result.steps}], got {chosen.tolist()}")
    head_path = positions[:, 0, :] if path is None else np.asarray(path, dtype=np.float64)
    colours = _colours(len(chosen))
    dim = positions.shape[-1]
    if dim == 2:
        limits = _limits(np.concatenate([positions[chosen].reshape(-1, 2), head_path]), scene)
        width, height = limits[1] - limits[0]
        aspect = float(np.clip(height / max(width, 1e-12), 0.3, 1.5))
        fig = Figure(figsize=figsize or (10.0, 10.0 * aspect + 1.0), dpi=dpi)
        FigureCanvasAgg(fig)
        ax = fig.add_subplot(1, 1, 1)
        _draw_scene_2d(ax, scene)
        ax.plot(head_path[:, 0], head_path[:, 1], "--", color="0.25", linewidth=1.0, label="head path", zorder=2)
        for colour, k in zip(colours, chosen):
            body = positions[k]
            ax.plot(body[:, 0], body[:, 1], "-o", color=colour, markersize=2.2, linewidth=1.6, label=f"step {k}", zorder=3)
            ax.plot(body[0, 0], body[0, 1], "o", color=colour, markersize=5, zorder=4)
        ax.set_xlim(limits[0, 0], limits[1, 0])
        ax.set_ylim(limits[0, 1], limits[1, 1])
        ax.set_aspect("equal")
        ax.set_xlabel("x")
        ax.set_ylabel("y")
        ax.grid(True, alpha=0.25)
        ax.legend(loc="best", fontsize=7, ncol=2)
        axes = [ax]
    else:
        # Left: everything; right: a closer look at the obstacles and the head path, where the
        # body bends round them.
        fig = Figure(figsize=figsize or (15.0, 7.5), dpi=dpi)
        FigureCanvasAgg(fig)
        overview = _limits(np.concatenate([positions[chosen].reshape(-1, 3), head_path]), scene)
        close = _limits(head_path, scene) if len(scene) else overview
        axes = []
        for panel, limits in enumerate((overview, close)):
            ax = fig.add_subplot(1, 2, panel + 1, projection="3d")
            _draw_scene_3d(ax, scene)
            ax.plot(head_path[:, 0], head_path[:, 1], head_path[:, 2], "--", color="0.25", linewidth=0.8, label="head path")
            for colour, k in zip(colours, chosen):
                body = positions[k]
                inside = np.all((body >= limits[0]) & (body <= limits[1]), axis=1)
                shown = body if panel == 0 else np.where(inside[:, None], body, np.nan)
                ax.plot(shown[:, 0], shown[:, 1], shown[:, 2], "-o", color=colour, markersize=1.8, linewidth=1.6, label=f"step {k}")
                ax.scatter([body[0, 0]], [body[0, 1]], [body[0, 2]], color=[colour], s=14)
            _equal_3d(ax, limits)
            ax.set_xlabel("x")
            ax.set_ylabel("y")
            ax.set_zlabel("z")
            ax.view_init(elev=24, azim=-58)
            axes.append(ax)
        axes[0].legend(loc="upper left", fontsize=7, ncol=2)
        axes[1].set_title("around the obstacles", fontsize=9)
        ax = axes[0]
    if title:
        if dim == 2:
            ax.set_title(title)
        else:
            fig.suptitle(title)
    fig.tight_layout()
    if out is not None:
        fig.savefig(os.fspath(out))
    return fig


def plot_reach(
    scene: Scene,
    poses: ArrayLike,
    targets: ArrayLike,
    *,
    reached: Optional[Sequence[bool]] = None,
    out: Optional[PathLike] = None,
    title: Optional[str] = None,
    figsize: Optional[tuple[float, float]] = None,
    dpi: int = 120,
) -> Figure:
    """A fixed-base arm at its poses (shape (k, links + 1, dim), head first, as returned by
    :meth:`FixedBaseChain.reach_path`) for ``targets`` (shape (k, dim)), over the obstacles.

    Each pose is a polyline coloured in sequence, its target a cross of the same colour (an
    open circle when ``reached`` says it was missed); the base (the poses' last joint) is a
    black square. Writes the figure to ``out`` when given; returns it.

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
    colours = _colours(len(poses))
    limits = _limits(np.concatenate([poses.reshape(-1, dim), targets]), scene)
    width, height = (limits[1] - limits[0])[:2]
    aspect = float(np.clip(height / max(width, 1e-12), 0.3, 1.5)) if dim == 2 else 0.9
    fig = Figure(figsize=figsize or (8.0, 8.0 * aspect + 0.6), dpi=dpi)
    FigureCanvasAgg(fig)
    ax: Any
    if dim == 2:
        ax = fig.add_subplot(1, 1, 1)
        _draw_scene_2d(ax, scene)
    else:
        ax = fig.add_subplot(1, 1, 1, projection="3d")
        _draw_scene_3d(ax, scene)
    for k, (colour, pose, target, hit) in enumerate(zip(colours, poses, targets, hits)):
        coords = [pose[:, i] for i in range(dim)]
        ax.plot(*coords, "-o", color=colour, markersize=2.5, linewidth=1.8, label=f"target {k + 1}", zorder=3)
        point = [[t] for t in target]
        if hit:
            ax.scatter(*point, color=colour, marker="x", s=60, linewidths=2, zorder=5)
        else:
            ax.scatter(*point, edgecolors=[colour], facecolors="none", marker="o", s=60, linewidths=2, zorder=5)
    base = poses[-1, -1]
    ax.scatter(*[[b] for b in base], color="black", marker="s", s=50, zorder=6, label="base")
    if dim == 2:
        ax.set_xlim(limits[0, 0], limits[1, 0])
        ax.set_ylim(limits[0, 1], limits[1, 1])
        ax.set_aspect("equal")
        ax.grid(True, alpha=0.25)
    else:
        _equal_3d(ax, limits)
        ax.set_zlabel("z")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.legend(loc="best", fontsize=7)
    if title:
        ax.set_title(title)
    fig.tight_layout()
    if out is not None:
        fig.savefig(os.fspath(out))
    return fig


def animate(
    scene: Scene,
    result: Trajectory,
    out: PathLike,
    *,
    frames: int = 60,
    fps: int = 15,
    title: Optional[str] = None,
    dpi: int = 72,
    trail: bool = True,
) -> str:
    """Writes the motion as an animated GIF (Pillow) of ``frames`` frames spread over the
    steps; the obstacles are drawn once and the body redrawn per frame. Returns the path.

    >>> import hypersnake as hs, tempfile, os
    >>> scene, chain, path = hs.paper_experiment_2d()
    >>> result = hs.simulate(scene, chain, path[:60])
    >>> with tempfile.TemporaryDirectory() as d:
    ...     gif = hs.animate(scene, result, os.path.join(d, "a.gif"), frames=5)
    ...     open(gif, "rb").read(6)
    b'GIF89a'
    """
    from PIL import Image

    positions = result.positions
    dim = positions.shape[-1]
    # No more frames than there are steps (`frames=10**9` must not allocate gigabytes).
    chosen = np.unique(np.linspace(0, result.steps, max(2, min(frames, result.steps + 1))).round().astype(np.int64))
    fig = Figure(figsize=(6.4, 4.8) if dim == 2 else (7.0, 7.0), dpi=dpi)
    canvas = FigureCanvasAgg(fig)
    head = positions[:, 0, :]
    if dim == 2:
        ax = fig.add_subplot(1, 1, 1)
        _draw_scene_2d(ax, scene)
        ax.plot(head[:, 0], head[:, 1], "--", color="0.6", linewidth=0.8)
        limits = _limits(positions, scene)
        ax.set_xlim(limits[0, 0], limits[1, 0])
        ax.set_ylim(limits[0, 1], limits[1, 1])
        ax.set_aspect("equal")
        (trace,) = ax.plot([], [], "-", color="tab:orange", linewidth=0.8, alpha=0.7)
        (body,) = ax.plot([], [], "-o", color="tab:blue", markersize=2.5, linewidth=1.8)
    else:
        ax = fig.add_subplot(1, 1, 1, projection="3d")
        _draw_scene_3d(ax, scene, samples=16)
        ax.plot(head[:, 0], head[:, 1], head[:, 2], "--", color="0.6", linewidth=0.6)
        _equal_3d(ax, _limits(positions, scene))
        ax.view_init(elev=24, azim=-58)
        (trace,) = ax.plot([], [], [], "-", color="tab:orange", linewidth=0.8, alpha=0.7)
        (body,) = ax.plot([], [], [], "-o", color="tab:blue", markersize=2.0, linewidth=1.8)
    label = ax.set_title(title or "")
    images = []
    body_any: Any = body
    trace_any: Any = trace
    for k in chosen:
        points = positions[k]
        tail = positions[: k + 1, -1, :]
        if dim == 2:
            body.set_data(points[:, 0], points[:, 1])
            if trail:
                trace.set_data(tail[:, 0], tail[:, 1])
        else:
            body_any.set_data_3d(points[:, 0], points[:, 1], points[:, 2])
            if trail:
                trace_any.set_data_3d(tail[:, 0], tail[:, 1], tail[:, 2])
        label.set_text(f"{title + ': ' if title else ''}step {k} of {result.steps}")
        canvas.draw()
        rgba = np.asarray(canvas.buffer_rgba())
        images.append(Image.fromarray(rgba[..., :3].copy()).convert("P", palette=Image.Palette.ADAPTIVE, colors=128))
    path = os.fspath(out)
    images[0].save(path, save_all=True, append_images=images[1:], duration=int(1000 / max(fps, 1)), loop=0, optimize=False)
    return path
