"""`MotorCurrentTorqueSensing`: joint torques read as a motor-current estimate (HRP-4-like).

A robot without joint torque sensors estimates each joint's torque from its motor's current,
``τ̂ = K_t N i``: the torque before the gear. The gear's friction (in the plant, the joints'
Coulomb ``frictionloss`` and viscous ``damping``) is not in the reading, which is why a friction
that opposes the motion shows as torque the link never received. This model adds what the
current measurement itself brings: a constant offset per joint and the ADC's resolution. The
offsets are the robot's, drawn once from the seed (`BIAS_STREAM`), so that the two steps of an
evaluation, on the same robot, see the same ones.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from numpy.typing import NDArray

from exobench.robot.interface import Sensors
from exobench.sim.config import TorqueSensingConfig

BIAS_STREAM = (0xB1A5,)
"""The key of the offsets' stream among those spawned from the noise seed (runs use others)."""


class MotorCurrentTorqueSensing:
    """Offsets and quantization of the joint torque readings.

    Args:
        config: Offsets' spread and resolution.
        n_joints: Number of joints.
        seed: The noise seed (the offsets are drawn from its `BIAS_STREAM`).
    """

    def __init__(self, config: TorqueSensingConfig, n_joints: int, seed: int) -> None:
        self.config = config
        rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=BIAS_STREAM))
        self.bias_Nm: NDArray[np.float64] = (
            rng.normal(0.0, config.bias_Nm, size=n_joints)
            if config.bias_Nm > 0
            else np.zeros(n_joints)
        )

    @property
    def enabled(self) -> bool:
        """Whether the model changes the readings at all."""
        return self.config.bias_Nm > 0 or self.config.quantization_Nm > 0

    def apply(self, sensors: Sensors) -> Sensors:
        """``sensors`` with the torque readings offset and quantized."""
        if not self.enabled:
            return sensors
        return replace(sensors, joint_torques_Nm=self.torques(sensors.joint_torques_Nm))

    def torques(self, torques_Nm: NDArray[np.float64]) -> NDArray[np.float64]:
        """Joint torque readings offset and quantized (one reading, or one per row) [N·m]."""
        tau = torques_Nm + self.bias_Nm
        step = self.config.quantization_Nm
        if step > 0:
            tau = np.round(tau / step) * step
        return np.asarray(tau, dtype=float)
