"""`Scenario`: robot and loads, devices, motion and controller, in one; `run_scenario` runs it.

The one place where what a run needs is put together and run through the one control loop.
Every command (stand, hold, run, evaluate, and those to come) describes its run as a scenario:
the robot model with the loads as point masses (known to the controller), the devices (known
only to the simulated world), a control plan (the start configuration and the controller that
carries out the motion) and a duration.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import Generic, Protocol, TypeVar

import numpy as np
from numpy.typing import NDArray

from exobench.control.controller import Controller, OpenLoopController
from exobench.control.posture_hold import PostureHoldController
from exobench.devices import DeviceConfig, build_device
from exobench.experiments.control_loop import LoopTiming, run_control_loop
from exobench.experiments.fall_monitor import FallMonitor
from exobench.experiments.open_loop_run import run_open_loop
from exobench.experiments.recorder import Recorder
from exobench.experiments.sensor_recorder import SensorRecorder
from exobench.robot.interface import FallVerdict
from exobench.robot.model import RobotModel
from exobench.robot.robot_config import RobotConfig
from exobench.robot.standing_posture import StandingPosture
from exobench.sim.config import SimConfig
from exobench.sim.device import SimulatedDevice
from exobench.sim.fall_detection import detect_fall
from exobench.sim.plant import MujocoPlant
from exobench.sim.scene import build_scene

FloatArray = NDArray[np.float64]


class ControlPlan(Protocol):
    """Where the robot starts and the controller that moves it from there."""

    @property
    def initial_q(self) -> FloatArray:
        """Start configuration, Pinocchio's convention."""
        ...

    @property
    def controller(self) -> Controller:
        """The controller of the run."""
        ...


@dataclass(frozen=True)
class FixedPlan:
    """A control plan given as its two parts.

    Attributes:
        initial_q: Start configuration, Pinocchio's convention.
        controller: The controller of the run.
    """

    initial_q: FloatArray
    controller: Controller


def hold_posture(posture: StandingPosture) -> FixedPlan:
    """The plan of a run that starts in ``posture`` and holds it."""
    return FixedPlan(posture.q, PostureHoldController(posture.joint_positions))


PlanT = TypeVar("PlanT", bound=ControlPlan)


class WorldConfig(Protocol):
    """What a command's config says about the world of its run (hold, run, evaluate, ...)."""

    @property
    def robot(self) -> RobotConfig:
        """Which robot."""
        ...

    @property
    def sim(self) -> SimConfig:
        """The simulated world."""
        ...

    @property
    def load_kg_per_wrist(self) -> float:
        """Mass held at each wrist [kg]."""
        ...

    @property
    def device(self) -> DeviceConfig | None:
        """The device worn; None for none."""
        ...

    @property
    def duration_s(self) -> float:
        """Simulated time [s]."""
        ...


@dataclass(frozen=True)
class Scenario(Generic[PlanT]):
    """Everything a run needs.

    Attributes:
        robot: The robot model, loads included as point masses.
        sim: The simulated world.
        plan: Start configuration and controller.
        duration_s: Simulated time [s].
        devices: The devices the robot wears (unknown to the controller).
        noise_stream: The run's sensor-noise stream (`SensorNoise`): runs that are separate
            experiments (an evaluation's steps, its replays) get separate streams.
    """

    robot: RobotModel
    sim: SimConfig
    plan: PlanT
    duration_s: float
    devices: tuple[SimulatedDevice, ...] = field(default=())
    noise_stream: tuple[int, ...] = ()

    @classmethod
    def assemble(
        cls,
        robot: RobotConfig,
        sim: SimConfig,
        load_kg_per_wrist: float,
        device: DeviceConfig | None,
        duration_s: float,
        plan: Callable[[RobotModel], PlanT],
    ) -> Scenario[PlanT]:
        """Load the robot with its loads, build the device, make the plan for that robot.

        Args:
            robot: Which robot.
            sim: The simulated world.
            load_kg_per_wrist: Mass held at each wrist [kg].
            device: The device worn; None for none.
            duration_s: Simulated time [s].
            plan: Makes the control plan for the loaded robot as the controller knows it
                (``robot.model_error`` off the true one, which the world uses).

        Returns:
            The scenario.
        """
        model = robot.load(sim.fixed_base, load_kg_per_wrist)
        devices = (build_device(model, device),) if device is not None else ()
        # The world is the true robot; the controller plans with the model it believes in.
        believed = robot.load_believed(sim.fixed_base, load_kg_per_wrist)
        return cls(model, sim, plan(believed), duration_s, devices)

    @classmethod
    def from_config(
        cls, config: WorldConfig, plan: Callable[[RobotModel], PlanT]
    ) -> Scenario[PlanT]:
        """`assemble` from a config that names robot, sim, load, device and duration."""
        return cls.assemble(
            config.robot,
            config.sim,
            config.load_kg_per_wrist,
            config.device,
            config.duration_s,
            plan,
        )

    @property
    def steps(self) -> int:
        """Number of control periods."""
        return round(self.duration_s / self.sim.control_period_s)

    @property
    def controller(self) -> Controller:
        """The plan's controller."""
        return self.plan.controller

    def with_controller(self, controller: Controller) -> Scenario[FixedPlan]:
        """The same scenario, devices included, run by another controller."""
        plan = FixedPlan(self.plan.initial_q, controller)
        return Scenario(
            self.robot, self.sim, plan, self.duration_s, self.devices, self.noise_stream
        )

    def without_devices(self, controller: Controller) -> Scenario[FixedPlan]:
        """The same robot, world, start and duration with no device and another controller."""
        return replace(self.with_controller(controller), devices=())

    def build_plant(self) -> MujocoPlant:
        """The simulated world at the start configuration (scene compiled, devices bound)."""
        scene = build_scene(self.robot, self.sim, self.devices)
        return MujocoPlant(scene, self.plan.initial_q, noise_stream=self.noise_stream)


@dataclass(frozen=True)
class ScenarioRun:
    """What running a scenario produced.

    Attributes:
        plant: The simulated world after the run (truth logs, warnings).
        series: Sensor readings, ``steps + 1`` rows of `sensor_columns`.
        timing: Wall time and control-step durations.
        sensor_fall: The fall verdict from the robot's sensors alone (`SensorFallDetector`).
    """

    plant: MujocoPlant
    series: FloatArray
    timing: LoopTiming
    sensor_fall: FallVerdict = field(default_factory=lambda: FallVerdict(False))

    # The logs are copied out once: summaries, plots and tables each read them, and a device log
    # of a 20 s run is tens of megabytes.
    @cached_property
    def truth(self) -> FloatArray:
        """Ground truth of the world, every physics step (`TRUTH_COLUMNS`)."""
        return self.plant.truth.as_array()

    @cached_property
    def device_truth(self) -> FloatArray:
        """Ground truth of the devices, every physics step."""
        return self.plant.device_truth.as_array()

    @property
    def device_columns(self) -> tuple[str, ...]:
        """Columns of `device_truth`."""
        return self.plant.device_truth.columns

    def fall(self) -> FallVerdict:
        """Whether and when the robot fell, as its own sensors tell (what a lab would know)."""
        return self.sensor_fall

    def truth_fall(self) -> FallVerdict:
        """The same from the simulator's truth (base height and attitude): the cross-check."""
        return detect_fall(self.truth)


def run_scenario(
    scenario: Scenario[PlanT],
    recorders: Sequence[Recorder] = (),
    *,
    plant: MujocoPlant | None = None,
    steps: int | None = None,
    label: str = "run",
    show_progress: bool = True,
) -> ScenarioRun:
    """Run a scenario through the control loop, the sensors always recorded.

    Args:
        scenario: The scenario.
        recorders: What to record besides the sensors.
        plant: The plant to run on (when a recorder needs it first); built when None.
        steps: Control periods to run; the scenario's duration when None.
        label: Label of the progress bar.
        show_progress: Show a progress bar.

    Returns:
        The plant after the run, the sensor table and the loop's timing.
    """
    plant = plant if plant is not None else scenario.build_plant()
    controller = scenario.controller
    periods = scenario.steps if steps is None else steps
    if not recorders and isinstance(controller, OpenLoopController) and plant.plays_compiled:
        # A playback's commands are known once it is reset: played in compiled code, with the
        # same readings and truth as the loop's (`run_open_loop`).
        table, timing = run_open_loop(plant, controller, periods, label, show_progress)
    else:
        sensors = SensorRecorder()
        timing = run_control_loop(
            plant, controller, periods, (sensors, *recorders), label, show_progress
        )
        table = sensors.table()
    # The fall detector only reads: over the table, at less than half its cost reading by reading
    # inside the loop, with the same verdict.
    return ScenarioRun(plant, table, timing, FallMonitor(scenario.robot).judge(table))
