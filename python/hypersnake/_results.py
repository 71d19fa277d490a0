"""Results users keep: trajectory files (``.npz``), xarray datasets and notebook summaries.

The methods :meth:`Trajectory.save`, :meth:`Trajectory.load`, :meth:`Trajectory.to_xarray`
and the ``_repr_html_`` of :class:`Trajectory` and :class:`Scene` call these functions.

The ``.npz`` file holds one array per field of the trajectory (``positions``, ``lengths``,
``links_in_contact``, ``min_clearance``, ``iterations``, ``fallbacks``, ``link_contacts``), and
``format`` (``"hypersnake.trajectory/1"``), ``version`` (the package that wrote it) and
``attrs`` (a JSON object), all as plain arrays: ``numpy.load`` reads it without pickles.
"""

from __future__ import annotations

import html
import json
import os
import zipfile
from typing import IO, Any, Dict, Mapping, Optional, Tuple, Union

import numpy as np

from ._core import InvalidInputError, Scene, Trajectory, __version__

FORMAT = "hypersnake.trajectory/1"
FIELDS = (
    "positions",
    "lengths",
    "links_in_contact",
    "min_clearance",
    "iterations",
    "fallbacks",
    "link_contacts",
)

FileLike = Union[str, "os.PathLike[str]", IO[bytes]]


def _attrs_text(attrs: Optional[Mapping[str, Any]]) -> str:
    if attrs is None:
        return "{}"
    if not isinstance(attrs, Mapping):
        raise InvalidInputError(f"attrs: expected a dict, got {type(attrs).__name__}")
    try:
        return json.dumps(dict(attrs), allow_nan=True, sort_keys=True)
    except (TypeError, ValueError) as error:
        raise InvalidInputError(f"attrs: expected JSON-able values ({error})") from error


def save_trajectory(
    trajectory: Trajectory, file: FileLike, attrs: Optional[Mapping[str, Any]] = None
) -> None:
    """Writes ``trajectory`` to ``file`` (a path, to which NumPy appends ``.npz`` if missing,
    or a binary file object), compressed."""
    arrays = {name: getattr(trajectory, name) for name in FIELDS}
    np.savez_compressed(
        file,
        format=np.array(FORMAT),
        version=np.array(__version__),
        attrs=np.array(_attrs_text(attrs)),
        **arrays,
    )


def load_trajectory(
    file: FileLike, attrs: bool = False
) -> Union[Trajectory, Tuple[Trajectory, Dict[str, Any]]]:
    """Reads a file written by :func:`save_trajectory`; with ``attrs=True`` also its attrs."""
    name = file if isinstance(file, (str, os.PathLike)) else getattr(file, "name", "file")
    where = f"trajectory file: {os.fspath(name) if isinstance(name, (str, os.PathLike)) else 'file'}"
    try:
        data = np.load(file, allow_pickle=False)
    except (OSError, ValueError, TypeError, EOFError, zipfile.BadZipFile) as error:
        raise InvalidInputError(f"{where}: cannot read it: {error}") from error
    if not isinstance(data, np.lib.npyio.NpzFile):
        raise InvalidInputError(f"{where}: is not a hypersnake trajectory ({FORMAT}), but a single array")
    with data:
        # Reading a member decompresses it: a damaged archive or an object array (pickles are
        # refused) fails here, not at np.load.
        try:
            if "format" not in data.files or str(data["format"]) != FORMAT:
                raise InvalidInputError(f"{where}: is not a hypersnake trajectory ({FORMAT})")
            missing = [field for field in FIELDS if field not in data.files]
            if missing:
                raise InvalidInputError(f"{where}: has no {', '.join(missing)}")
            arrays = [data[field] for field in FIELDS]
            text = str(data["attrs"]) if "attrs" in data.files else "{}"
        except InvalidInputError:
            raise
        except (OSError, ValueError, EOFError, KeyError, zipfile.BadZipFile) as error:
            raise InvalidInputError(f"{where}: cannot read it: {error}") from error
    trajectory = Trajectory(*arrays)
    try:
        kept = json.loads(text)
    except ValueError as error:
        raise InvalidInputError(f"{where}: its attrs are not JSON ({error})") from error
    return (trajectory, kept) if attrs else trajectory


def trajectory_to_xarray(trajectory: Trajectory, attrs: Optional[Mapping[str, Any]] = None) -> Any:
    """The trajectory as an ``xarray.Dataset``: ``positions`` over (``step``, ``joint``,
    ``axis``), step 0 the chain before the first move; the per-step reports over ``move``
    (1 to steps, the step each reports on); ``lengths`` over ``link`` (1 to links)."""
    try:
        import xarray as xr
    except ImportError:
        raise ImportError(
            "Trajectory.to_xarray needs xarray: python3 -m pip install 'hypersnake[xarray]'"
        ) from None
    steps, links, dim = trajectory.steps, trajectory.links, trajectory.dim
    axes = ["x", "y", "z"][:dim]
    extra = json.loads(_attrs_text(attrs))
    return xr.Dataset(
        {
            "positions": (("step", "joint", "axis"), trajectory.positions),
            "lengths": (("link",), trajectory.lengths),
            "links_in_contact": (("move",), trajectory.links_in_contact),
            "min_clearance": (("move",), trajectory.min_clearance),
            "iterations": (("move",), trajectory.iterations),
            "fallbacks": (("move",), trajectory.fallbacks),
            "link_contacts": (("move", "link"), trajectory.link_contacts),
        },
        coords={
            "step": np.arange(steps + 1),
            "move": np.arange(1, steps + 1),
            "joint": np.arange(links + 1),
            "link": np.arange(1, links + 1),
            "axis": axes,
        },
        attrs={"format": FORMAT, "hypersnake_version": __version__, "dim": dim, **extra},
    )


def _table(title: str, rows: Mapping[str, Any]) -> str:
    body = "".join(
        f"<tr><th style='text-align:left'>{html.escape(str(key))}</th>"
        f"<td style='text-align:left'>{html.escape(str(value))}</td></tr>"
        for key, value in rows.items()
    )
    return f"<table><caption style='text-align:left'><b>{html.escape(title)}</b></caption>{body}</table>"


def _number(value: float) -> str:
    return f"{value:.4g}" if np.isfinite(value) else str(value)


def scene_html(scene: Scene) -> str:
    """A notebook summary of a scene: its obstacles by shape and the box that holds them."""
    kinds: Dict[str, int] = {}
    for obstacle in scene.obstacles:
        kinds[obstacle.kind] = kinds.get(obstacle.kind, 0) + 1
    rows: Dict[str, Any] = {"dimension": f"{scene.dim}D", "obstacles": len(scene)}
    rows.update({f"  {kind}": count for kind, count in sorted(kinds.items())})
    if len(scene):
        bounds = np.array([o.bounds for o in scene.obstacles])
        lower, upper = bounds[:, 0].min(axis=0), bounds[:, 1].max(axis=0)
        rows["bounds"] = "[" + ", ".join(f"{_number(a)} .. {_number(b)}" for a, b in zip(lower, upper)) + "]"
    return _table("hypersnake Scene", rows)


def trajectory_html(trajectory: Trajectory) -> str:
    """A notebook summary of a trajectory: its size and what the run achieved."""
    head = trajectory.positions[:, 0, :]
    travelled = float(np.linalg.norm(np.diff(head, axis=0), axis=1).sum()) if trajectory.steps else 0.0
    clearance = trajectory.min_clearance
    rows = {
        "dimension": f"{trajectory.dim}D",
        "links": trajectory.links,
        "steps": trajectory.steps,
        "body length": _number(float(trajectory.lengths.sum())),
        "head path length": _number(travelled),
        "max relative link-length error": f"{trajectory.max_link_length_error():.2e}",
        "smallest clearance (solver's report)": _number(float(clearance.min())) if len(clearance) else "-",
        "steps with a link in contact": int(np.count_nonzero(trajectory.links_in_contact)),
        "link steps by the fallback": int(trajectory.fallbacks.sum()),
    }
    return _table("hypersnake Trajectory", rows)
