"""Pickling (so multiprocessing, Dask and Ray can ship the objects), GIL release, and
simulate_batch against a loop."""

from __future__ import annotations

import concurrent.futures
import multiprocessing
import pickle
import threading
import time

import numpy as np
import pytest

import hypersnake as hs


def round_trip(value):
    return pickle.loads(pickle.dumps(value, protocol=pickle.HIGHEST_PROTOCOL))


def test_obstacles_and_scenes_pickle_exactly(paper2d, paper3d):
    for scene, _, _ in (paper2d, paper3d):
        again = round_trip(scene)
        assert again == scene and again.dim == scene.dim
        for a, b in zip(scene.obstacles, again.obstacles):
            assert a == b
            assert a.rotation_matrix.tobytes() == b.rotation_matrix.tobytes()
    empty = round_trip(hs.Scene(dim=3))
    assert empty.dim == 3 and len(empty) == 0
    odd = hs.Superellipsoid([1, 2, 3], [1, 2, 3], [0.3, 0.7], rotation=[0.3, -0.2, 0.9, 0.1])
    assert round_trip(odd) == odd


def test_small_values_pickle():
    settings = hs.LinkStepSettings(angle_tolerance=1e-10, max_iterations=50,
                                   contact_tolerance=1e-8, fallback=False)
    assert round_trip(settings) == settings
    report = hs.StepReport(3, 0.25, 17, 1)
    assert round_trip(report) == report


def test_chains_pickle_exactly(paper2d, paper3d):
    for scene, chain, path in (paper2d, paper3d):
        again = round_trip(chain)
        assert again.lengths.tobytes() == chain.lengths.tobytes()
        assert again.positions.tobytes() == chain.positions.tobytes()
        assert again.settings == chain.settings
        a = hs.simulate(scene, chain, path).positions
        b = hs.simulate(scene, again, path).positions
        assert a.tobytes() == b.tobytes()
    bent = hs.Chain.from_points([[0, 0], [-1, 0.3], [-1.7, -2]], settings=hs.LinkStepSettings(max_iterations=40))
    again = round_trip(bent)
    assert again.lengths.tobytes() == bent.lengths.tobytes() and again.settings.max_iterations == 40


def _steps(chain, scene, path):
    """The chain's joints after each step along `path`, as bytes."""
    out = []
    for head in path:
        chain.step(scene, head)
        out.append(chain.positions.tobytes())
    return out


def _continue_after_pickle(payload):
    """(A spawned worker.) Unpickles a chain and a scene and steps along the rest of the path."""
    chain, scene, path = pickle.loads(payload)
    return _steps(chain, scene, path)


def test_a_stepped_chain_pickles_bit_for_bit_and_goes_on_as_the_original(paper2d, paper3d):
    """A chain stepped along part of a path, pickled, goes on exactly as the original: its
    lengths are kept as they were (not recomputed from joints that differ from them in the last
    bits), in this process and in a spawned one (as Dask and multiprocessing ship objects)."""
    payloads, expected = [], []
    for scene, chain, path in (paper2d, paper3d):
        stepper = chain.copy()
        for head in path[:120]:
            stepper.step(scene, head)
        distances = np.linalg.norm(np.diff(stepper.positions, axis=0), axis=1)
        assert (distances != stepper.lengths).any()   # a case the restore once got wrong
        again = round_trip(stepper)
        assert again.lengths.tobytes() == stepper.lengths.tobytes()
        for head in path[120:140]:
            a, b = stepper.step(scene, head), again.step(scene, head)
            assert a == b and stepper.positions.tobytes() == again.positions.tobytes()
        payloads.append(pickle.dumps((stepper, scene, path[140:200])))
        expected.append(_steps(stepper.copy(), scene, path[140:200]))
    with concurrent.futures.ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("spawn")) as pool:
        assert list(pool.map(_continue_after_pickle, payloads)) == expected


def test_arms_and_joint_angles_pickle_exactly():
    # An arm keeps its chain's joint limits through a pickle (and into to_chain).
    arm = hs.FixedBaseChain(hs.Chain.straight([0, 4], [0, -1], 4.0, 8).with_max_bend(0.2))
    again = round_trip(arm)
    assert again.max_bend == arm.max_bend == [0.2] and again.to_chain().max_bend == [0.2]
    free = hs.Scene([], dim=2)
    a, b = arm.reach(free, [2, 2]), again.reach(free, [2, 2])
    assert (a.status, a.passes) == (b.status, b.passes)
    assert arm.positions.tobytes() == again.positions.tobytes()
    # 2D joint angles: the base rotation itself, not its angle turned back into one.
    rng = np.random.default_rng(1)
    for _ in range(300):
        points = np.cumsum(rng.normal(size=(6, 2)), axis=0)
        angles = hs.JointAngles.from_positions(points, base=float(rng.uniform(-3, 3)))
        copy = round_trip(angles)
        assert copy.base == angles.base
        assert copy.positions().tobytes() == angles.positions().tobytes()


def test_stepped_chain_pickles_with_its_step_count(paper2d):
    scene, chain, path = paper2d
    stepper = chain.copy()
    for head in path[:10]:
        stepper.step(scene, head)
    again = round_trip(stepper)
    assert again.steps_taken == 10
    assert np.array_equal(again.positions, stepper.positions)
    assert np.allclose(again.lengths, stepper.lengths, rtol=1e-12)
    # Step numbers in errors go on from there.
    inside = scene.obstacles[0].centre
    with pytest.raises(hs.HeadInsideObstacleError) as info:
        again.step(scene, inside)
    assert info.value.step == 11 and "step 11" in str(info.value)


def test_trajectory_pickles(paper3d):
    scene, chain, path = paper3d
    result = hs.simulate(scene, chain, path[:50])
    again = round_trip(result)
    for name in ("positions", "lengths", "links_in_contact", "min_clearance", "iterations",
                 "fallbacks", "link_contacts"):
        a, b = getattr(result, name), getattr(again, name)
        assert a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes(), name


def _simulate_in_worker(job):
    scene, chain, path = job
    return hs.simulate(scene, chain, path).positions


def test_multiprocessing_gives_the_same_answer(paper2d):
    scene, chain, path = paper2d
    context = multiprocessing.get_context("spawn")
    with concurrent.futures.ProcessPoolExecutor(max_workers=1, mp_context=context) as pool:
        remote = pool.submit(_simulate_in_worker, (scene, chain, path)).result(timeout=120)
    assert remote.tobytes() == hs.simulate(scene, chain, path).positions.tobytes()


def long_path(path, repeats):
    """The paper's head path there and back, ``repeats`` times (a long simulation)."""
    there_and_back = np.concatenate([path, path[::-1]])
    return np.concatenate([there_and_back] * repeats)


def count_while(call):
    """Runs ``call`` in a thread while this thread counts; returns (counts during, seconds)."""
    counter = 0
    done = threading.Event()

    def work():
        try:
            call()
        finally:
            done.set()

    worker = threading.Thread(target=work)
    start = time.perf_counter()
    worker.start()
    while not done.is_set():
        counter += 1
    seconds = time.perf_counter() - start
    worker.join()
    return counter, seconds


def test_gil_is_released_during_simulate(paper3d):
    scene, chain, path = paper3d
    path = long_path(path, 4)
    # Another Python thread must keep making progress while simulate runs. With the GIL held
    # for the whole call, the counting loop would stall for its whole duration (it could only
    # run in the few moments before and after the call).
    counts, seconds = count_while(lambda: hs.simulate(scene, chain, path))
    rate_alone = _count_rate()
    assert seconds > 0.02, "the simulation was too short to tell"
    assert counts > 0.2 * rate_alone * seconds, (counts, seconds, rate_alone)


def test_gil_is_released_during_simulate_batch(paper3d):
    scene, chain, path = paper3d
    jobs = [(scene, chain, path)] * 4
    counts, seconds = count_while(lambda: hs.simulate_batch(jobs))
    assert counts > 0.2 * _count_rate() * seconds


def test_gil_is_released_during_long_point_queries():
    scene = hs.Scene([hs.Superellipse([0, 0], [1, 1], 0.5), hs.Ball([3, 0], 1.0)])
    points = np.random.default_rng(0).normal(size=(1_000_000, 2))
    for query in (scene.clearance, scene.obstacles[0].gauge, scene.obstacles[0].support):
        counts, seconds = count_while(lambda: query(points))
        assert seconds > 0.02, "the query was too short to tell"
        assert counts > 0.2 * _count_rate() * seconds, query


def _count_rate() -> float:
    counter = 0
    start = time.perf_counter()
    while time.perf_counter() - start < 0.05:
        counter += 1
    return counter / (time.perf_counter() - start)


def test_simulate_batch_equals_a_loop(paper2d, paper3d):
    scene2, chain2, path2 = paper2d
    scene3, chain3, path3 = paper3d
    loose = hs.LinkStepSettings(contact_tolerance=1e-8)
    jobs = [
        (scene2, chain2, path2),
        (scene3, chain3, path3),
        (scene2, chain2, path2[:100]),
        (scene3, chain3, path3[:150], loose),
        [scene2, chain2, path2[::2].tolist(), None],
        (scene3, chain3, path3[::-1].copy()),
    ]
    batch = hs.simulate_batch(jobs)
    assert len(batch) == len(jobs)
    for job, result in zip(jobs, batch):
        alone = hs.simulate(*job)
        for name in ("positions", "links_in_contact", "min_clearance", "iterations",
                     "fallbacks", "link_contacts"):
            assert getattr(alone, name).tobytes() == getattr(result, name).tobytes(), name
    assert hs.simulate_batch([]) == []


def test_simulate_batch_errors(paper2d):
    scene, chain, path = paper2d
    inside = np.array([scene.obstacles[0].centre])
    jobs = [(scene, chain, path[:10]), (scene, chain, inside), (scene, chain, inside)]
    with pytest.raises(hs.HeadInsideObstacleError) as info:
        hs.simulate_batch(jobs)
    assert info.value.job == 1 and info.value.step == 1
    results = hs.simulate_batch(jobs, return_exceptions=True)
    assert isinstance(results[0], hs.Trajectory)
    assert isinstance(results[1], hs.HeadInsideObstacleError) and results[1].job == 1
    assert results[2].job == 2 and results[2].partial.steps == 0
    with pytest.raises(hs.InvalidInputError, match=r"jobs\[0\]"):
        hs.simulate_batch([(scene, chain)])
    with pytest.raises(hs.InvalidInputError, match=r"jobs\[1\]\.path") as info:
        hs.simulate_batch([(scene, chain, path), (scene, chain, np.zeros((3, 3)))])
    assert info.value.job == 1
    # Bad input fails its own job only: in its place with return_exceptions, the rest run.
    mixed = hs.simulate_batch(
        [(scene, chain, path[:5]), (scene, chain, np.zeros((3, 3))), (scene,), (scene, chain, path[:7])],
        return_exceptions=True,
    )
    assert [type(r) for r in mixed] == [hs.Trajectory, hs.InvalidInputError, hs.InvalidInputError, hs.Trajectory]
    assert (mixed[1].job, mixed[2].job) == (1, 2) and "jobs[2]" in str(mixed[2])
    assert (mixed[0].steps, mixed[3].steps) == (5, 7)
    # The caller's own error (here from its generator) is no job's: it stops the batch.
    def jobs():
        yield (scene, chain, path[:5])
        raise RuntimeError("the caller's generator failed")

    with pytest.raises(RuntimeError, match="generator"):
        hs.simulate_batch(jobs(), return_exceptions=True)
    # The first failure in input order is the one raised, a run's or an input's.
    with pytest.raises(hs.HeadInsideObstacleError) as info:
        hs.simulate_batch([(scene, chain, inside), (scene, chain, np.zeros((3, 3)))])
    assert info.value.job == 0
