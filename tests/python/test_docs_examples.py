"""The Python examples of the README and of every page of docs/ run as written: each page's
```python blocks in order, in one namespace, in a fresh folder (they write files)."""

from __future__ import annotations

import os
import re

import pytest

from conftest import ROOT

PAGES = [ROOT / "README.md", ROOT / "python" / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
BLOCK = re.compile(r"^```python\n(.*?)^```", re.S | re.M)


def blocks(page):
    return BLOCK.findall(page.read_text())


@pytest.mark.parametrize("page", [p for p in PAGES if blocks(p)], ids=lambda p: str(p.relative_to(ROOT)))
def test_python_examples_run(page, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("MPLBACKEND", "Agg")
    (tmp_path / "examples").symlink_to(ROOT / "examples")
    namespace: dict = {}
    if page.name == "sweeps.md":
        # The page reads the store its shell command writes: a small one.
        pytest.importorskip("dask.distributed")
        import importlib.util

        spec = importlib.util.spec_from_file_location("dask_sweep", ROOT / "examples" / "dask_sweep.py")
        sweep = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(sweep)
        assert sweep.main(["--fields", "4", "--paths", "2", "--out", "sweep.zarr"]) == 0
    for k, code in enumerate(blocks(page)):
        try:
            exec(compile(code, f"{page.name}[python block {k}]", "exec"), namespace)
        except ModuleNotFoundError as error:   # an optional extra: the test extra installs them all
            raise AssertionError(f"{page.name} block {k} needs {error.name}") from error


def test_every_page_is_in_the_site_navigation():
    nav = (ROOT / "mkdocs.yml").read_text()
    missing = [p.name for p in (ROOT / "docs").glob("*.md") if p.name not in nav]
    assert not missing, missing
