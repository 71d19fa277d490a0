"""Figures of merit of a simulation: the paper's claims, measured.

Examples
--------
>>> import hypersnake as hs
>>> scene, chain, path = hs.paper_experiment_2d()
>>> merit = hs.figures_of_merit(scene, hs.simulate(scene, chain, path))
>>> merit.max_link_length_error < 1e-12, merit.min_clearance >= -1e-9
(True, True)
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field, fields
from typing import Any, Dict, List, Mapping, Optional, Tuple

import numpy as np
from numpy.typing import NDArray

from ._core import Scene, Trajectory

__all__ = ["FiguresOfMerit", "figures_of_merit", "segment_clipping"]


@dataclass(eq=False)
class FiguresOfMerit:
    """What a simulation achieved, in the measures the paper claims.

    - ``max_link_length_error``: largest ``|len - l| / l`` over every link and step;
    - ``min_clearance``: smallest ``g - 1`` of any joint at any step over *every* obstacle of
      the scene (computed afresh from the positions, not from the solver's report): negative
      would mean a joint inside an obstacle;
    - ``steps_with_contact``: steps after which at least one link touches an obstacle;
    - ``seconds`` and ``seconds_per_link_step``: wall time of the simulation, if given;
    - ``mean_displacement``: mean distance each joint moves per step, by joint index (0 is the
      head): the tractrix makes it decay along the body;
    - ``fallbacks``: link steps solved by the fallback solver.

    Examples
    --------
    >>> import hypersnake as hs
    >>> scene, chain, path = hs.paper_experiment_2d()
    >>> merit = hs.figures_of_merit(scene, hs.simulate(scene, chain, path[:100]))
    >>> merit.steps, merit.links
    (100, 30)
    """

    steps: int
    links: int
    max_link_length_error: float
    min_clearance: float
    steps_with_contact: int
    fallbacks: int
    mean_displacement: NDArray[np.float64] = field(repr=False)
    seconds: Optional[float] = None

    @property
    def seconds_per_link_step(self) -> Optional[float]:
        """Wall time per link step (``seconds / (steps * links)``), if the time is known.

        Examples
        --------
        >>> FiguresOfMerit(1, 2, 0.0, 0.0, 0, 0, np.zeros(3), seconds=1.0).seconds_per_link_step
        0.5
        """
        if self.seconds is None or self.steps == 0:
            return None
        return self.seconds / (self.steps * self.links)

    def lines(self) -> List[str]:
        """The figures as human-readable lines.

        Examples
        --------
        >>> FiguresOfMerit(1, 2, 0.0, 0.5, 0, 0, np.array([1.0, 0.5, 0.25])).lines()[0]
        'steps x links:                 1 x 2'
        """
        d = self.mean_displacement
        out = [
            f"steps x links:                 {self.steps} x {self.links}",
            f"max relative link-length error: {self.max_link_length_error:.3e}",
            f"min clearance (g - 1, joints):  {self.min_clearance:.3e}",
            f"steps with contact:            {self.steps_with_contact} of {self.steps}",
            f"link steps by fallback:        {self.fallbacks}",
        ]
        if self.seconds is not None:
            per = self.seconds_per_link_step or 0.0
            out.append(f"simulation time:               {self.seconds * 1e3:.2f} ms")
            out.append(f"time per link step:            {per * 1e9:.0f} ns")
        if len(d) >= 2:
            ratio = d[-1] / d[1] if d[1] > 0 else float("nan")
            out.append(
                "mean displacement per step:    "
                f"head {d[0]:.4f}, first follower {d[1]:.4f}, tail {d[-1]:.4f} "
                f"(tail/first = {ratio:.3f})"
            )
            picks = np.unique(np.linspace(1, len(d) - 1, min(6, len(d) - 1)).round().astype(int))
            out.append(
                "  by joint index:              "
                + ", ".join(f"{int(j)}: {d[j]:.4f}" for j in picks)
            )
        return out

    def __str__(self) -> str:
        return "\n".join(self.lines())

    def to_dict(self) -> Dict[str, Any]:
        """The figures as plain Python values (``mean_displacement`` a list), for JSON, a
        table row or a results database; :meth:`from_dict` reads them back.

        Examples
        --------
        >>> import json
        >>> merit = FiguresOfMerit(1, 2, 0.0, 0.5, 0, 0, np.array([1.0, 0.5, 0.25]), seconds=0.25)
        >>> json.dumps(merit.to_dict())[:34]
        '{"steps": 1, "links": 2, "max_link'
        >>> FiguresOfMerit.from_dict(merit.to_dict()) == merit
        True
        """
        out: Dict[str, Any] = {}
        for item in fields(self):
            value = getattr(self, item.name)
            if isinstance(value, np.ndarray):
                value = [float(v) for v in value]
            elif isinstance(value, (np.integer, np.floating)):
                value = value.item()
            out[item.name] = value
        out["seconds_per_link_step"] = self.seconds_per_link_step
        return out

    @classmethod
    def from_dict(cls, values: Mapping[str, Any]) -> "FiguresOfMerit":
        """The figures from :meth:`to_dict`'s output (derived entries are ignored)."""
        names = {item.name for item in fields(cls)}
        kept = {key: value for key, value in values.items() if key in names}
        missing = sorted(names - set(kept) - {"seconds"})
        if missing:
            raise ValueError(f"FiguresOfMerit: missing {', '.join(missing)}")
        kept["mean_displacement"] = np.asarray(kept["mean_displacement"], dtype=np.float64)
        return cls(**kept)

    def to_json(self, **options: Any) -> str:
        """:meth:`to_dict` as JSON text (``options`` go to :func:`json.dumps`; infinities are
        written as ``Infinity``, as Python's ``json`` reads them back).

        Examples
        --------
        >>> FiguresOfMerit.from_json(FiguresOfMerit(1, 2, 0.0, 0.5, 0, 0, np.zeros(3)).to_json()).links
        2
        """
        return json.dumps(self.to_dict(), **options)

    @classmethod
    def from_json(cls, text: str) -> "FiguresOfMerit":
        """The figures from :meth:`to_json`'s text."""
        return cls.from_dict(json.loads(text))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, FiguresOfMerit):
            return NotImplemented
        return self.to_dict() == other.to_dict()


def figures_of_merit(
    scene: Scene, result: Trajectory, seconds: Optional[float] = None
) -> FiguresOfMerit:
    """Measures a simulation: link-length error, clearance, contacts, decay along the body.

    Parameters
    ----------
    scene : Scene
        The obstacles; the clearance is recomputed from the positions over every one of them.
    result : Trajectory
        A simulation in that scene.
    seconds : float, optional
        The simulation's wall time, for the time per link step.

    Returns
    -------
    FiguresOfMerit

    Examples
    --------
    >>> import hypersnake as hs
    >>> scene, chain, path = hs.paper_experiment_3d()
    >>> merit = hs.figures_of_merit(scene, hs.simulate(scene, chain, path[:40]))
    >>> merit.mean_displacement.shape
    (41,)
    """
    positions = result.positions
    joints = positions.reshape(-1, positions.shape[-1])
    min_clearance = float(np.min(scene.clearance(joints))) if len(scene) else float("inf")
    if result.steps > 0:
        moves = np.linalg.norm(np.diff(positions, axis=0), axis=-1)
        mean_displacement = moves.mean(axis=0)
    else:
        mean_displacement = np.zeros(positions.shape[1])
    return FiguresOfMerit(
        steps=result.steps,
        links=result.links,
        max_link_length_error=result.max_link_length_error(),
        min_clearance=min_clearance,
        steps_with_contact=int(np.count_nonzero(result.links_in_contact)),
        fallbacks=int(result.fallbacks.sum()),
        mean_displacement=mean_displacement,
        seconds=seconds,
    )


def segment_clipping(scene: Scene, result: Trajectory) -> Tuple[int, float]:
    """How the *segments* between the joints stand to the obstacles, from the exact
    segment-to-obstacle distances of the Rust core (:meth:`Scene.segment_meets`,
    :meth:`Scene.segment_distance`): (the number of steps after which some segment touches or
    enters an obstacle, the smallest distance from any segment to any obstacle over those
    steps, 0 where one meets an obstacle). The paper's joints-only rule keeps only the joints
    clear; in whole-body mode the smallest distance is at least the body radius.

    Parameters
    ----------
    scene : Scene
        The obstacles.
    result : Trajectory
        A simulation in that scene.

    Returns
    -------
    steps : int
        Steps (of ``result.steps``, the starting configuration not counted) after which a
        segment meets an obstacle.
    smallest : float
        The smallest segment-to-obstacle distance over those steps (a certified lower bound;
        inf with no obstacle or no step).

    Examples
    --------
    >>> import hypersnake as hs
    >>> scene, chain, path = hs.paper_experiment_2d()
    >>> steps, smallest = hs.segment_clipping(scene, hs.simulate(scene, chain, path[:200]))
    >>> steps > 0 and smallest == 0.0
    True
    """
    positions = result.positions
    # No obstacle, no segment, or no step taken (the partial trajectory of a run that failed
    # at its first step): nothing to clip.
    if len(scene) == 0 or positions.shape[1] < 2 or positions.shape[0] < 2:
        return 0, float("inf")
    dim = positions.shape[-1]
    starts = positions[1:, :-1].reshape(-1, dim)
    ends = positions[1:, 1:].reshape(-1, dim)
    meets = scene.segment_meets(starts, ends).reshape(positions.shape[0] - 1, -1)
    distance = scene.segment_distance(starts, ends)
    return int(np.count_nonzero(meets.any(axis=1))), float(distance.min())
