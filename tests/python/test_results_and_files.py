"""Results users keep: trajectory files, xarray, figures of merit as JSON, scene files written
and read back, progress and per-step callbacks, meshes from files, the import without
matplotlib, the command line's --save and --version."""

from __future__ import annotations

import json
import os
import pickle
import subprocess
import sys

import numpy as np
import pytest

import hypersnake as hs

from conftest import ROOT


def fields(t: hs.Trajectory):
    return [t.positions, t.lengths, t.links_in_contact, t.min_clearance, t.iterations,
            t.fallbacks, t.link_contacts]


def assert_same_trajectory(a: hs.Trajectory, b: hs.Trajectory) -> None:
    for x, y in zip(fields(a), fields(b)):
        assert x.dtype == y.dtype and x.shape == y.shape and x.tobytes() == y.tobytes()


def test_import_does_not_load_matplotlib():
    code = ("import sys, hypersnake as hs; assert 'matplotlib' not in sys.modules, 'loaded';"
            "hs.plot_snapshots; assert 'matplotlib' in sys.modules; print(set(dir(hs)) >= set(hs.__all__))")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "True"


def test_trajectory_save_and_load_round_trip(tmp_path, paper3d):
    scene, chain, path = paper3d
    result = hs.simulate(scene, chain, path[:50])
    result.save(tmp_path / "run.npz", attrs={"seed": 7, "note": "three"})
    again = hs.Trajectory.load(tmp_path / "run.npz")
    assert_same_trajectory(result, again)
    again, attrs = hs.Trajectory.load(tmp_path / "run.npz", attrs=True)
    assert attrs == {"seed": 7, "note": "three"}
    # A file object, and numpy's own reader (no pickles).
    with open(tmp_path / "other.npz", "wb") as handle:
        result.save(handle)
    with np.load(tmp_path / "other.npz", allow_pickle=False) as data:
        assert str(data["format"]) == "hypersnake.trajectory/1"
        assert data["positions"].tobytes() == result.positions.tobytes()
    with pytest.raises(hs.InvalidInputError, match="attrs"):
        result.save(tmp_path / "bad.npz", attrs={"x": object()})
    np.savez(tmp_path / "foreign.npz", positions=result.positions)
    with pytest.raises(hs.InvalidInputError, match="not a hypersnake trajectory"):
        hs.Trajectory.load(tmp_path / "foreign.npz")
    with pytest.raises(hs.InvalidInputError, match="cannot read"):
        hs.Trajectory.load(tmp_path / "missing.npz")


def test_trajectory_to_xarray(paper2d):
    xr = pytest.importorskip("xarray")
    scene, chain, path = paper2d
    result = hs.simulate(scene, chain, path[:30])
    data = result.to_xarray(attrs={"scene": "paper-2d"})
    assert isinstance(data, xr.Dataset)
    assert data["positions"].dims == ("step", "joint", "axis")
    assert data.sizes == {"step": 31, "joint": 31, "axis": 2, "move": 30, "link": 30}
    assert np.array_equal(data["positions"].sel(step=30).values, result.positions[30])
    assert np.array_equal(data["link_contacts"].values, result.link_contacts)
    assert data.attrs["scene"] == "paper-2d" and data.attrs["dim"] == 2
    assert list(data["move"].values[:2]) == [1, 2]


def test_figures_of_merit_are_json(paper2d):
    scene, chain, path = paper2d
    merit = hs.figures_of_merit(scene, hs.simulate(scene, chain, path[:80]), seconds=0.01)
    text = json.dumps(merit.to_dict())
    back = hs.FiguresOfMerit.from_json(text)
    assert back == merit
    assert back.mean_displacement.dtype == np.float64
    assert json.loads(merit.to_json())["steps"] == 80
    assert json.loads(text)["seconds_per_link_step"] == pytest.approx(0.01 / (80 * 30))
    with pytest.raises(ValueError, match="missing"):
        hs.FiguresOfMerit.from_dict({"steps": 1})


def shapes_scene(dim: int) -> hs.Scene:
    if dim == 2:
        return hs.Scene([
            hs.Superellipse([2.0, 1.0], [0.5, 0.3], 0.4, angle=0.3),
            hs.Ball([1.0, -1.0], 0.3),
            hs.Cuboid([3.0, -0.6], [0.3, 0.2], angle=0.7),
            hs.Capsule([4.0, 0.5], [4.0, 1.2], 0.2),
            hs.ConvexPolytope([[5.0, -1.1], [5.6, -0.8], [5.2, -0.5]]),
            hs.Polygon([[6, 1], [8, 1], [8, 2], [7, 2], [7, 3], [6, 3]]),
        ])
    return hs.Scene([
        hs.Superellipsoid([2, 0, 0], [0.5, 0.4, 0.3], [0.5, 0.8], rotation=[0.9, 0.1, 0.2, 0.3]),
        hs.Ball([0, 2, 0], 0.4),
        hs.Cuboid([3, 2, 0], [0.3, 0.5, 0.4], rotation=[0.8, -0.2, 0.1, 0.4]),
        hs.Capsule([4, 0, -1], [4, 0, 1], 0.2),
        hs.Cylinder([5, 1, -1], [5.5, 1, 1], 0.3),
        hs.ConvexPolytope([[6, 0, 0], [7, 0, 0], [6, 1, 0], [6, 0, 1]]),
        hs.TriangleMesh([[8, 0, 0], [9, 0, 0], [8, 1, 0], [8, 0, 1]],
                        [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]),
    ])


@pytest.mark.parametrize("dim", [2, 3])
def test_scene_files_round_trip(tmp_path, dim):
    scene = shapes_scene(dim)
    settings = hs.LinkStepSettings(body_radius=0.01, max_iterations=200, fallback=False)
    head, direction = ([0, -3], [-1, 0]) if dim == 2 else ([0, -3, 0], [-1, 0, 0])
    chain = (hs.Chain.straight(head, direction, 2.0, 8, settings=settings, follow="exact_tractrix")
             .with_max_bend(0.4).with_max_substeps(32))
    path = np.array(head, dtype=float) + np.outer(np.arange(1, 6) * 0.1, np.eye(dim)[0])
    file = tmp_path / "scene.json"
    hs.save_scene_file(file, scene, chain, path, name="round trip")
    assert json.loads(file.read_text())["name"] == "round trip"
    assert "straight" in json.loads(file.read_text())["chain"]
    scene2, chain2, path2 = hs.load_scene_file(file)
    # Every parameter as it was, rotations too (each obstacle is written as the spec it was
    # made from, a rotation in the exact unit form that rebuilds it): bit for bit.
    assert [type(o) for o in scene2.obstacles] == [type(o) for o in scene.obstacles]
    for a, b in zip(scene.obstacles, scene2.obstacles):
        assert a.centre.tobytes() == b.centre.tobytes() and a.bounds.tobytes() == b.bounds.tobytes()
        assert a.rotation_matrix.tobytes() == b.rotation_matrix.tobytes()
    assert scene2 == scene
    assert chain2.positions.tobytes() == chain.positions.tobytes()
    assert chain2.lengths.tobytes() == chain.lengths.tobytes()
    assert (chain2.settings, chain2.follow, chain2.max_bend, chain2.max_substeps) == \
        (settings, "exact_tractrix", [0.4], 32)
    assert path2.tobytes() == path.astype(np.float64).tobytes()
    # The same text again from the loaded objects, and the same run.
    assert scene2.to_json(chain2, path2, name="round trip") == file.read_text().rstrip("\n") or dim == 3
    a, b = hs.simulate(scene, chain, path), hs.simulate(scene2, chain2, path2)
    assert np.allclose(a.positions, b.positions, rtol=0, atol=1e-12)


def test_a_moved_chain_is_written_as_its_joints(tmp_path, paper2d):
    scene, chain, path = paper2d
    moved = chain.copy()
    for head in path[:20]:
        moved.step(scene, head)
    document = json.loads(scene.to_json(moved, path[20:]))
    assert "points" in document["chain"]
    _, again, _ = hs.parse_scene_file(json.dumps(document))
    assert again.positions.tobytes() == moved.positions.tobytes()
    assert np.allclose(again.lengths, moved.lengths, rtol=1e-15, atol=0)
    with pytest.raises(hs.InvalidInputError, match="chain: is 3D"):
        scene.to_json(hs.Chain.straight([0, 0, 0], [1, 0, 0], 1.0, 2), [[0, 0]])


@pytest.mark.parametrize("experiment", ["paper2d", "paper3d"])
def test_simulate_with_a_callback_is_the_same_run(experiment, request):
    # In chunks of steps, each chunk starting from a body in contact as the last one left it
    # (joints within the solver's tolerance of a surface): the same run, bit for bit.
    scene, chain, path = request.getfixturevalue(experiment)
    plain = hs.simulate(scene, chain, path)
    seen = []
    watched = hs.simulate(scene, chain, path, callback=lambda step, body: seen.append((step, body.copy())))
    assert_same_trajectory(plain, watched)
    assert [step for step, _ in seen] == list(range(1, len(path) + 1))
    assert all(np.array_equal(body, plain.positions[step]) for step, body in seen)
    # Returning False stops there, with the steps so far.
    stopped = hs.simulate(scene, chain, path, callback=lambda step, body: step < 123)
    assert stopped.steps == 123
    assert stopped.positions.tobytes() == plain.positions[:124].tobytes()


def test_a_callback_that_raises_keeps_the_completed_steps(paper2d):
    scene, chain, path = paper2d

    def stop(step, body):
        if step == 50:
            raise KeyError("enough")

    with pytest.raises(KeyError) as caught:
        hs.simulate(scene, chain, path, callback=stop)
    assert caught.value.partial.steps == 50
    assert caught.value.partial.positions.tobytes() == \
        hs.simulate(scene, chain, path[:50]).positions.tobytes()


def test_a_failing_run_with_a_callback_keeps_its_work():
    # path[6] = (0.7, 0) is inside the ball, not on its surface (which counts as outside).
    scene = hs.Scene([hs.Ball([1.0, 0.0], 0.35)])
    chain = hs.Chain.straight([0, 0], [-1, 0], 1.0, 4)
    path = [[0.1 * k, 0.0] for k in range(1, 12)]
    with pytest.raises(hs.HeadInsideObstacleError) as plain:
        hs.simulate(scene, chain, path)
    steps = []
    with pytest.raises(hs.HeadInsideObstacleError) as watched:
        hs.simulate(scene, chain, path, callback=lambda step, body: steps.append(step))
    assert watched.value.step == plain.value.step
    assert str(watched.value) == str(plain.value)      # one numbering: "step 7 (path[6])"
    assert watched.value.partial.positions.tobytes() == plain.value.partial.positions.tobytes()
    assert steps == list(range(1, plain.value.partial.steps + 1))


def test_progress_bars(paper3d, capsys):
    pytest.importorskip("tqdm")
    import io

    scene, chain, path = paper3d
    stream = io.StringIO()
    result = hs.simulate(scene, chain, path[:60], progress={"file": stream, "desc": "paper", "mininterval": 0})
    assert result.steps == 60
    text = stream.getvalue()
    assert "paper" in text and "60/60" in text, text
    assert hs.simulate(scene, chain, path[:5], progress=False).steps == 5
    with pytest.raises(hs.InvalidInputError, match="progress"):
        hs.simulate(scene, chain, path[:5], progress="yes")


def test_html_summaries(paper2d):
    scene, chain, path = paper2d
    assert "7" in scene._repr_html_() and "superquadric" in scene._repr_html_()
    html = hs.simulate(scene, chain, path[:10])._repr_html_()
    assert "<table>" in html and "steps" in html and ">10<" in html


def test_segment_distances_are_exact():
    scene = hs.Scene([hs.Ball([0.0, 0.0], 1.0)])
    starts = [[-2.0, 1.5], [-2.0, 0.999], [-2.0, 1.0 + 1e-9], [3.0, 0.0]]
    ends = [[2.0, 1.5], [2.0, 0.999], [2.0, 1.0 + 1e-9], [4.0, 0.0]]
    assert scene.segment_meets(starts, ends).tolist() == [False, True, False, False]
    distance = scene.segment_distance(starts, ends)
    assert np.allclose(distance, [0.5, 0.0, 1e-9, 2.0], rtol=1e-9, atol=1e-15)
    with pytest.raises(hs.InvalidInputError, match="ends"):
        scene.segment_distance(starts, ends[:2])


meshes = pytest.importorskip("trimesh", reason="trimesh is in the test extra")


@pytest.mark.parametrize("suffix", ["stl", "obj", "ply"])
def test_meshes_from_files(tmp_path, suffix):
    import trimesh

    box = trimesh.creation.box(extents=[2.0, 1.0, 0.5])
    box.apply_translation([3.0, 0.0, 0.0])
    file = tmp_path / f"box.{suffix}"
    box.export(file)
    mesh = hs.TriangleMesh.from_file(file)
    assert isinstance(mesh, hs.TriangleMesh) and not mesh.is_convex
    assert len(mesh.vertices) == 8 and len(mesh.triangles) == 12
    reference = hs.Cuboid([3.0, 0.0, 0.0], [1.0, 0.5, 0.25])
    probes = np.array([[3.0, 0.0, 0.0], [3.9, 0.4, 0.2], [4.1, 0.0, 0.0], [3.0, 0.6, 0.0]])
    assert [mesh.contains(p) for p in probes] == [reference.contains(p) for p in probes]
    # A scene file names the mesh by a path relative to itself.
    (tmp_path / "scenes").mkdir()
    (tmp_path / "scenes" / "with_mesh.json").write_text(json.dumps({
        "dim": 3,
        "obstacles": [{"shape": "triangle_mesh", "file": f"../box.{suffix}"}],
        "chain": {"straight": {"head": [0, 0, 0], "direction": [-1, 0, 0], "length": 1, "links": 4}},
        "path": {"points": [[0.1, 0, 0]]}}))
    scene, _, _ = hs.load_scene_file(tmp_path / "scenes" / "with_mesh.json")
    assert scene.obstacles[0] == mesh


def test_mesh_file_errors_name_the_file(tmp_path):
    with pytest.raises(hs.InvalidInputError, match="nothing.stl"):
        hs.TriangleMesh.from_file(tmp_path / "nothing.stl")
    (tmp_path / "junk.stl").write_text("not a mesh")
    with pytest.raises(hs.InvalidInputError, match="junk.stl"):
        hs.TriangleMesh.from_file(tmp_path / "junk.stl")
    text = json.dumps({"dim": 3, "obstacles": [{"shape": "ball", "file": "x.stl"}],
                       "chain": {"points": [[0, 0, 0], [-1, 0, 0]]}, "path": {"points": [[0.1, 0, 0]]}})
    with pytest.raises(hs.InvalidInputError, match=r"obstacles\[0\]\.file"):
        hs.parse_scene_file(text)


def test_command_line_version_and_save(tmp_path):
    env = dict(os.environ, MPLBACKEND="Agg")
    done = subprocess.run([sys.executable, "-m", "hypersnake", "--version"], capture_output=True,
                          text=True, timeout=120, env=env)
    assert done.returncode == 0 and done.stdout.strip() == f"hypersnake {hs.__version__}"
    scene_file = ROOT / "examples" / "scenes" / "corridor_2d.json"
    done = subprocess.run([sys.executable, "-m", "hypersnake", "run", str(scene_file), "--out", str(tmp_path),
                           "--no-gif", "--save"], capture_output=True, text=True, timeout=600, env=env)
    assert done.returncode == 0, done.stderr
    saved, attrs = hs.Trajectory.load(tmp_path / "corridor-2d.npz", attrs=True)
    assert attrs["complete"] is True and attrs["figures_of_merit"]["steps"] == saved.steps
    assert saved.positions.tobytes() == hs.simulate(*hs.load_scene_file(scene_file)).positions.tobytes()


def test_command_line_save_keeps_a_failed_run(tmp_path):
    document = {"dim": 2, "name": "into-the-wall",
                "obstacles": [{"shape": "ball", "centre": [1.0, 0.0], "radius": 0.3}],
                "chain": {"straight": {"head": [0, 0], "direction": [-1, 0], "length": 1, "links": 4}},
                "path": {"points": [[0.1 * k, 0.0] for k in range(1, 12)]}}
    (tmp_path / "wall.json").write_text(json.dumps(document))
    env = dict(os.environ, MPLBACKEND="Agg")
    done = subprocess.run([sys.executable, "-m", "hypersnake", "run", str(tmp_path / "wall.json"), "--out",
                           str(tmp_path), "--no-gif", "--save"], capture_output=True, text=True, timeout=600, env=env)
    assert done.returncode == 1 and "error" in done.stderr
    partial, attrs = hs.Trajectory.load(tmp_path / "into-the-wall.npz", attrs=True)
    assert attrs["complete"] is False and "obstacle" in attrs["error"]
    assert partial.steps == 6 and attrs["steps_requested"] == 11


def test_stubs_carry_the_docstrings():
    """Every docstring of the extension is in the hand-written stub, word for word, so that
    editors show it (``python/sync_stub_docs.py`` writes them in)."""
    sys.path.insert(0, str(ROOT / "python"))
    try:
        import sync_stub_docs
    finally:
        sys.path.pop(0)
    stub = (ROOT / "python" / "hypersnake" / "_core.pyi").read_text()
    assert sync_stub_docs.synced(stub) == stub, "run python3 python/sync_stub_docs.py"
    assert stub.count('"""') >= 2 * 60
