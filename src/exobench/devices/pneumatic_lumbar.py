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
from exobench.devices.pneumatic_kernel import (
    DeviceData,
    MuscleParameters,
    muscle_contraction_and_moment_arm,
    pneumatic_lumbar_step,
    pneumatic_substeps,
)
from exobench.devices.pressure import PressureDynamics
from exobench.robot.fit_lumbar_device import lumbar_device_fit
from exobench.robot.model import RobotModel
from exobench.sim.device import SimulatedDevice

if TYPE_CHECKING:
    from exobench.sim.physics_substeps import PeriodArguments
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

    @property
    def parameters(self) -> tuple[float, float, float, float, float]:
        """``(r, γ, A_x, A_z, L₀)``, as `muscle_contraction_and_moment_arm` takes them."""
        return (self.r, self.gamma, self.anchor[0], self.anchor[1], self.rest_length_m)

    def contraction_and_moment_arm(self, angle_rad: float) -> tuple[float, float]:
        """`contraction` and `moment_arm` from one lever tip (every physics step needs both).

        The device's compiled law (`muscle_contraction_and_moment_arm`), so that this and the
        physics step compute the same doubles.
        """
        return muscle_contraction_and_moment_arm(float(angle_rad), self.parameters)


class PneumaticLumbarDevice(SimulatedDevice):
    """The pneumatic lumbar exoskeleton in the MuJoCo scene.

    Args:
        robot: The robot that wears it.
        config: Its configuration (mechanism, muscles, pressure, schedule).
    """

    name = "pneumatic-lumbar"
    runs_compiled_periods = True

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
        self._acting = np.zeros(1)
        self.muscle_forces = np.zeros(2)
        self.hinge_torques = np.zeros(2)
        self.angles = np.zeros(2)
        self.contractions = np.zeros(2)
        # The compiled law's arguments, in its order (`pneumatic_lumbar_step`).
        self.diameter_m = (
            m.diameter_m if m.diameter_m is not None else lumbar_device_fit(robot).muscle_diameter_m
        )
        self._muscle: MuscleParameters = (
            *self.geometry.parameters,
            self.diameter_m,
            self.braid_angle_rad,
        )
        self._pressure_law = (self.pressure.target_Pa, self.pressure.fill_s, self.pressure.vent_s)
        self._muscle_state = (
            self._acting,
            self.angles,
            self.contractions,
            self.muscle_forces,
            self.hinge_torques,
        )
        self._views: tuple[mujoco.MjData | None, DeviceData | None] = (None, None)
        self._period_inputs: tuple[FloatArray, NDArray[np.bool_], FloatArray, NDArray[np.bool_]]
        self._period_inputs = (
            np.empty((0, 0, 0)),
            np.empty(0, dtype=np.bool_),
            np.empty(0),
            np.empty((0, 2), dtype=np.bool_),
        )

    @property
    def acting_pressure_Pa(self) -> float:
        """The pressure that acted during the last step [Pa]."""
        return float(self._acting[0])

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
                size=[self.diameter_m / 2, 0, 0],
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
        self._ids = self.mechanism.kernel_ids()
        self._outputs = self.mechanism.kernel_outputs()

    def reset(self, data: mujoco.MjData) -> None:
        """Put the device on, valve closed, muscles at atmospheric pressure, no fault yet."""
        self.mechanism.reset(data)
        self.mechanism.restore_attachments()
        self.pressure.reset(0.0)
        self._acting[0] = 0.0
        self.valve_open = False

    def _device_data(self, data: mujoco.MjData) -> DeviceData:
        """``data``'s arrays the law reads, as `pneumatic_lumbar_step` takes them (kept)."""
        kept, views = self._views
        if kept is not data or views is None:
            views = (data.site_xpos, data.xpos, data.xmat, data.cvel, data.subtree_com, data.cdof)
            self._views = (data, views)
        return views

    def _step_inputs(self, time_s: float) -> tuple[bool, float, tuple[bool, bool]]:
        """The valve, the leak's time constant (0: none) and each side's failure at ``time_s``.

        A slipping strap's gains are scaled here, from its fault's start on.
        """
        valve_open = self.config.schedule.is_on(time_s)
        leak = 0.0
        failed = [False, False]
        for fault in self.config.faults:
            if time_s < fault.start_s:
                continue
            if isinstance(fault, ValveStuckFault):
                valve_open = fault.open
            elif isinstance(fault, LeakFault):
                leak = fault.time_constant_s
            elif isinstance(fault, MuscleFailedFault):
                failed[SIDES.index(fault.side)] = True
            elif isinstance(fault, StrapSlipFault):
                self.mechanism.set_attachment_share(fault.strap, fault.remaining_share)
        return valve_open, leak, (failed[0], failed[1])

    def step(self, data: mujoco.MjData, dt_s: float) -> None:
        """Valve, pressure, muscle forces, hinge torques and strap forces for one step."""
        valve_open, leak, failed = self._step_inputs(float(data.time))
        self.valve_open = valve_open
        self._acting[0] = self.pressure.pressure_Pa
        self.pressure.pressure_Pa = pneumatic_lumbar_step(
            self._device_data(data),
            data.qpos,
            data.qfrc_applied,
            self._ids,
            self.mechanism.gain_table,
            self._muscle,
            self._pressure_law,
            (float(dt_s), valve_open, leak, failed[0], failed[1]),
            bool(self.scene.free_joint),
            self._outputs,
            self._muscle_state,
        )
        self.robot_force, self.actuator_force = self.mechanism.robot_generalized_forces()

    def run_period(self, period: PeriodArguments, rows: FloatArray) -> float:
        """One control period in one compiled call (`pneumatic_substeps`).

        The valve, leak, failures and strap gains of each step are found in Python first:
        they depend on time alone, and each step's start time is ``data.time`` advanced by
        the time step as MuJoCo advances it.
        """
        substeps, _, time_s, timestep_s = period.clock
        gains, valve, leak, failed = self._period_inputs
        if valve.size != substeps:
            # Allocated once per period length, then refilled in place (the kernel only reads).
            gains = np.empty((substeps, *self.mechanism.gain_table.shape))
            gains[:] = self.mechanism.gain_table
            valve = np.empty(substeps, dtype=np.bool_)
            leak = np.zeros(substeps)
            failed = np.zeros((substeps, 2), dtype=np.bool_)
            self._period_inputs = (gains, valve, leak, failed)
        if self.config.faults:
            for k in range(substeps):
                valve[k], leak[k], failed[k] = self._step_inputs(time_s)
                gains[k] = self.mechanism.gain_table
                time_s = time_s + timestep_s
        else:
            # Without faults only the switch moves: no leak, no failure, the straps' own gains.
            schedule = self.config.schedule
            for k in range(substeps):
                valve[k] = schedule.is_on(time_s)
                time_s = time_s + timestep_s
        end_s, pressure = pneumatic_substeps(
            *period.pointers,
            period.clock,
            self.pressure.pressure_Pa,
            period.servo,
            period.indices,
            period.state,
            period.truth,
            period.derived,
            (self._device_data(period.data), self._ids, self._muscle),
            self._pressure_law,
            (gains, valve, leak, failed),
            self._outputs,
            self._muscle_state,
            rows,
        )
        self.valve_open = bool(valve[-1])
        self.pressure.pressure_Pa = pressure
        self.robot_force, self.actuator_force = self.mechanism.robot_generalized_forces()
        return float(end_s)
