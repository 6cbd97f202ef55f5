import numpy as np

from exobench.motion.phases import find_phases


def test_phases_of_a_lift_hold_lower_sequence():
    t = np.arange(0, 20, 0.005)
    x = np.clip((t - 3) / 4 * (1 / 3), 0, 1 / 3)  # lift 3–7 s
    x = np.where(t > 7, np.clip(1 / 3 + (t - 7) / 4 * (1 / 3), 0, 2 / 3), x)  # through the hold
    x = np.where(t > 12, np.clip(2 / 3 + (t - 12) / 3 * (1 / 3), 0, 1.0), x)  # lower 12–15 s
    phases = find_phases(t, x, 1 / 3, 2 / 3)
    assert set(phases) == {"lift", "hold", "lower"}
    assert abs(phases["lift"][0] - 3.0) < 0.1 and abs(phases["lift"][1] - 7.0) < 0.1
    assert abs(phases["lower"][0] - 12.0) < 0.1 and abs(phases["lower"][1] - 15.0) < 0.1


def test_no_lift_no_phases():
    t = np.arange(0, 10, 0.005)
    assert find_phases(t, np.zeros_like(t), 1 / 3, 2 / 3) == {}
