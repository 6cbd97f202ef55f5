"""`exobench bench`: speed figures of the simulator, the model and the loops, saved as JSON."""

from __future__ import annotations

import os
import platform
import tempfile
import time
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
import pinocchio as pin
from threadpoolctl import threadpool_limits

from exobench import __version__
from exobench.campaign.config import CampaignAxis, CampaignConfig
from exobench.campaign.ray_cluster import require_ray
from exobench.campaign.results import require_pyarrow
from exobench.campaign.run_campaign import run_campaign
from exobench.devices import PneumaticLumbarConfig
from exobench.devices.schedule import parse_schedule
from exobench.errors import OptionalDependencyError
from exobench.evaluation.config import ConditionConfig, EvaluationConfig
from exobench.evaluation.evaluate import run_evaluation
from exobench.evaluation.protocol import run_condition
from exobench.experiments.hold import run_hold
from exobench.experiments.hold_config import HoldConfig
from exobench.experiments.lift_config import LiftRunConfig
from exobench.experiments.lift_run import lift_scenario, run_lift
from exobench.experiments.stand import StandConfig, run_stand
from exobench.motion.vector_field import VectorField
from exobench.robot.model import load_robot_model
from exobench.robot.standing_posture import solve_standing_posture
from exobench.sim.config import NoiseConfig, SimConfig
from exobench.sim.plant import MujocoPlant
from exobench.sim.scene import build_scene


def _median_per_call_us(function: Any, calls: int, repeats: int = 5) -> float:
    """Median over ``repeats`` batches of the time per call [µs]."""
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(calls):
            function()
        samples.append((time.perf_counter() - start) / calls * 1e6)
    return float(np.median(samples))


def mujoco_step_us(steps: int = 2000) -> float:
    """Time of one ``mj_step`` of the standing scene (robot on the floor, servos on) [µs]."""
    robot = load_robot_model()
    plant = MujocoPlant(build_scene(robot), solve_standing_posture(robot).q, record_truth=False)
    model, data = plant.model, plant.data
    for _ in range(200):
        mujoco.mj_step(model, data)
    return _median_per_call_us(lambda: mujoco.mj_step(model, data), steps)


def mujoco_only_realtime_factor(config: EvaluationConfig | None = None) -> float:
    """Real-time factor of one evaluation condition's scene stepped by MuJoCo alone.

    The demo's first condition (robot, loads, the device's bodies) from its start state, for
    both steps' simulated time, in one ``mj_step(..., nstep)`` call: no Python in the loop. The
    servos' PD law becomes MuJoCo's own (affine-bias actuators with the servos' gains holding
    the start posture), so the robot stands as in the evaluation; the device's Python forces
    are absent. This is the ceiling `evaluation_realtime_factor` is measured against.
    """
    config = config or EvaluationConfig()
    condition = config.conditions[0]
    scenario = lift_scenario(config.run_config(condition))
    plant = scenario.build_plant()
    model, data, scene = plant.model, plant.data, plant.scene
    for joint, actuator in enumerate(scene.actuator_index):
        model.actuator_gaintype[actuator] = mujoco.mjtGain.mjGAIN_FIXED
        model.actuator_gainprm[actuator, 0] = scene.kp[joint]
        model.actuator_biastype[actuator] = mujoco.mjtBias.mjBIAS_AFFINE
        model.actuator_biasprm[actuator, :3] = (0.0, -scene.kp[joint], -scene.kd[joint])
    data.ctrl[scene.actuator_index] = data.qpos[scene.qpos_index]
    steps = round(2.0 * config.duration_s / model.opt.timestep)
    start = time.perf_counter()
    mujoco.mj_step(model, data, nstep=steps)
    wall = time.perf_counter() - start
    return float(steps * model.opt.timestep / wall)


def evaluation_realtime_factor(config: EvaluationConfig | None = None) -> tuple[float, int]:
    """Real-time factor of one evaluation condition: both steps, no rendering, no report.

    Its two steps' simulated time over the wall time of the whole condition: setting up, step 1,
    every replay of step 2, the subtraction and the tables.

    Returns:
        The factor and how many times the condition's duration was simulated (step 1 and each
        replay of step 2).
    """
    config = (config or EvaluationConfig()).model_copy(update={"render": False})
    condition = config.conditions[0]
    with tempfile.TemporaryDirectory(prefix="exobench-bench-") as tmp:
        start = time.perf_counter()
        facts = run_condition(config, condition, Path(tmp) / condition.name, False)
        wall = time.perf_counter() - start
    return facts.simulated_s / wall, 1 + facts.replays


def overhead_figures() -> dict[str, float]:
    """The evaluation's overhead over bare physics, on the demo's first condition.

    `mujoco_only_realtime_factor`, `evaluation_realtime_factor` and their ratio, measured one
    after the other in this process. The protocol simulates the duration once per replay as
    well as for step 1 but is credited two steps, so ``overhead_ratio`` is at least
    ``passes / 2`` however fast the loop; ``overhead_ratio_per_physics_step`` credits every
    simulated pass and measures the loop's own cost over bare physics.
    """
    mujoco_only = mujoco_only_realtime_factor()
    evaluation, passes = evaluation_realtime_factor()
    return {
        "mujoco_only_realtime_factor": mujoco_only,
        "evaluation_realtime_factor": evaluation,
        "overhead_ratio": mujoco_only / evaluation,
        "evaluation_simulated_passes": float(passes),
        "overhead_ratio_per_physics_step": mujoco_only / (evaluation * passes / 2.0),
    }


def pinocchio_rnea_us(calls: int = 5000, seed: int = 0) -> float:
    """Time of one Pinocchio RNEA call from Python, random state, free-flyer JVRC-1 [µs]."""
    robot = load_robot_model()
    model, data = robot.pinocchio, robot.create_data()
    rng = np.random.default_rng(seed)
    lower, upper = robot.joint_position_limits()
    q = robot.configuration(rng.uniform(lower, upper), np.zeros(3))
    v = rng.normal(size=robot.nv)
    a = rng.normal(size=robot.nv)
    return _median_per_call_us(lambda: pin.rnea(model, data, q, v, a), calls)


def stand_realtime_factor(duration_s: float = 10.0) -> float:
    """Real-time factor of the `sim stand` loop (5 ms servo loop, truth logged)."""
    with tempfile.TemporaryDirectory(prefix="exobench-bench-") as tmp:
        summary = run_stand(
            StandConfig(duration_s=duration_s, snapshot=False),
            Path(tmp) / "stand",
            show_progress=False,
        )
    return summary.loop.realtime_factor


def hold_realtime_factor(duration_s: float = 6.0) -> float:
    """Real-time factor of `sim hold` wearing the pneumatic device (strap forces every 1 ms)."""
    with tempfile.TemporaryDirectory(prefix="exobench-bench-") as tmp:
        config = HoldConfig(
            duration_s=duration_s,
            device=PneumaticLumbarConfig(schedule=parse_schedule("on=1")),
            snapshot=False,
        )
        summary = run_hold(config, Path(tmp) / "hold", show_progress=False)
    return summary.loop.realtime_factor


def control_step_us(duration_s: float = 20.0) -> dict[str, float]:
    """Median and p99 of one control step (sensors in, observer, tracker, command out) [µs].

    Measured in the default `exobench run` scenario (vector-field tracker, pneumatic device).
    """
    with tempfile.TemporaryDirectory(prefix="exobench-bench-") as tmp:
        summary = run_lift(
            LiftRunConfig(duration_s=duration_s, render=False),
            Path(tmp) / "run",
            show_progress=False,
        )
    return {
        "control_step_us_median": summary.control_step_us_median,
        "control_step_us_p99": summary.control_step_us_p99,
        "lift_run_realtime_factor": summary.loop.realtime_factor,
    }


def vector_field_query_us(
    sizes: tuple[int, ...] = (100, 1000, 10000, 100000), queries: int = 2000, seed: int = 0
) -> dict[str, float]:
    """Time of one vector-field evaluation (k-d tree nearest point + field) by curve size [µs]."""
    rng = np.random.default_rng(seed)
    results = {}
    for n in sizes:
        x = np.linspace(0.0, 1.0, n)
        field = VectorField(x, -90.0 * np.cos(3.0 * np.pi * x) ** 2)
        states = np.column_stack([rng.uniform(0, 1, queries), rng.uniform(-100, 10, queries)])
        with threadpool_limits(limits=1, user_api="openmp"):
            start = time.perf_counter()
            for xs, tau in states:
                field.at(float(xs), float(tau))
            results[str(n)] = (time.perf_counter() - start) / queries * 1e6
    return results


def demo_timing() -> dict[str, float]:
    """Wall time [s] and real-time factor of `exobench demo` (all steps, report included)."""
    with tempfile.TemporaryDirectory(prefix="exobench-bench-") as tmp:
        summary = run_evaluation(EvaluationConfig(), Path(tmp) / "demo", show_progress=False)
    return {
        "demo_wall_s": summary.wall_time_s,
        "demo_realtime_factor": summary.realtime_factor,
    }


def retarget_frames_per_s(repeats: int = 3) -> dict[str, float]:
    """Frames per second of `exobench retarget` on the synthetic stoop lift (one core).

    The whole chain per frame: identification, feasibility, quality; 500 frames at 100 Hz. The
    fastest of ``repeats`` runs (as `timeit` reports: the others measure what else the machine
    was doing); each run builds its own collision hulls.
    """
    from exobench.human.synthetic import SyntheticSubjectConfig, write_synthetic_session
    from exobench.retarget.recording import session_recording
    from exobench.retarget.retargeting import retarget_markers
    from exobench.retarget.robot_loads import WornDeviceMass, robot_load_kg, with_load_and_device

    with tempfile.TemporaryDirectory(prefix="exobench-bench-") as tmp:
        folder = Path(tmp)
        write_synthetic_session(
            folder, SyntheticSubjectConfig(loads_kg=(10.0,), styles=("stoop",), repetitions=1)
        )
        recording = session_recording(folder / "session.yaml", "stoop_10kg_device")
    robot = load_robot_model()
    load = robot_load_kg(recording.load_kg, recording.person_mass_kg, robot.total_mass_kg)
    loaded = with_load_and_device(robot, load, WornDeviceMass())
    walls = []
    with threadpool_limits(limits=1):
        for _ in range(repeats):
            start = time.perf_counter()
            result = retarget_markers(recording.markers, loaded)
            walls.append(time.perf_counter() - start)
    return {
        "retarget_frames_per_s": result.quality.frames / min(walls),
        "retarget_frames_per_s_slowest": result.quality.frames / max(walls),
        "retarget_frames": float(result.quality.frames),
    }


def _estimator_step_times(config: Any, touched_when: int) -> tuple[list[float], list[float]]:
    """How long each `ContactEstimator.step` of a scenario's readings takes [s].

    Returns:
        The steps while at least ``touched_when`` contacts are found, and those while none is.
    """
    from exobench.estimation.contact.contact_estimator import ContactEstimator
    from exobench.experiments.contact_run import contact_scenario_run, nominal_joint_drives

    robot, thresholds, _, monitor = contact_scenario_run(config)
    drives = nominal_joint_drives(robot, config.sim)
    estimator = ContactEstimator(robot, thresholds, config.estimator, drives=drives)
    estimator.reset(monitor.readings[0])
    free: list[float] = []
    touched: list[float] = []
    with threadpool_limits(limits=1):
        for reading in monitor.readings[1:]:
            start = time.perf_counter()
            estimate = estimator.step(reading)
            elapsed = time.perf_counter() - start
            if len(estimate.contacts) >= touched_when:
                touched.append(elapsed)
            elif not estimate.in_contact:
                free.append(elapsed)
    return touched, free


def contact_step_us() -> dict[str, float]:
    """Time of one `ContactEstimator.step` [µs] (medians; the 99th percentile for three).

    One contact: the thesis's elbow pull; a step also searches the link, fits the line of action
    and crosses it with the mesh. Three: `examples/contact_three_pushes.yaml`'s pushes, told
    apart by the `MultiContactTracker` (a search of the candidates every 50 ms and while a
    contact comes or goes, tracked in between).
    """
    from exobench.estimation.contact.contact_estimator import ContactEstimatorConfig
    from exobench.experiments.contact_run import THREE_PUSHES, ContactScenarioConfig

    one, free = _estimator_step_times(ContactScenarioConfig(), 1)
    three_at_once = ContactScenarioConfig(
        duration_s=3.8,
        probes=THREE_PUSHES,
        estimator=ContactEstimatorConfig(kind="push", max_contacts=3),
    )
    three, _ = _estimator_step_times(three_at_once, 3)
    return {
        "contact_step_us": float(np.median(one)) * 1e6 if one else float("nan"),
        "contact_free_step_us": float(np.median(free)) * 1e6 if free else float("nan"),
        "contact_step_us_three": float(np.median(three)) * 1e6 if three else float("nan"),
        "contact_step_us_three_p99": float(np.percentile(three, 99)) * 1e6
        if three
        else float("nan"),
    }


def bench_campaign(points: int = 6) -> CampaignConfig:
    """The campaign `campaign_points_per_hour` runs: the 4 kg lift of 9 s, seeds as points.

    Torque noise on, so that each seed is its own evaluation; one replay (no corrections), no
    rendering and no per-point report, so that the figure takes about a minute and what is
    timed is the evaluations and the campaign's own work.
    """
    base = EvaluationConfig(
        duration_s=9.0,
        render=False,
        replay_corrections=0,
        conditions=(ConditionConfig(name="4kg", load_kg=4.0, target_pressure_MPa=0.3),),
        sim=SimConfig(noise=NoiseConfig(joint_torque_Nm=1.0)),
    )
    axis = CampaignAxis(
        name="seed", path="sim.noise.seed", values=tuple(range(1, points + 1)), replicate=True
    )
    return CampaignConfig(name="bench", base=base, axes=(axis,), point_reports=False)


def campaign_points_per_hour(points: int = 6) -> dict[str, Any]:
    """Campaign throughput on a local Ray instance with 1 and with 2 workers.

    The same `bench_campaign` twice, into fresh folders. ``campaign_points_per_hour_*`` is the
    throughput with the workers warm (`steady_points_per_hour`: each worker's first point, which
    pays its start, left out), what a campaign of many points sees; ``..._with_start_*`` counts
    every point from the first task's submission (Ray's own start left out).

    Returns:
        ``campaign_points_per_hour_1`` and ``_2``, ``campaign_speedup_2_workers`` (their ratio),
        ``campaign_points_per_hour_with_start_1`` and ``_2``,
        ``campaign_busy_fraction_2`` (the points' own wall time over the 2 workers' time: below
        1 where Ray or the driver keeps a worker waiting; the speedup can stay below 2 with it
        near 1 where two evaluations at once run slower on the machine itself) and
        ``campaign_worker_peak_rss_MiB`` (the largest worker's peak resident memory); None for
        each, and ``campaign_skipped`` saying why, without Ray.
    """
    try:
        require_ray()
        require_pyarrow()
    except OptionalDependencyError as error:
        return {
            "campaign_points_per_hour_1": None,
            "campaign_points_per_hour_2": None,
            "campaign_speedup_2_workers": None,
            "campaign_points_per_hour_with_start_1": None,
            "campaign_points_per_hour_with_start_2": None,
            "campaign_busy_fraction_2": None,
            "campaign_worker_peak_rss_MiB": None,
            "campaign_skipped": error.one_line(),
        }
    rates, started, busy, peaks = {}, {}, {}, []
    config = bench_campaign(points)
    with tempfile.TemporaryDirectory(prefix="exobench-bench-") as tmp:
        for workers in (1, 2):
            summary = run_campaign(
                config, Path(tmp) / f"workers{workers}", workers=workers, show_progress=False
            )
            run = summary["this_run"]
            rates[workers] = float(run["steady_points_per_hour"])
            started[workers] = float(run["points_per_hour"])
            busy[workers] = float(run["busy_s"]) / (workers * float(run["points_wall_s"]))
            peaks.append(float(run["peak_rss_MiB"]))
    return {
        "campaign_points_per_hour_1": rates[1],
        "campaign_points_per_hour_2": rates[2],
        "campaign_speedup_2_workers": rates[2] / rates[1],
        "campaign_points_per_hour_with_start_1": started[1],
        "campaign_points_per_hour_with_start_2": started[2],
        "campaign_busy_fraction_2": busy[2],
        "campaign_worker_peak_rss_MiB": max(peaks),
    }


def run_bench() -> dict[str, Any]:
    """All figures, with the machine they were measured on."""
    return {
        "exobench_version": __version__,
        "machine": {
            "platform": platform.platform(),
            "processor": platform.processor() or platform.machine(),
            "cpu_count": os.cpu_count(),
            "python": platform.python_version(),
            "mujoco": mujoco.__version__,
            "pinocchio": pin.__version__,
        },
        "mujoco_step_us": mujoco_step_us(),
        "pinocchio_rnea_us": pinocchio_rnea_us(),
        "stand_realtime_factor": stand_realtime_factor(),
        "hold_pneumatic_realtime_factor": hold_realtime_factor(),
        **control_step_us(),
        "vector_field_query_us": vector_field_query_us(),
        **retarget_frames_per_s(),
        **contact_step_us(),
        **overhead_figures(),
        **demo_timing(),
        **campaign_points_per_hour(),
    }
