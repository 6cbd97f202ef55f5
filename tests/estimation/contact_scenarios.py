"""A standing JVRC-1 pulled at the left elbow by a probe, its sensor readings kept (shared by the
contact estimation tests)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from exobench.control.controller import Controller
from exobench.devices.contact_probe import ContactProbe, ContactProbeConfig, held_profile
from exobench.estimation.contact.base_state import BaseStateEstimator
from exobench.estimation.contact.momentum_observer import GeneralizedMomentumObserver
from exobench.experiments.contact_run import nominal_joint_drives
from exobench.experiments.recorder import Recorder
from exobench.experiments.scenario import Scenario, ScenarioRun, hold_posture, run_scenario
from exobench.robot.interface import Sensors
from exobench.robot.model import RobotModel
from exobench.robot.robot_config import RobotConfig
from exobench.robot.standing_posture import solve_standing_posture
from exobench.sim.config import SimConfig


def pull(
    name: str, link: str, force_N: float, start_s: float, end_s: float, **kwargs
) -> ContactProbeConfig:
    """A pull that ramps up over 0.1 s at ``start_s`` and down at ``end_s``."""
    return ContactProbeConfig(
        name=name,
        link=link,
        profile=held_profile(start_s, end_s, force_N),
        **kwargs,
    )


# 25 N on the left elbow (the thesis's case), 5 cm down the link, pulling outwards, forwards
# and a little down, from 0.8 s to 1.8 s.
ELBOW_PULL = pull(
    "probe",
    "L_ELBOW_P_S",
    25.0,
    0.8,
    1.8,
    point_in_link_m=(0.0, 0.0, -0.05),
    direction=(0.3, 1.0, -0.2),
)


class SensorLog(Recorder):
    """Every reading the controller got, in order."""

    def __init__(self) -> None:
        self.readings: list[Sensors] = []

    def start(self, sensors: Sensors, controller: Controller) -> None:
        self.readings.append(sensors)

    def after_command(self, k: int, sensors: Sensors, controller: Controller) -> None:
        self.readings.append(sensors)


@dataclass(frozen=True)
class ContactRun:
    """A contact scenario's robot, readings and truth."""

    robot: RobotModel
    readings: list[Sensors]
    run: ScenarioRun
    sim: SimConfig

    def truth_at(self, time_s: float, columns: list[str]) -> np.ndarray:
        """The device truth's ``columns`` at the physics step nearest ``time_s``."""
        truth = self.run.device_truth
        names = list(self.run.device_columns)
        row = min(int(np.searchsorted(truth[:, 0], time_s)), truth.shape[0] - 1)
        return truth[row, [names.index(c) for c in columns]]


def run_contact_scenario(
    probes: tuple[ContactProbeConfig, ...], duration_s: float, sim: SimConfig | None = None
) -> ContactRun:
    """The robot standing in its posture, the probes on it, every reading kept."""

    def plan(robot: RobotModel):
        return hold_posture(solve_standing_posture(robot))

    base = Scenario.assemble(RobotConfig(), sim or SimConfig(), 0.0, None, duration_s, plan)
    devices = tuple(ContactProbe(base.robot, probe) for probe in probes)
    scenario = Scenario(base.robot, base.sim, base.plan, duration_s, devices)
    log = SensorLog()
    run = run_scenario(scenario, (log,), show_progress=False)
    return ContactRun(base.robot, log.readings, run, base.sim)


@dataclass(frozen=True)
class Estimate:
    """The estimators' output at one reading."""

    time_s: float
    q: np.ndarray
    residual: np.ndarray
    force_N: np.ndarray


def estimate(run: ContactRun, gain_per_s: float = 50.0) -> list[Estimate]:
    """The base state and the observer along a run (from its first reading)."""
    base = BaseStateEstimator(run.robot)
    observer = GeneralizedMomentumObserver(
        run.robot, gain_per_s, nominal_joint_drives(run.robot, run.sim)
    )
    state = base.reset(run.readings[0])
    observer.reset(state.q, state.v, run.readings[0])
    out = []
    for reading in run.readings[1:]:
        state = base.step(reading)
        residual = observer.step(state.q, state.v, reading).copy()
        force, _ = observer.base_wrench_world(state.q)
        out.append(Estimate(reading.time_s, state.q.copy(), residual, force))
    return out
