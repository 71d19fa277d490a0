"""Shared fixtures of the Python test suite (run from anywhere: paths are from the repo root)."""

from __future__ import annotations

import os
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples" / "scenes"


@pytest.fixture(scope="session")
def root() -> pathlib.Path:
    return ROOT


@pytest.fixture()
def in_root(monkeypatch: pytest.MonkeyPatch) -> pathlib.Path:
    """Runs the test with the repo root as the working directory (doctests name example files
    relative to it)."""
    monkeypatch.chdir(ROOT)
    return ROOT


@pytest.fixture(scope="session")
def paper2d():
    import hypersnake as hs

    return hs.paper_experiment_2d()


@pytest.fixture(scope="session")
def paper3d():
    import hypersnake as hs

    return hs.paper_experiment_3d()


@pytest.fixture(autouse=True)
def _agg_backend() -> None:
    os.environ.setdefault("MPLBACKEND", "Agg")
