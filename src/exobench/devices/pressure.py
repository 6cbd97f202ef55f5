"""Pressure in a pneumatic muscle: first-order response to the valve."""

from __future__ import annotations

import math

from numba import njit

from exobench.errors import InvalidParameterError


@njit(cache=True)
def pressure_after(
    pressure_Pa: float,
    target_Pa: float,
    time_constants_s: tuple[float, float],
    dt_s: float,
    leak_time_constant_s: float,
) -> float:
    """`PressureDynamics.step`'s law: the pressure ``dt_s`` later [Pa].

    Args:
        pressure_Pa: The pressure now [Pa].
        target_Pa: Where the valve drives it: the regulated pressure or 0 [Pa].
        time_constants_s: Filling's and venting's time constant [s].
        dt_s: The step [s].
        leak_time_constant_s: The leak's time constant; 0 for none [s].

    Returns:
        The pressure at the step's end [Pa]. Compiled: the device's physics-step kernel calls
        it, and `PressureDynamics.step` calls the same machine code.
    """
    tau = time_constants_s[0] if target_Pa > pressure_Pa else time_constants_s[1]
    if leak_time_constant_s <= 0.0:
        return target_Pa + (pressure_Pa - target_Pa) * math.exp(-dt_s / tau)
    rate = 1.0 / tau + 1.0 / leak_time_constant_s
    settled = (target_Pa / tau) / rate
    return settled + (pressure_Pa - settled) * math.exp(-dt_s * rate)


class PressureDynamics:
    """``dP/dt = (P_target − P) / τ``, with ``τ`` for filling and for venting.

    The target is ``min(target, supply)`` with the valve open and 0 (atmosphere) when closed.
    Each step is integrated exactly for a constant target, so the result does not depend on the
    time step.

    Args:
        supply_Pa: Supply pressure [Pa].
        target_Pa: Regulated pressure with the valve open [Pa].
        fill_time_constant_s: Time constant while filling [s].
        vent_time_constant_s: Time constant while venting [s].
    """

    def __init__(
        self,
        supply_Pa: float,
        target_Pa: float,
        fill_time_constant_s: float,
        vent_time_constant_s: float,
    ) -> None:
        if supply_Pa < 0 or target_Pa < 0:
            raise InvalidParameterError("pressures must not be negative [Pa]")
        if fill_time_constant_s <= 0 or vent_time_constant_s <= 0:
            raise InvalidParameterError("pressure time constants must be positive [s]")
        self.supply_Pa = supply_Pa
        self.target_Pa = min(target_Pa, supply_Pa)
        self.fill_s = fill_time_constant_s
        self.vent_s = vent_time_constant_s
        self.pressure_Pa = 0.0

    def reset(self, pressure_Pa: float = 0.0) -> None:
        """Set the pressure [Pa]."""
        self.pressure_Pa = pressure_Pa

    def step(
        self, valve_open: bool, dt_s: float, leak_time_constant_s: float | None = None
    ) -> float:
        """Advance by ``dt_s`` [s] with the valve open or closed; return the new pressure [Pa].

        With a leak (time constant ``τ_L`` [s]), ``dP/dt = (P_target − P) / τ − P / τ_L``: the
        pressure settles at ``P_target τ_L / (τ_L + τ)``, integrated exactly as well.
        """
        target = self.target_Pa if valve_open else 0.0
        leak = 0.0 if leak_time_constant_s is None else leak_time_constant_s
        self.pressure_Pa = pressure_after(
            self.pressure_Pa, target, (self.fill_s, self.vent_s), dt_s, leak
        )
        return self.pressure_Pa
