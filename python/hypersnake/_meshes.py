"""Mesh files (STL, OBJ, PLY, ...) read with trimesh, for :meth:`TriangleMesh.from_file` and
scene files whose meshes name a ``file``."""

from __future__ import annotations

import os
from typing import Any, Tuple, Union

import numpy as np
from numpy.typing import NDArray

from ._core import InvalidInputError, TriangleMesh

PathLike = Union[str, "os.PathLike[str]"]


def read_mesh_arrays(path: PathLike) -> Tuple[NDArray[np.float64], NDArray[np.int64]]:
    """The vertices (n, 3) and triangles (m, 3) of the mesh in ``path``, with the vertices
    that a format repeats per facet (STL) merged, as trimesh loads them.

    Raises :class:`ImportError` naming the extra to install without trimesh, and
    :class:`InvalidInputError` naming the file when it cannot be read as one mesh.
    """
    try:
        name = os.fspath(path)
    except TypeError:
        raise InvalidInputError(f"path: expected a file name (str or os.PathLike), got {type(path).__name__}") from None
    try:
        import trimesh
    except ImportError:
        raise ImportError(
            "reading mesh files needs trimesh: python3 -m pip install 'hypersnake[mesh]'"
        ) from None
    if not os.path.exists(name):
        raise InvalidInputError(f"mesh file: {name} does not exist")
    if not os.path.isfile(name):
        raise InvalidInputError(f"mesh file: {name} is not a regular file")
    try:
        mesh: Any = trimesh.load(name, force="mesh", process=True)
    except MemoryError:
        raise
    except Exception as error:  # trimesh raises many kinds for unreadable files
        raise InvalidInputError(f"mesh file: cannot read {name}: {error}") from error
    faces = np.asarray(getattr(mesh, "faces", np.zeros((0, 3))), dtype=np.int64)
    if faces.ndim != 2 or faces.shape[0] == 0:
        raise InvalidInputError(f"mesh file: {name} holds no triangles")
    return np.asarray(mesh.vertices, dtype=np.float64), faces


def read_mesh(path: PathLike) -> TriangleMesh:
    """The closed triangle mesh in ``path`` (see :meth:`TriangleMesh.from_file`)."""
    vertices, triangles = read_mesh_arrays(path)
    try:
        return TriangleMesh(vertices, triangles)
    except InvalidInputError as error:
        raise InvalidInputError(f"mesh file {os.fspath(path)}: {error}") from error
