"""hypersnake: obstacle-avoiding follow-the-leader (tractrix) motion of snake robots and ropes.

A body is a chain of joints ``p_0`` (the head) ... ``p_n`` joined by rigid links. The head
follows a prescribed path; at every step each follower point moves to the point of its
sphere of reach nearest its old position that is clear of every obstacle (the paper's
superellipses and superellipsoids, and balls, boxes, capsules, cylinders, convex polytopes,
simple polygons and closed triangle meshes), after Menon & Ghosal, *Obstacle avoidance for hyper-redundant
snake robots and one dimensional flexible bodies using optimization*. The work is done in
Rust (``hypersnake._core``); this package re-exports it and adds pictures and a command line.

Examples
--------
>>> import hypersnake as hs
>>> scene = hs.Scene([hs.Superellipse(centre=[1.5, 1.0], semi_axes=[0.6, 0.6], exponent=0.3)])
>>> chain = hs.Chain.straight(head=[0, 0], direction=[-1, 0], length=3.0, links=20)
>>> path = hs.rounded_polyline([[0, 0], [2.1, 0], [2.1, 2.0]], radius=0.3, spacing=0.1, steps=40)
>>> result = hs.simulate(scene, chain, path)
>>> result.positions.shape, bool(result.min_clearance.min() >= -1e-9)
((40, 21, 2), True)
"""

import importlib
from typing import TYPE_CHECKING, Any, List

from ._core import (
    Ball,
    Capsule,
    Chain,
    ConvexPolytope,
    Cuboid,
    Cylinder,
    FixedBaseChain,
    HeadInsideObstacleError,
    HypersnakeError,
    InfeasibleLinkStepError,
    Interrupted,
    InvalidInputError,
    JointAngles,
    LinkStepSettings,
    Obstacle,
    Polygon,
    ReachReport,
    Scene,
    SolverError,
    StepReport,
    Superellipse,
    Superellipsoid,
    TooLargeError,
    Trajectory,
    TriangleMesh,
    __version__,
    paper_experiment_2d,
    paper_experiment_3d,
    rounded_polyline,
    simulate,
    simulate_batch,
    solve_link_step,
    tractrix_end,
)
from .metrics import FiguresOfMerit, figures_of_merit, segment_clipping
from .scene_files import load_scene_file, parse_scene_file, save_scene_file

if TYPE_CHECKING:
    from .plotting import animate, plot_reach, plot_snapshots

# The pictures need matplotlib, which takes longer to import than everything else together:
# it is imported on first use of a plotting function, not with the package.
_LAZY = {"animate": "plotting", "plot_reach": "plotting", "plot_snapshots": "plotting"}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        module = importlib.import_module(f".{_LAZY[name]}", __name__)
        value = getattr(module, name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> List[str]:
    return sorted(set(globals()) | set(__all__))

__all__ = [
    "Ball",
    "Capsule",
    "Chain",
    "ConvexPolytope",
    "Cuboid",
    "Cylinder",
    "FiguresOfMerit",
    "FixedBaseChain",
    "HeadInsideObstacleError",
    "HypersnakeError",
    "InfeasibleLinkStepError",
    "Interrupted",
    "InvalidInputError",
    "JointAngles",
    "LinkStepSettings",
    "Obstacle",
    "Polygon",
    "ReachReport",
    "Scene",
    "SolverError",
    "StepReport",
    "Superellipse",
    "Superellipsoid",
    "TooLargeError",
    "Trajectory",
    "TriangleMesh",
    "__version__",
    "animate",
    "figures_of_merit",
    "segment_clipping",
    "load_scene_file",
    "paper_experiment_2d",
    "paper_experiment_3d",
    "parse_scene_file",
    "plot_reach",
    "plot_snapshots",
    "rounded_polyline",
    "save_scene_file",
    "simulate",
    "simulate_batch",
    "solve_link_step",
    "tractrix_end",
]
