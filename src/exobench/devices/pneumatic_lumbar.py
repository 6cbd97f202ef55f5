"""A Muscle-Suit-like active lumbar exoskeleton: McKibben muscles on a back frame.

Each side's muscle runs from the top of the back frame to a lever on the thigh arm; flexing the
hinge stretches it. Pressurized, it pulls with the Chou–Hannaford force, and the lever turns that
into an extension torque on the hinge that lifts the trunk. One valve feeds both muscles; it
follows the scenario's switch schedule, which no controller can read.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import mujoco
import numpy as np
from numpy.typing import NDArray

from exobench.devices.config import PneumaticLumbarConfig
from exobench.devices.faults import LeakFault, MuscleFailedFault, StrapSlipFault, ValveStuckFault
from exobench.devices.lumbar_frame import SIDES, LumbarFrameMechanism
from exobench.devices.mckibben import mckibben_force
from exobench.devices.pressure import PressureDynamics
from exobench.robot.model import RobotModel
from exobench.sim.device import SimulatedDevice

if TYPE_CHECKING:
    from exobench.sim.scene import Scene

FloatArray = NDArray[np.float64]
MPA = 1e6


class MuscleGeometry:
    """Length of a muscle and its moment arm as functions of the hinge angle.

    In the hinge's sagittal plane (frame coordinates: x forward, z up, origin at the hinge), the
    lever tip is ``B(φ) = r (−cos(φ − γ), −sin(φ − γ))`` and the upper anchor is
    ``A = B(0) + (0, h)``. The muscle length is ``L(φ) = |A − B(φ)|``; the hinge torque of a
    tension ``F`` is ``−F dL/dφ`` (virtual work), an extension torque since ``dL/dφ > 0``.

    Args:
        lever_radius_m: ``r`` [m].
        lever_angle_rad: ``γ``: the lever's angle above straight back at ``φ = 0`` [rad].
        length_above_lever_m: ``h`` [m].
        contraction_at_zero: Contraction at ``φ = 0``, which fixes the rest length ``L₀``.
    """

    def __init__(
        self,
        lever_radius_m: float,
        lever_angle_rad: float,
        length_above_lever_m: float,
        contraction_at_zero: float,
    ) -> None:
        self.r = lever_radius_m
        self.gamma = lever_angle_rad
        tip_x, tip_z = self.lever_tip(0.0)
        self.anchor = (tip_x, tip_z + length_above_lever_m)
        self.rest_length_m = self.length(0.0) / (1.0 - contraction_at_zero)

    def lever_tip(self, angle_rad: float) -> tuple[float, float]:
        """``B(φ)`` in the hinge plane (x forward, z up) [m]."""
        a = angle_rad - self.gamma
        return -self.r * math.cos(a), -self.r * math.sin(a)

    def length(self, angle_rad: float) -> float:
        """``L(φ)`` [m]."""
        tip_x, tip_z = self.lever_tip(angle_rad)
        return math.hypot(self.anchor[0] - tip_x, self.anchor[1] - tip_z)

    def moment_arm(self, angle_rad: float) -> float:
        """``dL/dφ`` [m]."""
        return self.contraction_and_moment_arm(angle_rad)[1]

    def contraction(self, angle_rad: float) -> float:
        """``ε(φ) = (L₀ − L(φ)) / L₀`` [-]."""
        return self.contraction_and_moment_arm(angle_rad)[0]

    def contraction_and_moment_arm(self, angle_rad: float) -> tuple[float, float]:
        """`contraction` and `moment_arm` from one lever tip (every physics step needs both)."""
        a = angle_rad - self.gamma
        tip_x, tip_z = self.lever_tip(angle_rad)
        span_x, span_z = self.anchor[0] - tip_x, self.anchor[1] - tip_z
        length = math.hypot(span_x, span_z)
        rate_x, rate_z = self.r * math.sin(a), -self.r * math.cos(a)
        return 1.0 - length / self.rest_length_m, -(span_x * rate_x + span_z * rate_z) / length


class PneumaticLumbarDevice(SimulatedDevice):
    """The pneumatic lumbar exoskeleton in the MuJoCo scene.

    Args:
        robot: The robot that wears it.
        config: Its configuration (mechanism, muscles, pressure, schedule).
    """

    name = "pneumatic-lumbar"

    def __init__(self, robot: RobotModel, config: PneumaticLumbarConfig) -> None:
        super().__init__(robot)
        self.config = config
        self.mechanism = LumbarFrameMechanism(robot, config.frame)
        m = config.muscle
        self.geometry = MuscleGeometry(
            m.lever_radius_m, m.lever_angle_rad, m.length_above_lever_m, m.contraction_at_zero
        )
        self.braid_angle_rad = math.radians(m.braid_angle_deg)
        self.pressure = PressureDynamics(
            config.supply_pressure_MPa * MPA,
            config.target_pressure_MPa * MPA,
            config.fill_time_constant_s,
            config.vent_time_constant_s,
        )
        self.valve_open = False
        self.acting_pressure_Pa = 0.0
        self.muscle_forces = np.zeros(2)
        self.hinge_torques = np.zeros(2)
        self.angles = np.zeros(2)
        self.contractions = [0.0, 0.0]

    @property
    def state_columns(self) -> list[str]:
        """Valve, pressure, and per side hinge angle, contraction, muscle force, hinge torque."""
        columns = ["valve_open", "pressure_MPa"]
        for side in SIDES:
            columns += [
                f"hinge_{side}_angle_rad",
                f"muscle_{side}_contraction",
                f"muscle_{side}_force_N",
                f"hinge_{side}_extension_torque_Nm",
            ]
        return [*columns, *self.mechanism.attachment_columns]

    def state_row(self) -> FloatArray:
        """Values of `state_columns`."""
        row = [float(self.valve_open), self.acting_pressure_Pa / MPA]
        for i in range(2):
            row += [
                self.angles[i],
                self.contractions[i],
                self.muscle_forces[i],
                -self.hinge_torques[i],
            ]
        return np.concatenate([row, self.mechanism.attachment_forces.ravel()])

    def add_to_spec(self, spec: mujoco.MjSpec) -> None:
        """Add the mechanism and the muscles' visuals."""
        self.mechanism.add_to_spec(spec)
        for side in SIDES:
            hinge = self.mechanism.hinges[side]
            tip = self.geometry.lever_tip(0.0)
            bottom = hinge + np.array([tip[0], 0.0, tip[1]])
            top = hinge + np.array([self.geometry.anchor[0], 0.0, self.geometry.anchor[1]])
            spec.body("device_frame").add_geom(
                name=f"device_muscle_{side}",
                type=mujoco.mjtGeom.mjGEOM_CAPSULE,
                fromto=[*bottom, *top],
                size=[self.config.muscle.diameter_m / 2, 0, 0],
                rgba=[0.93, 0.8, 0.55, 1.0],
                contype=0,
                conaffinity=0,
                group=1,
                mass=0.0,
            )

    @property
    def contact_columns(self) -> tuple[tuple[str, str, FloatArray], ...]:
        """The straps and cuffs: each one's force columns, robot link and anchor point."""
        return tuple(
            (f"strap_{name}", link, point)
            for name, link, point in self.mechanism.attachment_anchors
        )

    def bind(self, scene: Scene) -> None:
        """Resolve ids."""
        super().bind(scene)
        self.mechanism.bind(scene)

    def reset(self, data: mujoco.MjData) -> None:
        """Put the device on, valve closed, muscles at atmospheric pressure, no fault yet."""
        self.mechanism.reset(data)
        self.mechanism.restore_attachments()
        self.pressure.reset(0.0)
        self.acting_pressure_Pa = 0.0
        self.valve_open = False

    def step(self, data: mujoco.MjData, dt_s: float) -> None:
        """Valve, pressure, muscle forces, hinge torques and strap forces for one step."""
        time_s = float(data.time)
        self.valve_open = self.config.schedule.is_on(time_s)
        leak: float | None = None
        failed: set[int] = set()
        for fault in self.config.faults:
            if time_s < fault.start_s:
                continue
            if isinstance(fault, ValveStuckFault):
                self.valve_open = fault.open
            elif isinstance(fault, LeakFault):
                leak = fault.time_constant_s
            elif isinstance(fault, MuscleFailedFault):
                failed.add(SIDES.index(fault.side))
            elif isinstance(fault, StrapSlipFault):
                self.mechanism.set_attachment_share(fault.strap, fault.remaining_share)
        pressure = self.acting_pressure_Pa = self.pressure.pressure_Pa
        self.angles = self.mechanism.hinge_angles(data)
        diameter, braid = self.config.muscle.diameter_m, self.braid_angle_rad
        for i, angle in enumerate(self.angles.tolist()):
            epsilon, moment_arm = self.geometry.contraction_and_moment_arm(angle)
            self.contractions[i] = epsilon
            force = 0.0 if i in failed else mckibben_force(pressure, epsilon, diameter, braid)
            self.muscle_forces[i] = force
            self.hinge_torques[i] = -force * moment_arm
        self.mechanism.apply_forces(data, self.hinge_torques)
        self.robot_force, self.actuator_force = self.mechanism.robot_generalized_forces()
        # The pressure acting during this step was the one at its start; advance it for the next.
        self.pressure.step(self.valve_open, dt_s, leak)
