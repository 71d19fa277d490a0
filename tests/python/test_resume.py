"""Every state a run produces starts another run: accepted by `simulate` and `check_clear`, and
continued, with the run's own lengths, bit for bit as the run went on. Both paper scenes, both
clearance rules (the whole body with the paper scenes' radii, 0.02 in 2D and 0.1 in 3D)."""

from __future__ import annotations

import numpy as np
import pytest

import hypersnake as hs

RULES = {
    "paper": lambda dim: hs.LinkStepSettings.paper(),
    "body": lambda dim: hs.LinkStepSettings(body_radius=0.02 if dim == 2 else 0.1),
}


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("rule", sorted(RULES))
def test_every_state_of_a_run_resumes_bit_for_bit(dim: int, rule: str) -> None:
    scene, chain, path = hs.paper_experiment_2d() if dim == 2 else hs.paper_experiment_3d()
    settings = RULES[rule](dim)
    whole = hs.simulate(scene, chain, path, settings=settings)
    positions, lengths = whole.positions, whole.lengths
    for k in range(whole.steps):
        resumed = hs.Chain.from_points(positions[k], settings=settings, lengths=lengths)
        resumed.check_clear(scene)
        part = hs.simulate(scene, resumed, path[k : k + 2])
        np.testing.assert_array_equal(part.positions, positions[k : k + 3])
        np.testing.assert_array_equal(part.min_clearance, whole.min_clearance[k : k + 2])
        # Lengths recomputed from the points (equal to rounding): accepted too.
        hs.Chain.from_points(positions[k], settings=settings).check_clear(scene)
    # The stepped chain object itself, continued after every step.
    stepped = hs.Chain.from_points(positions[0], settings=settings, lengths=lengths)
    for k in range(whole.steps):
        part = hs.simulate(scene, stepped, path[k : k + 1])
        np.testing.assert_array_equal(part.positions[-1], positions[k + 1])
        stepped.step(scene, path[k])


def test_from_points_with_lengths_checks_them() -> None:
    points = [[0.0, 0.0], [-1.0, 0.0], [-1.0, -2.0]]
    chain = hs.Chain.from_points(points, lengths=[1.0, 2.0])
    np.testing.assert_array_equal(chain.lengths, [1.0, 2.0])
    with pytest.raises(hs.InvalidInputError, match="lengths"):
        hs.Chain.from_points(points, lengths=[1.0])
    with pytest.raises(hs.InvalidInputError):
        hs.Chain.from_points(points, lengths=[1.0, 2.5])
