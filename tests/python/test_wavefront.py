"""`simulate(..., threads=N)`: one body on several threads gives the serial result exactly,
and the same error with the same partial trajectory."""

from __future__ import annotations

import numpy as np
import pytest

import hypersnake as hs


def _long_body_scene():
    # 2,500 links of 0.02 along -x; discs beside the path the head takes along +x and round a
    # corner round a disc just inside the turn, which the body cuts and presses against.
    chain = hs.Chain.straight([0.0, 0.0], [-1.0, 0.0], 50.0, 2500)
    discs = [hs.Superellipse([x, 0.45], [0.4, 0.4], 1.0) for x in np.arange(-40.0, 0.0, 2.0)]
    path = hs.rounded_polyline([[0, 0], [4, 0], [4, 4]], radius=1.0, spacing=0.05, steps=150)
    return hs.Scene(discs + [hs.Superellipse([3.0, 1.0], [0.97, 0.97], 1.0)]), chain, path


@pytest.mark.parametrize("threads", [2, 3])
def test_several_threads_give_the_serial_trajectory(threads: int) -> None:
    scene, chain, path = _long_body_scene()
    serial = hs.simulate(scene, chain, path)
    parallel = hs.simulate(scene, chain, path, threads=threads)
    assert int(serial.links_in_contact.max()) > 0
    for name in ("positions", "links_in_contact", "min_clearance", "iterations", "fallbacks", "link_contacts"):
        np.testing.assert_array_equal(getattr(parallel, name), getattr(serial, name), err_msg=name)


def test_a_failure_on_several_threads_is_the_serial_one() -> None:
    scene, chain, path = _long_body_scene()
    # The head runs into a block at the path's corner.
    blocked = hs.Scene(list(scene.obstacles) + [hs.Superellipse([4.0, 1.5], [0.3, 0.3], 1.0)])
    errors = []
    for threads in (1, 2):
        with pytest.raises(hs.HeadInsideObstacleError) as caught:
            hs.simulate(blocked, chain, path, threads=threads)
        errors.append(caught.value)
    serial, parallel = errors
    assert str(parallel) == str(serial)
    np.testing.assert_array_equal(parallel.partial.positions, serial.partial.positions)
    assert parallel.partial.steps == serial.partial.steps > 0


@pytest.mark.parametrize("threads", [0, -1, 1.5, True])
def test_threads_must_be_a_positive_count(threads: object) -> None:
    scene, chain, path = hs.paper_experiment_2d()
    with pytest.raises(hs.InvalidInputError, match="threads"):
        hs.simulate(scene, chain, path[:5], threads=threads)  # type: ignore[arg-type]
