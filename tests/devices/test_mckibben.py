import math

import pytest

from exobench.devices.mckibben import free_contraction, mckibben_force


@pytest.mark.parametrize(
    ("diameter", "pressure", "braid_deg", "contraction", "expected_N"),
    [
        # By hand: π D² P / 4 = 147.262 N; 3 (0.8)² / tan²20° = 14.4934; 1 / sin²20° = 8.5486.
        (0.025, 3e5, 20.0, 0.2, 147.262 * (14.4934 - 8.5486)),
        # π 0.03² 5e5 / 4 = 353.429 N; 3 (0.9)² / tan²25° = 11.1753; 1 / sin²25° = 5.5989.
        (0.03, 5e5, 25.0, 0.1, 353.429 * (11.1753 - 5.5989)),
        # Blocked force (ε = 0): 147.262 (3 / 0.132474 − 8.5486).
        (0.025, 3e5, 20.0, 0.0, 147.262 * (22.6460 - 8.5486)),
    ],
)
def test_force_matches_hand_computed_values(diameter, pressure, braid_deg, contraction, expected_N):
    force = mckibben_force(pressure, contraction, diameter, math.radians(braid_deg))
    assert force == pytest.approx(expected_N, rel=2e-4)


def test_force_vanishes_at_free_contraction_and_is_never_negative():
    braid = math.radians(20.0)
    eps_max = free_contraction(braid)
    assert eps_max == pytest.approx(1 - 1 / (math.sqrt(3) * math.cos(braid)))
    assert mckibben_force(3e5, eps_max, 0.025, braid) == pytest.approx(0.0, abs=1e-9)
    assert mckibben_force(3e5, eps_max + 0.1, 0.025, braid) == 0.0
    assert mckibben_force(0.0, 0.1, 0.025, braid) == 0.0
    assert mckibben_force(-1e5, 0.1, 0.025, braid) == 0.0


def test_force_is_proportional_to_pressure_and_falls_with_contraction():
    braid = math.radians(20.0)
    f1 = mckibben_force(1e5, 0.15, 0.025, braid)
    assert mckibben_force(3e5, 0.15, 0.025, braid) == pytest.approx(3 * f1)
    forces = [mckibben_force(3e5, e, 0.025, braid) for e in (0.0, 0.1, 0.2, 0.3)]
    assert forces == sorted(forces, reverse=True)
