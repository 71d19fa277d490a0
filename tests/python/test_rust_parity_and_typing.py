"""Python results against Rust, the type stubs, and the docstrings.

What is compared, honestly: ``hypersnake._core._rust_paper_positions(dim)`` runs the Rust
``paper_experiment()`` and ``simulate`` entirely inside Rust (no Python object, no numpy
conversion on the way in) and hands back the positions; the Python side builds the same
experiment through the bindings (``paper_experiment_2d/3d`` -> ``Scene``/``Chain`` wrappers, the
path as a numpy array converted back to Rust points, pickled copies) and calls
``hypersnake.simulate``. Both use the same compiled core, so this shows that the bindings add
no numerical change (bit for bit), not that two different builds agree.
"""

from __future__ import annotations

import doctest
import importlib
import inspect
import pickle
import subprocess
import sys

import numpy as np
import pytest

import hypersnake as hs

from conftest import ROOT


@pytest.mark.parametrize("dim", [2, 3])
def test_python_positions_are_bit_identical_to_rust(dim):
    scene, chain, path = hs.paper_experiment_2d() if dim == 2 else hs.paper_experiment_3d()
    rust = hs._core._rust_paper_positions(dim)
    python = hs.simulate(scene, chain, path).positions
    assert python.dtype == rust.dtype and python.shape == rust.shape
    assert python.tobytes() == rust.tobytes()
    # Through pickled copies and a list-of-lists path as well.
    again = hs.simulate(pickle.loads(pickle.dumps(scene)), pickle.loads(pickle.dumps(chain)), path.tolist())
    assert again.positions.tobytes() == rust.tobytes()


def test_stubtest_passes():
    pytest.importorskip("mypy")
    allowlist = ROOT / "python" / "stubtest-allowlist.txt"
    command = [sys.executable, "-m", "mypy.stubtest", "hypersnake._core"]
    if allowlist.is_file():
        command += ["--allowlist", str(allowlist)]
    done = subprocess.run(command, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stdout + done.stderr


def public_names():
    for name in hs.__all__:
        yield name, getattr(hs, name)
    for module_name in ("hypersnake.plotting", "hypersnake.metrics", "hypersnake.cli"):
        module = importlib.import_module(module_name)
        for name in getattr(module, "__all__", []):
            yield f"{module_name}.{name}", getattr(module, name)


def test_every_public_name_has_a_docstring_with_an_example():
    missing = []
    for name, value in public_names():
        if name == "__version__":
            continue
        if ">>>" not in (inspect.getdoc(value) or ""):
            missing.append(name)
    assert not missing, f"no docstring example: {missing}"


def test_docstring_examples_run(in_root):
    finder = doctest.DocTestFinder(recurse=True)
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    seen = set()
    modules = [hs, hs._core] + [importlib.import_module(m) for m in
                                ("hypersnake.plotting", "hypersnake.metrics", "hypersnake.cli")]
    for module in modules:
        for name in dir(module):
            value = getattr(module, name)
            owner = getattr(value, "__module__", None) or ""
            if name.startswith("__") or id(value) in seen or not owner.startswith("hypersnake"):
                continue
            seen.add(id(value))
            for test in finder.find(value, name=f"{module.__name__}.{name}", module=module,
                                    extraglobs={"np": np}):
                runner.run(test)
        for test in finder.find(module, name=module.__name__, extraglobs={"np": np}):
            if test.name == module.__name__:
                runner.run(test)
    result = runner.summarize(verbose=False)
    assert result.attempted > 40
    assert result.failed == 0
