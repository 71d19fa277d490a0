"""Scene files: the JSON format read by serde in Rust (``hypersnake2d::load_scene_file``) and
here, with one addition on the Python side: a ``triangle_mesh`` may name a mesh ``file``
(STL, OBJ, PLY, ... read with trimesh, the optional extra ``hypersnake[mesh]``) instead of
giving ``vertices`` and ``triangles``; a relative path is taken from the scene file's folder.

Examples
--------
>>> import hypersnake as hs, tempfile, os
>>> scene, chain, path = hs.paper_experiment_2d()
>>> with tempfile.TemporaryDirectory() as d:
...     hs.save_scene_file(os.path.join(d, "paper.json"), scene, chain, path, name="paper-2d")
...     again = hs.load_scene_file(os.path.join(d, "paper.json"))
>>> again[0] == scene, bool((again[1].positions == chain.positions).all()), bool((again[2] == path).all())
(True, True, True)
"""

from __future__ import annotations

import json
import os
from typing import Any, Optional, Tuple, Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core
from ._core import Chain, InvalidInputError, Scene

__all__ = ["load_scene_file", "parse_scene_file", "save_scene_file"]

PathLike = Union[str, "os.PathLike[str]"]
Experiment = Tuple[Scene, Chain, NDArray[np.float64]]


def _with_mesh_files(text: str, folder: str) -> str:
    """The text with every obstacle's mesh ``file`` read into ``vertices`` and ``triangles``;
    the text itself when no obstacle names a file (or it is no JSON, or repeats a key: the
    Rust reader then reports the error with its line and column or field path)."""
    if '"file"' not in text:
        return text
    duplicates = []

    def pairs(items: Any) -> dict:
        keys = [key for key, _ in items]
        if len(set(keys)) != len(keys):
            duplicates.append(keys)
        return dict(items)

    try:
        document = json.loads(text, object_pairs_hook=pairs)
    except (ValueError, RecursionError):
        return text
    if duplicates:
        # The Rust reader names the duplicate field: let it.
        return text
    obstacles = document.get("obstacles") if isinstance(document, dict) else None
    if not isinstance(obstacles, list) or not any(isinstance(o, dict) and "file" in o for o in obstacles):
        return text
    from ._meshes import read_mesh_arrays

    for k, entry in enumerate(obstacles):
        if not (isinstance(entry, dict) and "file" in entry):
            continue
        where = f"scene file: `obstacles[{k}].file`"
        if entry.get("shape") != "triangle_mesh":
            raise InvalidInputError(f"{where}: only a triangle_mesh reads a mesh file, this is a {entry.get('shape', 'superquadric')}")
        clash = [name for name in ("vertices", "triangles") if name in entry]
        if clash:
            raise InvalidInputError(f"{where}: give `file` or `vertices` and `triangles`, not both")
        name = entry.pop("file")
        if not isinstance(name, str):
            raise InvalidInputError(f"{where}: expected a path, got {name!r}")
        try:
            vertices, triangles = read_mesh_arrays(os.path.join(folder, name))
        except InvalidInputError as error:
            raise InvalidInputError(f"{where}: {error}") from error
        entry["vertices"] = vertices.tolist()
        entry["triangles"] = triangles.tolist()
    return json.dumps(document)


def parse_scene_file(text: str, base: Optional[PathLike] = None) -> Experiment:
    """Parses a scene file's JSON text into ``(scene, chain, path)``; the chain carries the
    file's settings.

    Parameters
    ----------
    text : str
        The JSON text (the format of :func:`load_scene_file`).
    base : path-like, optional
        The folder relative mesh ``file`` names are taken from (default: the working
        directory).

    Returns
    -------
    scene : Scene
    chain : Chain
    path : numpy.ndarray
        float64, shape (steps, dim): the head's position after each step.

    Raises
    ------
    InvalidInputError
        Naming the field that is wrong and what was expected.

    Examples
    --------
    >>> import hypersnake as hs
    >>> text = '''{"dim": 2, "obstacles": [],
    ...   "chain": {"straight": {"head": [0, 0], "direction": [-1, 0], "length": 1, "links": 4}},
    ...   "path": {"points": [[0.1, 0], [0.2, 0]]}}'''
    >>> scene, chain, path = hs.parse_scene_file(text)
    >>> scene.dim, chain.links, path.shape
    (2, 4, (2, 2))
    """
    if not isinstance(text, str):
        raise InvalidInputError(f"text: expected the scene file's text (str), got {type(text).__name__}")
    folder = os.fspath(base) if base is not None else os.getcwd()
    return _core.parse_scene_file(_with_mesh_files(text, folder))


def load_scene_file(path: PathLike) -> Experiment:
    """Reads a scene file (JSON) into ``(scene, chain, path)``. The same file loads in Rust
    with ``hypersnake2d::load_scene_file`` / ``hypersnake3d::load_scene_file`` (but for mesh
    ``file`` names, which only the Python package reads).

    Parameters
    ----------
    path : path-like
        The scene file.

    Returns
    -------
    scene : Scene
    chain : Chain
        The initial chain, with the file's settings, follow rule, joint limits and sub-step
        bound.
    path : numpy.ndarray
        float64, shape (steps, dim): the head's position after each step.

    Raises
    ------
    InvalidInputError
        When the file cannot be read, or naming the field that is wrong and what was
        expected.

    Examples
    --------
    >>> import hypersnake as hs, pathlib
    >>> files = sorted(pathlib.Path('examples/scenes').glob('*.json'))
    >>> all(hs.load_scene_file(f)[0].dim in (2, 3) for f in files)
    True
    """
    # The Rust reader: read once (a pipe or /dev/stdin works), at most MAX_SCENE_FILE_BYTES.
    text = _core._read_scene_file(path)
    return parse_scene_file(text, base=os.path.dirname(os.path.abspath(os.fspath(path))))


def save_scene_file(
    path: PathLike,
    scene: Scene,
    chain: Chain,
    head_path: ArrayLike,
    *,
    name: Optional[str] = None,
) -> None:
    """Writes ``scene``, ``chain`` and ``head_path`` as a scene file that
    :func:`load_scene_file` (and the Rust readers) read back: the same obstacles, the same
    chain (its settings, follow rule, joint limits and sub-step bound with it) and the same
    head path, bit for bit but for rotations, which come back to rounding where no angle
    (2D) or no unit quaternion (3D) reproduces them exactly. See :meth:`Scene.to_json`.

    Parameters
    ----------
    path : path-like
        The file to write (JSON text, UTF-8).
    scene : Scene
    chain : Chain
        The initial chain: a straight chain is written as one, any other as its joints.
    head_path : array_like
        Shape (steps, dim): the head's position after each step.
    name : str, optional
        The scene's name (``hypersnake run`` names its output files by it).

    Examples
    --------
    >>> import hypersnake as hs, tempfile, os
    >>> scene = hs.Scene([hs.Ball([1.0, 0.5], 0.3)])
    >>> chain = hs.Chain.straight([0, 0], [-1, 0], 1.0, 5)
    >>> with tempfile.TemporaryDirectory() as d:
    ...     hs.save_scene_file(os.path.join(d, "s.json"), scene, chain, [[0.1, 0.0]])
    ...     hs.load_scene_file(os.path.join(d, "s.json"))[0] == scene
    True
    """
    if not isinstance(scene, Scene):
        raise InvalidInputError(f"scene: expected a Scene, got {type(scene).__name__}")
    text = scene.to_json(chain, head_path, name=name)
    try:
        target = os.fspath(path)
    except TypeError:
        raise InvalidInputError(f"path: expected a file name (str or os.PathLike), got {type(path).__name__}") from None
    with open(target, "w", encoding="utf-8") as handle:
        handle.write(text)
        handle.write("\n")
