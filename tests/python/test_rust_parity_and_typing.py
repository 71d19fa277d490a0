"""Python results against Rust, the type stubs, and the docstrings.

What is compared, honestly: ``hypersnake._core._rust_paper_positions(dim)`` runs the Rust
``paper_experiment()`` and ``simulate`` entirely inside Rust (no Python object, no numpy
conversion on the way in) and hands back the positions; the Python side builds the same
experiment through the bindings (``paper_experiment_2d/3d`` -> ``Scene``/``Chain`` wrappers, the
path as a numpy array converted back to Rust points, pickled copies) and calls
``hypersnake.simulate``. Both use the same compiled core, so this shows that the bindings add
no numerical change (bit for bit).

``test_python_positions_equal_the_rust_example`` goes further: it builds and runs the Rust
example ``crates/hypersnake-py/examples/paper_positions.rs`` (a separate binary that links
only the Rust crates) and compares its output files byte for byte with the Python results.
It needs cargo, and the installed package built from the same source tree as the example.
"""

from __future__ import annotations

import doctest
import importlib
import inspect
import os
import pickle
import shutil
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


def test_python_positions_equal_the_rust_example(tmp_path):
    cargo = shutil.which("cargo")
    if cargo is None:
        pytest.skip("cargo is not on PATH: cannot build the Rust example")
    command = [cargo, "run", "--release", "-q", "-p", "hypersnake-py", "--example",
               "paper_positions", "--", str(tmp_path)]
    # The repository's own target directory: a target directory shared with another checkout
    # can hand back that checkout's example binary (cargo re-links the uplifted binary only
    # when it rebuilds).
    env = dict(os.environ, CARGO_TARGET_DIR=str(ROOT / "target"))
    done = subprocess.run(command, cwd=ROOT, env=env, capture_output=True, text=True, timeout=1500)
    assert done.returncode == 0, done.stderr[-3000:]
    shapes = {}
    for line in done.stdout.splitlines():
        name, steps, joints, dim, _ = line.split(maxsplit=4)
        shapes[name] = (int(steps), int(joints), int(dim))
    assert set(shapes) == {"paper-2d", "paper-3d"}
    for name, experiment in (("paper-2d", hs.paper_experiment_2d), ("paper-3d", hs.paper_experiment_3d)):
        rust = np.fromfile(tmp_path / f"{name}.f64", dtype="<f8").reshape(shapes[name])
        python = hs.simulate(*experiment()).positions
        assert python.shape == rust.shape
        assert python.astype("<f8").tobytes() == rust.tobytes(), (
            f"{name}: Python and the Rust example differ (is the installed package built from "
            "this source tree?)")


def test_package_type_checks():
    pytest.importorskip("mypy")
    done = subprocess.run([sys.executable, "-m", "mypy", "python/hypersnake"], cwd=ROOT,
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stdout + done.stderr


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
    # The finder skips the extension classes' methods, getters and static methods (their
    # module is hypersnake._core, and a getter is no routine to it): their examples, parsed
    # from each class's own attributes.
    parser = doctest.DocTestParser()
    for name, value in public_names():
        if not inspect.isclass(value) or value.__module__ != "hypersnake._core":
            continue
        for attribute, member in vars(value).items():
            doc = getattr(member, "__doc__", None)
            if attribute.startswith("__") or not isinstance(doc, str) or ">>>" not in doc:
                continue
            test = parser.get_doctest(doc, {"np": np}, f"{name}.{attribute}", None, 0)
            runner.run(test)
    result = runner.summarize(verbose=False)
    assert result.attempted > 250
    assert result.failed == 0
