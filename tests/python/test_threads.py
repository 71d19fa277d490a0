"""Eight Python threads on shared scene objects give exactly the serial results: whole
simulations, streamed steps on per-thread chains, batches, queries, and errors (whose
attributes belong to the thread that raised them). One chain stepped from eight threads at
once loses no step and corrupts nothing. (``test_pickle_and_threads.py`` shows that the GIL is
released; this file shows that releasing it is safe.)"""

from __future__ import annotations

import threading

import numpy as np
import pytest

import hypersnake as hs

THREADS = 8


def run_in_threads(work, count=THREADS):
    """Runs ``work(k)`` for k in range(count), all started together; returns the results in
    order, re-raising the first exception a thread raised."""
    results = [None] * count
    failures = []
    barrier = threading.Barrier(count)

    def body(k):
        try:
            barrier.wait()
            results[k] = work(k)
        except BaseException as error:  # noqa: BLE001 - handed back to the main thread
            failures.append(error)

    threads = [threading.Thread(target=body, args=(k,)) for k in range(count)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join(timeout=600)
        assert not thread.is_alive(), "a thread hung"
    if failures:
        raise failures[0]
    return results


FIELDS = ("positions", "links_in_contact", "min_clearance", "iterations", "fallbacks", "link_contacts")


def identical(a, b):
    return all(getattr(a, f).tobytes() == getattr(b, f).tobytes() for f in FIELDS)


def jobs_for(experiment):
    """Eight different jobs on the same scene and chain objects: other path lengths, other
    directions, other settings."""
    scene, chain, path = experiment
    n = len(path)
    loose = hs.LinkStepSettings(contact_tolerance=1e-8)
    return [
        (scene, chain, path, None),
        (scene, chain, path[: n // 2], None),
        (scene, chain, path[::-1].copy(), None),
        (scene, chain, path, loose),
        (scene, chain, path[::2], None),
        (scene, chain, path[n // 4:], None),
        (scene, chain, path[: n // 3], loose),
        (scene, chain, path, None),
    ]


def safe_simulate(scene, chain, path, settings):
    try:
        return hs.simulate(scene, chain, path, settings)
    except hs.HypersnakeError as error:  # a reversed path may start inside nothing, or not
        return error


def same_outcome(a, b):
    if isinstance(a, hs.HypersnakeError):
        return (type(a) is type(b) and str(a) == str(b) and (a.step, a.link) == (b.step, b.link)
                and identical(a.partial, b.partial))
    return identical(a, b)


@pytest.mark.parametrize("which", ["2d", "3d"])
def test_simulate_in_eight_threads_equals_serial(which, paper2d, paper3d):
    experiment = paper2d if which == "2d" else paper3d
    scene, chain, path = experiment
    if which == "3d":
        path = path[:150]
    jobs = jobs_for((scene, chain, path))
    serial = [safe_simulate(*job) for job in jobs]
    before = chain.positions.copy()
    threaded = run_in_threads(lambda k: safe_simulate(*jobs[k]))
    for k, (a, b) in enumerate(zip(serial, threaded)):
        assert same_outcome(a, b), f"job {k} differs"
    # Shared objects are left as they were.
    assert np.array_equal(chain.positions, before) and chain.steps_taken == 0


def test_streamed_steps_in_eight_threads_equal_serial(paper2d, paper3d):
    """Each thread streams its own copy of the chain through the shared scene, with its own
    head path (offset per thread)."""

    def stream(experiment, k, steps):
        scene, chain, path = experiment
        mine = chain.copy()
        reports = []
        shift = np.zeros(scene.dim)
        shift[1] = 0.01 * k
        for head in path[:steps] + shift:
            try:
                reports.append(mine.step(scene, head))
            except hs.HypersnakeError as error:
                reports.append((type(error).__name__, error.step, str(error)))
        return mine.positions.tobytes(), mine.steps_taken, reports

    for experiment, steps in ((paper2d, 300), (paper3d, 60)):
        serial = [stream(experiment, k, steps) for k in range(THREADS)]
        threaded = run_in_threads(lambda k: stream(experiment, k, steps))
        assert serial == threaded


def test_batches_from_eight_threads_equal_serial(paper2d):
    scene, chain, path = paper2d
    jobs = [(scene, chain, path[: 60 * (k + 1)]) for k in range(4)]
    serial = hs.simulate_batch(jobs)
    threaded = run_in_threads(lambda k: hs.simulate_batch(jobs))
    for results in threaded:
        assert all(identical(a, b) for a, b in zip(serial, results))


def test_queries_from_eight_threads_equal_serial(paper3d):
    scene, _, _ = paper3d
    rng = np.random.default_rng(5)
    points = rng.uniform(-5, 35, size=(20_000, 3))
    serial = scene.clearance(points)
    obstacle = scene.obstacles[0]
    serial_gauge = obstacle.gauge(points)

    def query(k):
        order = np.roll(np.arange(len(points)), 1000 * k)
        return scene.clearance(points[order]), obstacle.gauge(points[order]), order

    for clearance, gauge, order in run_in_threads(query):
        assert clearance.tobytes() == serial[order].tobytes()
        assert gauge.tobytes() == serial_gauge[order].tobytes()


def test_errors_raised_in_threads_carry_their_own_attributes():
    """Each thread drives its head into the obstacle at a different step: every error names its
    own step and holds its own partial trajectory."""
    scene = hs.Scene([hs.Superellipse([3.0, 0.0], [0.5, 0.5], 1.0)])
    chain = hs.Chain.straight([0, 0], [-1, 0], 1.0, 5)

    def run(k):
        # Thread k starts k + 1 head positions further back: it fails k + 1 steps later
        # (0.01 off the grid, so that no head lands on the obstacle's edge).
        path = [[0.05 * (j - k - 1) + 0.01, 0.0] for j in range(1, 120)]
        with pytest.raises(hs.HeadInsideObstacleError) as info:
            hs.simulate(scene, chain, path)
        return info.value

    serial = [run(k) for k in range(THREADS)]
    threaded = run_in_threads(run)
    steps = [error.step for error in threaded]
    assert steps == [error.step for error in serial]
    assert len(set(steps)) == THREADS
    for a, b in zip(serial, threaded):
        assert str(a) == str(b) and a.partial.steps == b.step - 1
        assert a.partial.positions.tobytes() == b.partial.positions.tobytes()


def test_one_chain_stepped_from_eight_threads_loses_nothing(paper2d):
    """Eight threads step the same chain object: every call either takes a whole step or raises
    an ordinary exception, the step count is the number of steps taken, and the chain stays a
    valid body (exact link lengths, every joint clear)."""
    scene, chain, path = paper2d
    shared = chain.copy()
    lengths = shared.lengths.copy()

    def work(k):
        taken = 0
        for head in path[:100]:
            try:
                shared.step(scene, head)
                taken += 1
            except Exception:  # noqa: BLE001 - a refused concurrent call is allowed, a crash is not
                pass
        return taken

    taken = sum(run_in_threads(work))
    assert shared.steps_taken == taken > 0
    joints = shared.positions
    links = np.linalg.norm(np.diff(joints, axis=0), axis=1)
    assert np.allclose(links, lengths, rtol=1e-12, atol=0)
    assert (scene.clearance(joints[1:]) >= -1e-9).all()
