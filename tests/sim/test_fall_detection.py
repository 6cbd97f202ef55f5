"""The fall verdict from the ground truth: a drop, or a tilt beyond the start's."""

import numpy as np

from exobench.sim.fall_detection import detect_fall
from exobench.sim.ground_truth import TRUTH_COLUMNS


def _truth(z, pitch):
    rows = np.zeros((len(z), len(TRUTH_COLUMNS)))
    col = {name: i for i, name in enumerate(TRUTH_COLUMNS)}
    rows[:, col["time_s"]] = np.arange(len(z)) * 0.001
    rows[:, col["base_z_m"]] = z
    rows[:, col["base_qw"]] = np.cos(np.asarray(pitch) / 2)
    rows[:, col["base_qy"]] = np.sin(np.asarray(pitch) / 2)
    return rows


def test_a_pelvis_pitched_at_the_start_is_not_a_fall_but_tipping_further_is():
    n = 100
    bent = np.full(n, 0.77)
    assert not detect_fall(_truth(np.full(n, 0.7), bent)).fell
    # Rising from the bend (the pitch goes to 0) is no fall either.
    assert not detect_fall(_truth(np.full(n, 0.7), np.linspace(0.77, 0.0, n))).fell
    tipping = np.linspace(0.77, 1.6, n)
    verdict = detect_fall(_truth(np.full(n, 0.7), tipping))
    assert verdict.fell and "tilted" in verdict.reason
    assert verdict.time_s == np.flatnonzero(tipping > 0.77 + 0.6)[0] * 0.001


def test_a_drop_is_a_fall():
    z = np.concatenate([np.full(50, 0.8), np.full(50, 0.5)])
    verdict = detect_fall(_truth(z, np.zeros(100)))
    assert verdict.fell and verdict.reason == "base dropped 0.30 m" and verdict.time_s == 0.05
