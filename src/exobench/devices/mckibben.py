"""The McKibben pneumatic artificial muscle, static model of Chou and Hannaford (1996)."""

from __future__ import annotations

import math

from numba import njit


@njit(cache=True)
def mckibben_force(
    pressure_Pa: float, contraction: float, diameter_m: float, braid_angle_rad: float
) -> float:
    """Tension of a McKibben muscle, never negative.

    ``F = (π D₀² P / 4) (3 (1 − ε)² / tan² α₀ − 1 / sin² α₀)``, clipped at zero: the muscle
    pushes nothing, and beyond its free contraction ``ε_max = 1 − 1/(√3 cos α₀)`` it is slack.

    Args:
        pressure_Pa: Gauge pressure ``P`` [Pa].
        contraction: ``ε = (L₀ − L) / L₀`` [-], with ``L₀`` the length at braid angle ``α₀``.
        diameter_m: Nominal diameter ``D₀`` [m].
        braid_angle_rad: Braid angle ``α₀`` at length ``L₀`` [rad].

    Returns:
        The tension [N].

    Compiled: the device's physics-step kernel (`pneumatic_kernel`) calls it, and Python calls
    the same machine code, so both paths compute the same doubles.
    """
    if pressure_Pa <= 0.0:
        return 0.0
    tan_a = math.tan(braid_angle_rad)
    sin_a = math.sin(braid_angle_rad)
    shape = 3.0 * (1.0 - contraction) ** 2 / tan_a**2 - 1.0 / sin_a**2
    return max(0.0, math.pi * diameter_m**2 * pressure_Pa / 4.0 * shape)


def free_contraction(braid_angle_rad: float) -> float:
    """Contraction at which the tension vanishes, ``1 − 1/(√3 cos α₀)`` [-]."""
    return 1.0 - 1.0 / (math.sqrt(3.0) * math.cos(braid_angle_rad))
