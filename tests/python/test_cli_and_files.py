"""The command line end to end, scene files, and the pictures."""

from __future__ import annotations

import json
import re
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import hypersnake as hs

from conftest import EXAMPLES, ROOT

PNG = b"\x89PNG\r\n\x1a\n"
GIF = (b"GIF87a", b"GIF89a")


def run_cli(*args: str, cwd: pathlib.Path = ROOT) -> subprocess.CompletedProcess:
    env = dict(os.environ, MPLBACKEND="Agg")
    return subprocess.run([sys.executable, "-m", "hypersnake", *args], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=600)


def assert_png(path: pathlib.Path) -> None:
    assert path.is_file() and path.read_bytes()[:8] == PNG, path


def assert_gif(path: pathlib.Path) -> None:
    data = path.read_bytes()
    assert path.is_file() and data[:6] in GIF, path
    from PIL import Image

    with Image.open(path) as image:
        assert image.n_frames > 1


def test_paper_command(tmp_path):
    done = run_cli("paper", "--out", str(tmp_path), "--frames", "6")
    assert done.returncode == 0, done.stderr
    for name in ("paper-2d", "paper-3d"):
        assert_png(tmp_path / f"{name}_snapshots.png")
        assert_gif(tmp_path / f"{name}.gif")
    text = done.stdout
    for needle in ("max relative link-length error", "min clearance", "steps with contact",
                   "time per link step", "mean displacement per step", "tail/first"):
        assert text.count(needle) == 2, (needle, text)
    # Both scenes again in whole-body mode: the segments keep the radius, where the paper's
    # rule lets them cut into the obstacles.
    assert_png(tmp_path / "paper-2d_whole_body.png")
    assert text.count("joints only (the paper's rule): segments cut into obstacles at") == 2
    gaps = re.findall(r"min segment clearance - r = (\S+),", text)
    assert len(gaps) == 2 and all(float(gap) >= -1e-9 for gap in gaps), text
    assert text.count("segments inside at 0 steps") == 2


@pytest.mark.parametrize("scene_file", sorted(EXAMPLES.glob("*.json")), ids=lambda p: p.name)
def test_run_command_on_the_examples(tmp_path, scene_file):
    done = run_cli("run", str(scene_file), "--out", str(tmp_path), "--frames", "4")
    assert done.returncode == 0, done.stderr
    name = json.loads(scene_file.read_text())["name"]
    assert_png(tmp_path / f"{name}_snapshots.png")
    assert_gif(tmp_path / f"{name}.gif")
    assert "max relative link-length error" in done.stdout


def test_console_script_is_installed():
    import shutil

    script = shutil.which("hypersnake")
    if script is None:
        pytest.skip("the console script is not on PATH (package not installed with pip?)")
    done = subprocess.run([script, "--help"], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0 and "paper" in done.stdout and "run" in done.stdout


def test_bad_scene_file_names_the_field(tmp_path):
    text = (EXAMPLES / "corridor_2d.json").read_text()
    cases = {
        "semi_axes": text.replace('"semi_axes"', '"semiaxes"', 1),
        "exponents": text.replace('"exponents": [0.3]', '"exponents": [1.7]'),
        "expected 2 numbers": text.replace('"centre": [3.3, 1.2]', '"centre": [3.3]'),
        "line": text.replace('"links": 24', '"links": "many"'),
        "straight": text.replace('"straight"', '"strait"'),
    }
    for needle, bad in cases.items():
        with pytest.raises(hs.InvalidInputError) as info:
            hs.parse_scene_file(bad)
        assert needle in str(info.value), (needle, str(info.value))
    broken = tmp_path / "broken.json"
    broken.write_text(cases["semi_axes"])
    done = run_cli("run", str(broken), "--out", str(tmp_path))
    assert done.returncode == 1 and "semiaxes" in done.stderr
    missing = run_cli("run", str(tmp_path / "nope.json"), "--out", str(tmp_path))
    assert missing.returncode == 1 and "nope.json" in missing.stderr


def test_scene_file_loads_what_it_says():
    scene, chain, path = hs.load_scene_file(EXAMPLES / "corridor_2d.json")
    assert scene.dim == 2
    assert len(scene) == 4 and chain.links == 24 and np.allclose(chain.lengths, 4.0 / 24)
    assert path.shape == (280, 2)
    assert scene.obstacles[1] == hs.Superellipse([5.7, 2.3], [1.229, 0.614], 1.0, angle=0.6)
    assert np.array_equal(path, hs.rounded_polyline(
        [[0.0, 0.0], [4.5, 0.0], [4.5, 3.5], [10.0, 3.5], [10.0, 0.5]], 1.2, 0.05, 280))
    scene3, chain3, path3 = hs.load_scene_file(str(EXAMPLES / "tube_3d.json"))
    assert scene3.dim == 3 and chain3.links == 30
    # Quaternions are normalised; Euler angles give a rotation.
    assert np.isclose(np.linalg.norm(scene3.obstacles[1].quaternion), 1.0)
    points = hs.parse_scene_file(json.dumps({
        "dim": 3, "chain": {"points": [[0, 0, 0], [-1, 0, 0]]},
        "path": {"points": [[0.5, 0, 0]]}, "settings": {"fallback": False}}))
    assert points[1].settings.fallback is False and points[2].shape == (1, 3)


def test_examples_run_cleanly():
    for scene_file in sorted(EXAMPLES.glob("*.json")):
        scene, chain, path = hs.load_scene_file(scene_file)
        result = hs.simulate(scene, chain, path)
        assert result.max_link_length_error() < 1e-12
        assert scene.clearance(result.positions.reshape(-1, scene.dim)).min() >= -1e-9
        assert result.links_in_contact.max() > 0, f"{scene_file.name}: the body never touches"


def test_plotting_functions(tmp_path, paper2d, paper3d):
    from matplotlib.animation import FuncAnimation
    from matplotlib.figure import Figure

    from hypersnake.plotting import obstacle_outline, obstacle_surface

    for scene, chain, path in (paper2d, paper3d):
        result = hs.simulate(scene, chain, path[:60])
        fig = hs.plot_snapshots(scene, result, [0, 30, 60], out=tmp_path / f"{scene.dim}.png", title="t")
        assert fig.axes and (tmp_path / f"{scene.dim}.png").read_bytes()[:8] == PNG
        motion = hs.animate(scene, result, tmp_path / f"{scene.dim}.gif", frames=3)
        assert isinstance(motion, FuncAnimation)
        assert open(tmp_path / f"{scene.dim}.gif", "rb").read(6) in GIF
        assert "<script" in motion.to_jshtml()
        with pytest.raises(ValueError):
            hs.plot_snapshots(scene, result, [100])
        with pytest.raises(ValueError, match="gif"):
            hs.animate(scene, result, tmp_path / "a.avi")
        # Into axes of one's own figure: both panels drawn, nothing else made.
        own = Figure()
        left = own.add_subplot(1, 2, 1, projection="3d" if scene.dim == 3 else None)
        right = own.add_subplot(1, 2, 2, projection="3d" if scene.dim == 3 else None)
        assert hs.plot_snapshots(scene, result, [0, 60], ax=left) is own
        hs.plot_reach(scene, result.positions[[10, 20]], result.positions[[10, 20], 0], ax=right)
        assert len(left.lines) >= 3 and len(right.lines) >= 2
        with pytest.raises(ValueError, match="axes"):
            hs.plot_snapshots(scene, result, ax=Figure().add_subplot(1, 1, 1, projection="3d" if scene.dim == 2 else None))
    # Every outline is on its obstacle's surface.
    for obstacle in paper2d[0].obstacles:
        assert np.allclose(obstacle.gauge(obstacle_outline(obstacle)), 1.0)
    for obstacle in paper3d[0].obstacles:
        vertices, triangles = obstacle_surface(obstacle, 12)
        assert np.allclose(obstacle.gauge(vertices), 1.0) and triangles.max() < len(vertices)


def test_mp4_with_ffmpeg_or_a_clear_error(tmp_path, paper2d):
    from matplotlib import animation

    scene, chain, path = paper2d
    result = hs.simulate(scene, chain, path[:20])
    if animation.writers.is_available("ffmpeg"):
        hs.animate(scene, result, tmp_path / "a.mp4", frames=4)
        assert (tmp_path / "a.mp4").read_bytes()[4:8] == b"ftyp"
    else:
        with pytest.raises(RuntimeError, match="ffmpeg"):
            hs.animate(scene, result, tmp_path / "a.mp4", frames=4)


def test_the_camera_follows_the_body(paper3d):
    """The 3D animation's view holds the body at every frame, and is much smaller than the
    box of the whole motion (the old view, a thin line in a big empty cube)."""
    from hypersnake.plotting import _box, _camera

    scene, chain, path = paper3d
    positions = hs.simulate(scene, chain, path).positions
    chosen = np.unique(np.linspace(0, len(path), 60).round().astype(np.int64))
    views = _camera(positions, chosen, 0.0)
    for view, k in zip(views, chosen):
        assert np.all(positions[k] >= view[0] - 1e-9) and np.all(positions[k] <= view[1] + 1e-9), k
    whole = _box(positions, 0.0)
    assert np.median(views[:, 1] - views[:, 0]) < 0.75 * np.max(whole[1] - whole[0])


def test_body_radius_is_drawn_as_capsules(paper2d):
    from matplotlib.collections import PatchCollection

    scene, chain, path = paper2d
    body = hs.Chain.from_points(chain.positions, settings=hs.LinkStepSettings(body_radius=0.05))
    result = hs.simulate(scene, body, path[:40])
    fig = hs.plot_snapshots(scene, result, [0, 40], body_radius=0.05)
    capsules = [c for c in fig.axes[0].collections if isinstance(c, PatchCollection)]
    assert len(capsules) == 2 and all(len(c.get_paths()) == 30 for c in capsules)
    outline = capsules[0].get_paths()[0].vertices
    link = hs.Capsule(result.positions[0, 0], result.positions[0, 1], 0.05)
    assert np.allclose(link.gauge(outline[:-1]), 1.0)
