"""`ContactDetector`: a contact told from the base rows' external force, with hysteresis.

METHOD.md Chapter 3.1: the base rows carry no motor torque, so their external force is the
unexpected contact force seen at the base; its norm above a threshold is a contact, and the norm
is its strength. Noise and the model's errors leave a floor under the norm, so the detector
switches on above ``on_N`` held for ``on_s`` and off below ``off_N`` held for ``off_s``
(``off_N < on_N``): a force near one threshold does not make it chatter.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from pydantic import Field, model_validator

from exobench.io.config_file import StrictConfig

FloatArray = NDArray[np.float64]


class ContactDetectorConfig(StrictConfig):
    """The detector's thresholds.

    Attributes:
        on_N: Force above which a contact begins [N].
        off_N: Force below which it ends [N].
        on_s: How long the force must stay above ``on_N`` [s].
        off_s: How long it must stay below ``off_N`` [s].
    """

    on_N: float = Field(default=8.0, gt=0.0)
    off_N: float = Field(default=4.0, gt=0.0)
    on_s: float = Field(default=0.02, ge=0.0)
    off_s: float = Field(default=0.05, ge=0.0)

    @model_validator(mode="after")
    def _hysteresis(self) -> ContactDetectorConfig:
        if self.off_N >= self.on_N:
            raise ValueError("off_N must be below on_N (the hysteresis)")
        return self


@dataclass(frozen=True)
class ContactDetection:
    """The detector's output at one reading.

    Attributes:
        in_contact: Whether a contact is on.
        force_N: The base rows' external force, world axes [N].
        strength_N: Its norm [N].
    """

    in_contact: bool
    force_N: FloatArray
    strength_N: float


class ContactDetector:
    """Hysteresis on the norm of the base rows' external force.

    Args:
        config: The thresholds.
    """

    def __init__(self, config: ContactDetectorConfig | None = None) -> None:
        self.config = config or ContactDetectorConfig()
        self.in_contact = False
        self._since: float | None = None

    def reset(self) -> None:
        """No contact."""
        self.in_contact = False
        self._since = None

    def step(self, time_s: float, force_N: FloatArray) -> ContactDetection:
        """Take the base's external force at ``time_s``; whether a contact is on."""
        c = self.config
        force_N = np.asarray(force_N, dtype=float)
        strength = math.sqrt(float(force_N @ force_N))  # np.linalg.norm's own sum, sooner
        crossing = strength < c.off_N if self.in_contact else strength > c.on_N
        if not crossing:
            self._since = None
        else:
            self._since = time_s if self._since is None else self._since
            if time_s - self._since >= (c.off_s if self.in_contact else c.on_s):
                self.in_contact = not self.in_contact
                self._since = None
        return ContactDetection(self.in_contact, force_N, strength)
