"""The config of a lift run: robot, loads, device, motion, reference, observer, tracker."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field

from exobench.control.safety_monitor import SafetyMonitorConfig
from exobench.control.torque_tracking import TorqueTrackingConfig
from exobench.control.vector_field import VectorFieldTrackerConfig
from exobench.devices import DeviceConfig, PneumaticLumbarConfig
from exobench.devices.schedule import SwitchEvent, SwitchSchedule
from exobench.estimation.assist_observer import Initialization
from exobench.io.config_file import StrictConfig
from exobench.motion.lift import LiftMotionConfig
from exobench.motion.recorded_motion import RecordedMotionConfig
from exobench.motion.vector_field import VectorFieldConfig
from exobench.retarget.trial_retargeting import RetargetedTrialConfig
from exobench.robot.robot_config import RobotConfig
from exobench.sim.config import SimConfig


def default_lift_device() -> PneumaticLumbarConfig:
    """The pneumatic device switched on at 2 s and off at 12 s (the default scenario)."""
    events = (SwitchEvent(time_s=2.0, active=True), SwitchEvent(time_s=12.0, active=False))
    return PneumaticLumbarConfig(schedule=SwitchSchedule(events=events))


class ObserverConfig(StrictConfig):
    """The assist-torque observer.

    Attributes:
        gain_per_s: ``K`` [1/s].
        initialization: ``zero`` or the thesis's ``offset`` (``τ̂(0) = f(x(0))``).
        momentum: Use the joint's momentum ``m(x) θ̇`` (false: quasi-static low-pass).
    """

    gain_per_s: float = Field(default=20.0, gt=0, le=500)
    initialization: Initialization = "zero"
    momentum: bool = True


class VectorFieldControllerConfig(StrictConfig):
    """The Chapter 5 tracker over the lift–hold–lower sequence.

    Attributes:
        type: ``vector-field``.
        field: The vector field.
        tracker: Rate shaping.
        own_share: The share of the torque the assisted joint needs that the robot gives itself,
            as the person does who does not relax fully (METHOD.md Chapter 2: the user's own
            torque with the device over the moment; `exobench human analyze` measures it) [-].
            The field's curve is then the rest, ``(1 − own_share) f_trg(x)``: the robot moves on
            once the device gives its share, not all of the torque. 0 is the thesis's relaxed
            person.
    """

    type: Literal["vector-field"] = "vector-field"
    field: VectorFieldConfig = VectorFieldConfig()
    tracker: VectorFieldTrackerConfig = VectorFieldTrackerConfig()
    own_share: float = Field(default=0.0, ge=0.0, lt=1.0)


class TorqueTrackingControllerConfig(StrictConfig):
    """The Chapter 4 tracker over the lift alone.

    Attributes:
        type: ``torque-tracking``.
        gains: Its gains.
    """

    type: Literal["torque-tracking"] = "torque-tracking"
    gains: TorqueTrackingConfig = TorqueTrackingConfig()


ControllerConfig = Annotated[
    VectorFieldControllerConfig | TorqueTrackingControllerConfig, Field(discriminator="type")
]


class LiftRunConfig(StrictConfig):
    """One scenario: robot, loads, device and schedule, motion, controller.

    Attributes:
        duration_s: Simulated time [s].
        controller: ``vector-field`` (default) or ``torque-tracking``.
        motion: The built-in lift, or a recorded one (a retargeted trial's ``trajectory.csv``,
            made into the lift–hold–lower sequence: `RecordedMotionConfig`), or a session's trial
            retargeted on first use and cached (`RetargetedTrialConfig`).
        reference: Model of ``f(x)``: ``inverse-dynamics`` rows or the thesis's ``pendulum``.
        observer: The assist-torque observer.
        safety: The safety monitor beside the tracker (`SafetyMonitor`).
        load_kg_per_wrist: Mass at each wrist [kg] (known to the controller's model).
        device: The device worn (unknown to the controller); null for none.
        robot: The robot.
        sim: The simulated world.
        render: Render the posture strip and a snapshot.
    """

    duration_s: float = Field(default=20.0, gt=0, le=600)
    controller: ControllerConfig = VectorFieldControllerConfig()
    motion: LiftMotionConfig | RecordedMotionConfig | RetargetedTrialConfig = LiftMotionConfig()
    reference: Literal["inverse-dynamics", "pendulum"] = "inverse-dynamics"
    observer: ObserverConfig = ObserverConfig()
    safety: SafetyMonitorConfig = SafetyMonitorConfig()
    load_kg_per_wrist: float = Field(default=2.0, ge=0, le=20)
    device: DeviceConfig | None = Field(default_factory=default_lift_device)
    robot: RobotConfig = RobotConfig()
    sim: SimConfig = SimConfig()
    render: bool = True
