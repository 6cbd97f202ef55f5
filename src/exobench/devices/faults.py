"""Device faults, injected by config: what goes wrong with a pneumatic lumbar device in use.

Each fault starts at ``start_s`` (simulated time) and stays. None of them is known to any
controller; the evaluation names the injected ones in its verdict, and the device's truth (valve,
pressure, muscle forces, strap forces) shows them.

- ``leak``: a slow leak in the muscles' supply: with the valve open the pressure settles at
  ``target τ_leak / (τ_leak + τ_fill)`` instead of the target, and it vents faster.
- ``valve-stuck``: the valve stays open (``open: true``) or closed, whatever its schedule says.
- ``muscle-failed``: one side's muscle bursts and pulls no more: the assist turns asymmetric.
- ``strap-slip``: one strap or cuff slips: its stiffness and damping drop to a share of theirs.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field

from exobench.io.config_file import StrictConfig

STRAPS = ("shoulder_right", "shoulder_left", "back_pad", "cuff_right", "cuff_left")
"""The device's straps and cuffs, by the names of `LumbarFrameMechanism.attachment_names`."""


class LeakFault(StrictConfig):
    """A slow leak in the muscles' supply.

    Attributes:
        type: ``leak``.
        start_s: When it starts [s].
        time_constant_s: The leak's time constant: ``dP/dt`` loses ``P / τ_leak`` [s].
    """

    type: Literal["leak"] = "leak"
    start_s: float = Field(default=0.0, ge=0.0)
    time_constant_s: float = Field(default=2.0, gt=0.0)

    def describe(self) -> str:
        """One line naming the fault."""
        return f"leak (τ = {self.time_constant_s:g} s) from {self.start_s:g} s"


class ValveStuckFault(StrictConfig):
    """The valve stuck open or closed.

    Attributes:
        type: ``valve-stuck``.
        start_s: When it sticks [s].
        open: Whether it is stuck open (else closed).
    """

    type: Literal["valve-stuck"] = "valve-stuck"
    start_s: float = Field(default=0.0, ge=0.0)
    open: bool = False

    def describe(self) -> str:
        """One line naming the fault."""
        return f"valve stuck {'open' if self.open else 'closed'} from {self.start_s:g} s"


class MuscleFailedFault(StrictConfig):
    """One muscle failed.

    Attributes:
        type: ``muscle-failed``.
        start_s: When it fails [s].
        side: Which one (``right`` or ``left``).
    """

    type: Literal["muscle-failed"] = "muscle-failed"
    start_s: float = Field(default=0.0, ge=0.0)
    side: Literal["right", "left"] = "right"

    def describe(self) -> str:
        """One line naming the fault."""
        return f"{self.side} muscle failed from {self.start_s:g} s"


class StrapSlipFault(StrictConfig):
    """A strap or cuff that slips.

    Attributes:
        type: ``strap-slip``.
        start_s: When it slips [s].
        strap: Which one (`STRAPS`).
        remaining_share: The share of its stiffness and damping left [-].
    """

    type: Literal["strap-slip"] = "strap-slip"
    start_s: float = Field(default=0.0, ge=0.0)
    strap: Literal["shoulder_right", "shoulder_left", "back_pad", "cuff_right", "cuff_left"] = (
        "cuff_right"
    )
    remaining_share: float = Field(default=0.1, gt=0.0, le=1.0)

    def describe(self) -> str:
        """One line naming the fault."""
        return (
            f"{self.strap.replace('_', ' ')} slipping ({100 * self.remaining_share:.0f} % of its "
            f"stiffness left) from {self.start_s:g} s"
        )


DeviceFault = Annotated[
    LeakFault | ValveStuckFault | MuscleFailedFault | StrapSlipFault, Field(discriminator="type")
]
"""Any of the faults, told apart by ``type``."""
