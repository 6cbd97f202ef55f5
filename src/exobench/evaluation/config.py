"""Configuration of an evaluation: the device, the conditions (loads), the motion, the tracker."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from exobench.control.safety_monitor import SafetyMonitorConfig
from exobench.devices import DeviceConfig
from exobench.experiments.lift_config import (
    ControllerConfig,
    LiftRunConfig,
    VectorFieldControllerConfig,
    default_lift_device,
)
from exobench.io.config_file import StrictConfig, require_unique
from exobench.motion.lift import LiftMotionConfig
from exobench.motion.recorded_motion import RecordedMotionConfig
from exobench.retarget.trial_retargeting import RetargetedTrialConfig
from exobench.robot.robot_config import RobotConfig
from exobench.sim.config import SimConfig


class ConditionConfig(StrictConfig):
    """One condition of the evaluation.

    Attributes:
        name: Short name (``4kg``).
        load_kg: Total load, split over the wrists [kg].
        target_pressure_MPa: Regulated pressure of a pneumatic device for this condition [MPa]
            (null: the device's own).
    """

    name: str = Field(pattern=r"^[A-Za-z0-9_-]+$")
    load_kg: float = Field(ge=0, le=20)
    target_pressure_MPa: float | None = Field(default=None, ge=0, le=1)


def _default_conditions() -> tuple[ConditionConfig, ...]:
    # The thesis's 4 kg and 6 kg; the pressure that lifts JVRC-1 with 3 kg per wrist is higher.
    return (
        ConditionConfig(name="4kg", load_kg=4.0, target_pressure_MPa=0.3),
        ConditionConfig(name="6kg", load_kg=6.0, target_pressure_MPa=0.35),
    )


class EvaluationConfig(StrictConfig):
    """An evaluation of one device under several conditions.

    Attributes:
        device: The device evaluated (its schedule is the operator's switch).
        conditions: The loads.
        controller: The tracker of step 1 (vector field by default).
        step1: ``tracker``: the device moves the robot through the tracker (active devices);
            ``playback``: the servos play the motion at its sampled timing while the device acts
            (a passive device supports but does not drive the motion).
        playback_start_s: When the playback starts [s].
        replay_corrections: Replays of step 2 after the first, each correcting the torques fed
            forward to its servos by what the last one needed (`replay_measured_angles`; 0: one
            replay with step 1's measured torques fed forward); the replay that came closest to
            step 1's angles is kept.
        replay_correction_cutoff_hz: Low-pass cutoff of the legs' corrections [Hz].
        replay_inertial_cutoff_hz: Low-pass cutoff of the upper body's corrections, which add
            the inertial torque of the last replay's angle gap [Hz].
        duration_s: Length of each step [s].
        safety: The safety monitor beside step 1's tracker.
        motion: The built-in lift, or a recorded one (a retargeted trial's ``trajectory.csv``,
            made into the lift–hold–lower sequence: `RecordedMotionConfig`), or a session's trial
            retargeted on first use and cached (`RetargetedTrialConfig`).
        robot: The robot.
        sim: The simulated world.
        render: Render the robot wearing the device.
        device_contacts: Estimate how hard the device pushes the robot where it is strapped,
            in step 1, from the robot's sensors alone (`estimate_device_contacts`):
            ``device_contacts.json`` and ``.csv`` in each condition's folder, the headline in
            the summary.
        device_contacts_search: With ``device_contacts``, also run the whole contact
            estimator on step 1's readings, the device declared but its links found by the
            search (`assign_attachments`): each link's share of the supported hold found and
            the forces found there, any other contact found (about 20 s of a core per
            condition).
    """

    device: DeviceConfig = Field(default_factory=default_lift_device)
    conditions: tuple[ConditionConfig, ...] = Field(
        default_factory=_default_conditions, min_length=1
    )
    controller: ControllerConfig = VectorFieldControllerConfig()
    step1: Literal["tracker", "playback"] = "tracker"
    playback_start_s: float = Field(default=3.0, ge=0)
    replay_corrections: int = Field(default=2, ge=0, le=10)
    replay_correction_cutoff_hz: float = Field(default=1.0, gt=0.0, le=20.0)
    replay_inertial_cutoff_hz: float = Field(default=5.0, gt=0.0, le=20.0)
    duration_s: float = Field(default=20.0, gt=0, le=600)
    safety: SafetyMonitorConfig = SafetyMonitorConfig()
    motion: LiftMotionConfig | RecordedMotionConfig | RetargetedTrialConfig = LiftMotionConfig()
    robot: RobotConfig = RobotConfig()
    sim: SimConfig = SimConfig()
    render: bool = True
    device_contacts: bool = False
    device_contacts_search: bool = False

    @model_validator(mode="after")
    def _unique_conditions(self) -> EvaluationConfig:
        # Each condition's tables go to conditions/<name>/: one name twice overwrites them.
        require_unique([c.name for c in self.conditions], "condition names")
        if self.device_contacts and self.sim.fixed_base:
            raise ValueError(
                "device_contacts needs the robot standing on its soles (sim.fixed_base: false): "
                "the contact estimator's base state comes from the IMU and the stance legs"
            )
        if self.device_contacts_search and not self.device_contacts:
            raise ValueError(
                "device_contacts_search needs device_contacts: true (the search is judged "
                "beside the declared attachments' forces)"
            )
        return self

    def run_config(self, condition: ConditionConfig) -> LiftRunConfig:
        """The step-1 scenario of a condition."""
        device = self.device
        if condition.target_pressure_MPa is not None and hasattr(device, "target_pressure_MPa"):
            device = device.model_copy(
                update={"target_pressure_MPa": condition.target_pressure_MPa}
            )
        controller = self.controller
        if self.step1 == "playback":
            # The whole sequence is played; its path is the vector field's.
            controller = VectorFieldControllerConfig()
        return LiftRunConfig(
            duration_s=self.duration_s,
            controller=controller,
            safety=self.safety,
            motion=self.motion,
            load_kg_per_wrist=condition.load_kg / 2.0,
            device=device,
            robot=self.robot,
            sim=self.sim,
            render=self.render,
        )
