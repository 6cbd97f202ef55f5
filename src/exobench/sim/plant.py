"""`MujocoPlant`: the simulated robot behind the `Robot` protocol."""

from __future__ import annotations

import math
from collections.abc import Callable

import mujoco
import numpy as np
from numpy.typing import NDArray

from exobench.errors import SimulationError
from exobench.robot.dynamics import frame_placement
from exobench.robot.floating_base import configuration_with_foot_fixed
from exobench.robot.interface import JointCommand, Sensors, Wrench
from exobench.robot.model import RobotModel
from exobench.robot.standing_torques import standing_joint_torques
from exobench.sim.device import device_truth_prefix
from exobench.sim.ground_truth import GroundTruthLog, RowLog
from exobench.sim.joint_servo import JointServo
from exobench.sim.mujoco_messages import last_warning, route_mujoco_warnings
from exobench.sim.physics_substeps import PeriodArguments, servo_substeps
from exobench.sim.planned_periods import planned_periods
from exobench.sim.scene import Scene
from exobench.sim.sensor_noise import SensorNoise
from exobench.sim.torque_sensing import MotorCurrentTorqueSensing

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


def sagged_start(robot: RobotModel, q: FloatArray, kp: FloatArray) -> FloatArray:
    """``q`` with each joint where its servo holds it under the torque that holds the posture.

    Each joint at ``θ − τ/kp``, ``τ`` the torques that hold the posture on both soles
    (`standing_joint_torques`); the base moved so that the right sole stays where it is.
    """
    anchor = robot.soles["right"].frame
    torques = standing_joint_torques(robot, q)
    sole = frame_placement(robot, robot.create_data(), q, anchor)
    sagged = robot.joint_positions(q) - torques / kp
    return configuration_with_foot_fixed(robot, sagged, anchor, sole)


def _addresses(starts: list[int]) -> slice | IntArray:
    """Sensor addresses as a slice where they are evenly spaced (its copy is the cheaper read).

    MuJoCo lays a joint's position, velocity and torque sensors side by side, so each kind
    lies every third value.
    """
    if len(starts) > 1:
        step = starts[1] - starts[0]
        if step > 0 and starts == list(range(starts[0], starts[-1] + 1, step)):
            return slice(starts[0], starts[-1] + 1, step)
    elif starts:
        return slice(starts[0], starts[0] + 1)
    return np.array(starts, dtype=np.int64)


_INSTABILITIES = (
    int(mujoco.mjtWarning.mjWARN_BADQPOS),
    int(mujoco.mjtWarning.mjWARN_BADQVEL),
    int(mujoco.mjtWarning.mjWARN_BADQACC),
)
"""MuJoCo's warnings of a state it found unstable (and reset, unless told not to)."""


def _diverged(time_s: float) -> SimulationError:
    """The error that ends a run whose state diverged near ``time_s``, naming MuJoCo's warning."""
    said = last_warning()
    return SimulationError(
        f"the simulation diverged at t = {time_s:.3f} s" + (f" (MuJoCo: {said})" if said else ""),
        hint="lower the servo gains or the physics time step",
    )


def _lost_clock(kernel_s: float, mujoco_s: float) -> SimulationError:
    return SimulationError(
        f"the compiled physics loop lost MuJoCo's clock ({kernel_s} s against {mujoco_s} s)",
        hint="this is a bug in exobench: please report it with the config that ran",
    )


class MujocoPlant:
    """The MuJoCo world stepped one control period per `command`.

    The servos run at the physics rate inside MuJoCo (position actuators), the sensors are read
    at the control rate and pass through `SensorNoise` and `MotorCurrentTorqueSensing`. Ground
    truth goes to ``truth`` every physics step.

    Args:
        scene: The compiled scene.
        initial_q: Initial configuration in Pinocchio's convention (see `RobotModel`).
        record_truth: Whether to log ground truth.
        noise_stream: The run's sensor-noise stream (`SensorNoise`).
        compiled: Integrate each control period in one compiled call (`servo_substeps`) where
            the devices worn allow it; False keeps every physics step in Python (the reference
            the compiled loop is tested against, bit for bit).
    """

    def __init__(
        self,
        scene: Scene,
        initial_q: FloatArray,
        record_truth: bool = True,
        noise_stream: tuple[int, ...] = (),
        compiled: bool = True,
    ) -> None:
        route_mujoco_warnings()
        self.scene = scene
        self.model = scene.model
        self.data = mujoco.MjData(self.model)
        self.noise = SensorNoise(scene.config.noise, noise_stream)
        self.torque_sensing = MotorCurrentTorqueSensing(
            scene.config.torque_sensing, scene.robot.n_joints, scene.config.noise.seed
        )
        self.truth = self._new_truth_log()
        self.device_truth = self._new_device_log()
        self.record_truth = record_truth
        self._evaluated = False
        self._substeps = scene.config.substeps
        self.servo = JointServo(
            scene.kp,
            scene.kd,
            scene.effort_limit,
            scene.qpos_index,
            scene.dof_index,
            scene.actuator_index,
        )
        self._pos = _addresses(
            [scene.sensor_slice(f"{n}_pos").start for n in scene.robot.joint_names]
        )
        self._vel = _addresses(
            [scene.sensor_slice(f"{n}_vel").start for n in scene.robot.joint_names]
        )
        self._tau = _addresses(
            [scene.sensor_slice(f"{n}_torque").start for n in scene.robot.joint_names]
        )
        self._ft = {
            side: (scene.sensor_slice(f"{side}_ft_force"), scene.sensor_slice(f"{side}_ft_torque"))
            for side in scene.sole_geoms
        }
        devices = scene.devices
        self._compiled = compiled and (
            not devices or (len(devices) == 1 and devices[0].runs_compiled_periods)
        )
        d = self.data
        self._state = (d.qpos, d.qvel, d.ctrl, d.qfrc_applied)
        self._derived = (d.xpos, d.xquat, d.subtree_com, d.cfrc_ext)
        self._plates = np.array(self.truth.plate_bodies, dtype=np.int64)
        self._pointers = (self.model._address, d._address)
        # A live view of MuJoCo's warning counters (``mjData.warning[i].number``).
        self._warning_counts = d.warning.number
        self._servo_indices = self.servo.indices
        self._imu = {
            name: scene.sensor_slice(name)
            for name in ("base_gyro", "base_accelerometer")
            if mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_SENSOR, name) >= 0
        }
        self.reset(initial_q)

    def _new_device_log(self) -> RowLog:
        columns: list[str] = ["time_s"]
        for device in self.scene.devices:
            prefix = device_truth_prefix(device, self.scene.devices)
            columns += [prefix + c for c in device.truth_columns]
        return RowLog(columns)

    def _new_truth_log(self) -> GroundTruthLog:
        scene = self.scene
        return GroundTruthLog(self.model, scene.root_body, scene.sole_geoms, scene.free_joint)

    @property
    def control_period_s(self) -> float:
        """The control period [s]."""
        return self.scene.config.control_period_s

    @property
    def time_s(self) -> float:
        """Simulated time [s]."""
        return float(self.data.time)

    def reset(self, q: FloatArray) -> None:
        """Put the robot at rest in configuration ``q`` with the servos holding it.

        With ``settle_s`` in the sim config, the robot starts from ``q`` sagged into its servos
        by the torques that hold it (`standing_joint_torques`, the right sole kept where it is)
        and settles for ``settle_s`` before ``t = 0``, the servos holding ``q``'s joints.

        Args:
            q: Configuration in Pinocchio's convention.
        """
        robot = self.scene.robot
        mujoco.mj_resetData(self.model, self.data)
        q = np.asarray(q, dtype=float)
        joints = robot.joint_positions(q)
        settle_s = self.scene.config.settle_s
        start = q
        # Standing on two soles, the start is sagged where the servos hold it; a robot without
        # them (or on a stand) settles from the posture itself.
        if (
            settle_s > 0
            and self.scene.free_joint
            and len(robot.soles) == 2
            and "right" in robot.soles
        ):
            start = sagged_start(robot, q, self.scene.kp)
        if self.scene.free_joint:
            self.data.qpos[0:3] = start[0:3]
            x, y, z, w = start[3:7]
            self.data.qpos[3:7] = [w, x, y, z]
        self.data.qpos[self.scene.qpos_index] = robot.joint_positions(start)
        self.servo.reset(joints)
        self.servo.apply(self.data, 1.0)
        mujoco.mj_kinematics(self.model, self.data)
        for device in self.scene.devices:
            device.reset(self.data)
        self._forward()
        self._unstable_seen = self._instabilities()
        if settle_s > 0:
            self._settle(settle_s)
        self.noise.reset()
        self.truth = self._new_truth_log()
        self.device_truth = self._new_device_log()

    def _physics_step(self, fraction: float) -> None:
        """One physics step, the servos at ``fraction`` of the control period.

        The devices' forces act on the state the step starts from (``mj_step1``, then
        ``mj_step2``). Right after ``mj_forward`` (a reading), that state's positions and
        velocities are evaluated already, and ``mj_step1`` would compute the same numbers
        again: the step then starts at ``mj_step2`` (``mj_step`` is ``mj_step1`` then
        ``mj_step2``, and ``mj_forward`` the stages of both before integrating).
        """
        model, data, devices = self.model, self.data, self.scene.devices
        self.servo.apply(data, fraction)
        evaluated, self._evaluated = self._evaluated, False
        if devices:
            if not evaluated:
                mujoco.mj_step1(model, data)
            data.qfrc_applied[:] = 0.0
            for device in devices:
                device.step(data, model.opt.timestep)
            mujoco.mj_step2(model, data)
        elif evaluated:
            mujoco.mj_step2(model, data)
        else:
            mujoco.mj_step(model, data)

    def _forward(self) -> None:
        """``mj_forward``: every derived quantity and sensor at the current state."""
        mujoco.mj_forward(self.model, self.data)
        self._evaluated = True

    def _settle(self, duration_s: float) -> None:
        """Step the world for ``duration_s``, the servos holding their targets, unlogged.

        It ends at ``t = 0``: the devices see negative times, so no switch event fires.
        """
        model, data = self.model, self.data
        steps = max(round(duration_s / model.opt.timestep), 1)
        data.time = -steps * model.opt.timestep
        if self._compiled:
            # The servos hold still targets (their ramp is flat), so where in a period a step
            # falls changes nothing: one compiled call integrates the whole settling.
            self._compiled_period(steps, record=False)
        else:
            for _ in range(steps):
                self._physics_step(1.0)
        data.time = 0.0
        self._forward()
        if not np.all(np.isfinite(data.qpos)) or self._instabilities() > self._unstable_seen:
            raise SimulationError(
                "the start posture diverged while settling",
                hint="check the start posture and the servo gains",
            )

    def read(self) -> Sensors:
        """The sensors at the current time, with noise."""
        s = self.data.sensordata
        wrenches = {
            # MuJoCo's force/torque sensors report what the sole plate exerts on the foot;
            # the ground reaction on the robot is its opposite (a new array, not a view).
            side: Wrench(-s[force], -s[torque])
            for side, (force, torque) in self._ft.items()
        }
        zero = np.zeros(3)
        gyro = self._imu.get("base_gyro")
        accel = self._imu.get("base_accelerometer")
        # Each reading owns its arrays: copies of the sensor block, never views of it.
        clean = Sensors(
            time_s=float(self.data.time),
            joint_positions_rad=s[self._pos].copy(),
            joint_velocities_rad_s=s[self._vel].copy(),
            joint_torques_Nm=s[self._tau].copy(),
            foot_wrenches=wrenches,
            gyro_rad_s=s[gyro].copy() if gyro else zero,
            accelerometer_m_s2=s[accel].copy() if accel else zero,
        )
        # The current's noise is measured with it, then offset and quantized by the ADC.
        return self.torque_sensing.apply(self.noise.apply(clean))

    def command(self, command: JointCommand) -> None:
        """Set the servo targets and integrate one control period.

        Raises:
            SimulationError: If the state diverges (a coordinate not finite, or a state MuJoCo
                found unstable and reset).
        """
        targets = np.asarray(command.positions_rad, dtype=float)
        if targets.shape != (self.scene.robot.n_joints,) or not np.isfinite(targets).all():
            raise SimulationError(
                f"joint command must be {self.scene.robot.n_joints} finite angles, "
                f"got shape {targets.shape}"
            )
        self.servo.set_target(targets, self.control_period_s)
        start_s = float(self.data.time)
        if self._compiled:
            self._compiled_period(self._substeps, self.record_truth)
        else:
            self._python_period()
        # Bring sensors and derived quantities to the state reached, so that read() reports now.
        self._forward()
        # A non-finite coordinate makes the sum non-finite (one reduction, every period); a
        # state MuJoCo found unstable it has reset, which only its warnings tell.
        if not math.isfinite(self._state[0].sum()) or self._unstable():
            raise _diverged(start_s)

    def _instabilities(self) -> int:
        """How many times MuJoCo found the state unstable so far."""
        counts = self._warning_counts
        return int(sum(counts[w] for w in _INSTABILITIES))

    def _unstable(self) -> bool:
        """Whether MuJoCo found the state unstable since the last call (or the reset)."""
        seen = self._instabilities()
        if seen == self._unstable_seen:
            return False
        self._unstable_seen = seen
        return True

    @property
    def plays_compiled(self) -> bool:
        """Whether `play` can run: the compiled loop, and no device in the physics step."""
        return self._compiled and not self.scene.devices

    def period_times(self, periods: int) -> FloatArray:
        """``data.time`` at the start of each of the next ``periods`` control periods [s].

        Counted as MuJoCo counts (``time += timestep`` per physics step), so they are the
        times the readings will carry.
        """
        times = np.empty(periods)
        time_s, dt = float(self.data.time), float(self.model.opt.timestep)
        for k in range(periods):
            times[k] = time_s
            for _ in range(self._substeps):
                time_s += dt
        return times

    def play(self, targets: FloatArray, advance: Callable[[int], None] | None = None) -> FloatArray:
        """`command` each row of ``targets``, one per control period, `read` after each.

        What as many ``command(...)`` then ``read()`` calls do, bit for bit, without returning
        to Python between the periods (`planned_periods`, one call per second of simulated
        time): for commands known before the run, as a playback's are.

        Args:
            targets: (periods x joints) joint position targets [rad].
            advance: Called after each batch of periods with how many it ran (progress).

        Returns:
            (periods x channels) the readings after each period, noise and torque sensing
            applied, in `Sensors` field order (time, positions, velocities, torques, each
            sole's force and moment in `Sensors.foot_wrenches` order, gyro, accelerometer).

        Raises:
            SimulationError: If the commands are not finite angles, the plant cannot play
                (`plays_compiled`), or the state diverges (a coordinate not finite, or a state
                MuJoCo found unstable and reset).
        """
        robot = self.scene.robot
        n = robot.n_joints
        targets = np.ascontiguousarray(targets, dtype=float)
        if targets.ndim != 2 or targets.shape[1] != n or not np.isfinite(targets).all():
            raise SimulationError(
                f"planned joint commands must be rows of {n} finite angles, "
                f"got shape {targets.shape}"
            )
        if not self.plays_compiled:
            raise SimulationError(
                "this plant cannot play planned commands (a device acts in its physics step, "
                "or the compiled loop is off)",
                hint="run the periods one by one with command() and read()",
            )
        model, data, servo = self.model, self.data, self.servo
        # The ramp's arrays are the kernel's to update in place: copies, never the caller's.
        law = (
            servo.target.copy(),
            servo.target.copy(),
            servo.velocity_reference.copy(),
            *servo.law[3:],
        )
        periods = len(targets)
        raw = np.empty((periods, model.nsensordata))
        times = np.empty(periods)
        period_s = self.control_period_s
        batch = max(round(1.0 / period_s), 1)
        done = 0
        while done < periods:
            start, end = done, min(done + batch, periods)
            if self.record_truth:
                buffer, first = self.truth.reserve((end - start) * self._substeps)
            else:
                buffer, first = np.zeros((0, 0)), -1
            evaluated, self._evaluated = self._evaluated, False
            start_s = float(data.time)
            ran = planned_periods(
                *self._pointers,
                (self._substeps, evaluated, start_s, float(model.opt.timestep)),
                period_s,
                targets[start:end],
                law,
                self._servo_indices,
                self._state,
                (buffer, first, bool(self.scene.free_joint), self.truth.root_body, self._plates),
                self._derived,
                data.sensordata,
                raw[start:end],
                times[start:end],
            )
            self._evaluated = True
            done = start + ran
            if ran < end - start or self._unstable():
                # Where in the batch MuJoCo reset an unstable state, its clock no longer says.
                raise _diverged(float(times[done - 1]) if ran < end - start else start_s)
            if times[done - 1] != data.time:
                raise _lost_clock(float(times[done - 1]), float(data.time))
            if advance is not None:
                advance(ran)
        servo.previous, servo.target, servo.velocity_reference = law[0], law[1], law[2]
        return self._readings(raw, times)

    def _readings(self, raw: FloatArray, times: FloatArray) -> FloatArray:
        """`read` of many sensor blocks: noise, then torque sensing, per reading in order."""
        n = self.scene.robot.n_joints
        parts = [times[:, None], raw[:, self._pos], raw[:, self._vel], raw[:, self._tau]]
        for force, torque in self._ft.values():
            # The ground's reaction on the robot (see `read`).
            parts += [-raw[:, force], -raw[:, torque]]
        zero = np.zeros((len(raw), 3))
        gyro, accel = self._imu.get("base_gyro"), self._imu.get("base_accelerometer")
        parts += [raw[:, gyro] if gyro else zero, raw[:, accel] if accel else zero]
        table = np.hstack(parts)
        self.noise.apply_rows(table[:, 1:], n, len(self._ft))
        if self.torque_sensing.enabled:
            torques = slice(1 + 2 * n, 1 + 3 * n)
            table[:, torques] = self.torque_sensing.torques(table[:, torques])
        return table

    def _compiled_period(self, substeps: int, record: bool) -> None:
        """``substeps`` physics steps in one compiled call (`servo_substeps` or the device's).

        Args:
            substeps: Physics steps: a control period's, or the whole settling.
            record: Whether they log truth rows.
        """
        model, data, servo, truth = self.model, self.data, self.servo, self.truth
        if record:
            buffer, first = truth.reserve(substeps)
        else:
            buffer, first = np.zeros((0, 0)), -1
        evaluated, self._evaluated = self._evaluated, False
        period = PeriodArguments(
            data=data,
            pointers=self._pointers,
            clock=(substeps, evaluated, float(data.time), float(model.opt.timestep)),
            servo=servo.law,
            indices=self._servo_indices,
            state=self._state,
            truth=(buffer, first, bool(self.scene.free_joint), truth.root_body, self._plates),
            derived=self._derived,
        )
        if self.scene.devices:
            if record:
                rows, start = self.device_truth.reserve(substeps)
                device_rows = rows[start : start + substeps]
            else:
                device_rows = np.zeros((substeps, 0))
            time_s = self.scene.devices[0].run_period(period, device_rows)
        else:
            time_s = servo_substeps(
                *period.pointers,
                period.clock,
                period.servo,
                period.indices,
                period.state,
                period.truth,
                period.derived,
            )
        # MuJoCo advances time by one addition per step, as the kernel counts it.
        if time_s != data.time:
            # MuJoCo resets a state it finds unstable, its clock with it.
            if self._unstable():
                raise _diverged(time_s - substeps * float(model.opt.timestep))
            raise _lost_clock(time_s, float(data.time))

    def _python_period(self) -> None:
        """One control period, each physics step called from Python."""
        model, data, devices = self.model, self.data, self.scene.devices
        dt = model.opt.timestep
        for substep in range(self._substeps):
            # A step evaluates everything (contacts, CoM, sensors, device forces) at the state it
            # starts from, so a truth row is that starting state and the forces acting during it.
            base = data.qpos[:7].copy() if self.scene.free_joint else None
            self._physics_step((substep + 1) / self._substeps)
            if self.record_truth:
                self.truth.record(data, data.time - dt, base)
                if devices:
                    row = self.device_truth.next_row()
                    row[0] = data.time - dt
                    start = 1
                    for device in devices:
                        values = device.truth_row()
                        row[start : start + values.size] = values
                        start += values.size

    def warning_count(self) -> int:
        """How many MuJoCo warnings (instabilities, contact overflow, ...) occurred so far."""
        return int(sum(w.number for w in self.data.warning))
