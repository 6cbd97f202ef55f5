"""`LiftSetup`: the controller side of a lift run (path, references, tracker) from its config."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from exobench.control.path_command import PathCommand
from exobench.control.safety_monitor import SafetyMonitor
from exobench.control.torque_tracking import TorqueTrackingController
from exobench.control.vector_field import VectorFieldTracker
from exobench.errors import ConfigError, RobotModelError
from exobench.estimation.assist_observer import AssistTorqueObserver
from exobench.experiments.lift_config import LiftRunConfig, VectorFieldControllerConfig
from exobench.motion.lift import lift_trajectory
from exobench.motion.path import JointPath
from exobench.motion.recorded_motion import (
    RecordedMotionConfig,
    lift_hold_lower_frames,
    own_share_along,
    recorded_start,
)
from exobench.motion.reference import (
    inverse_dynamics_reference,
    joint_inertia_along_path,
    pendulum_reference,
)
from exobench.motion.trajectory import JointTrajectory
from exobench.motion.trajectory_limits import check_trajectory_fits
from exobench.motion.vector_field import VectorField
from exobench.retarget.trial_retargeting import RetargetedTrialConfig
from exobench.robot.model import RobotModel


class LiftSetup:
    """The controller side of a run, built from the config: path, references, controller.

    A `ControlPlan` (``initial_q``, ``controller``) for `Scenario`: the robot starts in the
    motion's bent posture, at ``x = 0``.

    Args:
        robot: The robot model (loads included).
        config: The scenario.
    """

    def __init__(self, robot: RobotModel, config: LiftRunConfig) -> None:
        self.robot = robot
        joint = robot.description.waist_pitch_joint
        if joint is None:
            raise RobotModelError(f"{robot.description.name} names no waist pitch joint")
        self.joint = joint
        self.joint_index = robot.joint_index(joint)
        motion = config.motion
        if isinstance(motion, RetargetedTrialConfig):
            motion = motion.recorded(config.robot.load(False, 0.0))
        own_share: NDArray[np.float64] | None = None
        if isinstance(motion, RecordedMotionConfig):
            recorded = JointTrajectory.load(motion.trajectory)
            check_trajectory_fits(robot, recorded, motion.trajectory)
            trajectory, frames = lift_hold_lower_frames(robot, recorded, motion)
            start = recorded_start(robot, trajectory)
            if motion.own_share is not None:
                own_share = own_share_along(recorded, frames, motion.own_share)
        else:
            trajectory = lift_trajectory(robot, motion)
            start = motion.bent.solve(robot)
        if config.controller.type == "torque-tracking":
            if own_share is not None:
                raise ConfigError(
                    "motion.own_share is for the vector-field tracker",
                    hint="use controller: {type: vector-field}, or drop motion.own_share",
                )
            trajectory = _phase(trajectory, "lift")
        self.trajectory = trajectory
        self.path = JointPath(trajectory)
        if config.reference == "pendulum":
            self.reference = pendulum_reference(robot, self.path, joint)
        else:
            self.reference = inverse_dynamics_reference(robot, self.path, (joint,))
        inertia = joint_inertia_along_path(robot, self.path, joint)
        self.start = start
        self.initial_q: NDArray[np.float64] = self.start.q
        self.command = PathCommand(self.path, robot.joint_names, self.start.joint_positions)
        period = config.sim.control_period_s
        self.observer = AssistTorqueObserver(
            self.reference,
            inertia if config.observer.momentum else None,
            config.observer.gain_per_s,
            period,
            config.observer.initialization,
        )
        lift_end = self.path.phases[0][2] if self.path.phases else 1.0
        self.lift_end_x = float(lift_end)
        self.field: VectorField | None = None
        self.tracker: VectorFieldTracker | TorqueTrackingController
        if isinstance(config.controller, VectorFieldControllerConfig):
            grid = self.reference.x_grid
            on_path = self.path.joint_names.index(joint)
            joint_rad = self.path.position(grid)[:, on_path]
            device_share = 1.0 - config.controller.own_share
            if own_share is not None:
                if config.controller.own_share:
                    raise ConfigError(
                        "the person's own share is given twice (controller.own_share and "
                        "motion.own_share)",
                        hint="keep one of them",
                    )
                device_share = 1.0 - np.interp(grid, self.path.x_samples, own_share)
            self.field = VectorField(
                grid, device_share * self.reference.values[:, 0], config.controller.field, joint_rad
            )
            tracker = config.controller.tracker
            if isinstance(motion, RecordedMotionConfig):
                # A recorded motion's balance was checked at its own timing (the retargeting's
                # ZMP margin): the tracker never drives it faster than `max_pace` times that.
                fastest = motion.max_pace / self.path.duration_s
                if fastest < tracker.max_speed_per_s:
                    tracker = tracker.model_copy(update={"max_speed_per_s": fastest})
            self.tracker = VectorFieldTracker(
                self.command,
                self.field,
                self.observer,
                self.joint_index,
                period,
                tracker,
            )
        else:
            self.tracker = TorqueTrackingController(
                self.command,
                self.reference,
                self.joint_index,
                period,
                config.controller.gains,
                observer=self.observer,
            )
        self.safety: SafetyMonitor | None = None
        self.controller: VectorFieldTracker | TorqueTrackingController | SafetyMonitor
        self.controller = self.tracker
        if config.safety.enabled:
            limit = float(robot.joint_effort_limits()[self.joint_index])
            self.safety = SafetyMonitor(self.tracker, self.joint_index, limit, config.safety)
            self.controller = self.safety


def _phase(trajectory: JointTrajectory, name: str) -> JointTrajectory:
    """The part of a trajectory inside one of its phases."""
    start, end = next((t0, t1) for n, t0, t1 in trajectory.phases if n == name)
    keep = (trajectory.times_s >= start - 1e-9) & (trajectory.times_s <= end + 1e-9)
    return JointTrajectory(
        trajectory.times_s[keep], trajectory.joint_names, trajectory.positions_rad[keep]
    )
