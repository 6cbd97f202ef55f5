"""The control loop of every run: read sensors, step the controller, command, record."""

from __future__ import annotations

import gc
import time
from collections.abc import Sequence
from dataclasses import dataclass

from threadpoolctl import threadpool_limits

from exobench.control.controller import Controller
from exobench.experiments.progress import progress_bar
from exobench.experiments.recorder import Recorder
from exobench.robot.interface import Robot


@dataclass(frozen=True)
class LoopTiming:
    """How long a loop took.

    Attributes:
        wall_s: Wall time of the loop [s].
        step_us: Duration of each ``controller.step`` [µs].
    """

    wall_s: float
    step_us: tuple[float, ...]


def run_control_loop(
    robot: Robot,
    controller: Controller,
    steps: int,
    recorders: Sequence[Recorder] = (),
    label: str = "run",
    show_progress: bool = True,
) -> LoopTiming:
    """Reset the controller on the first reading, then run ``steps`` control periods.

    Each period: the controller steps on the latest reading, the recorders see it, the robot
    carries out the command for one period, the recorders see the new reading. The robot is read
    once per period (plus once at the start), so a noisy sensor draws one sample per reading.

    Args:
        robot: The robot (simulated or not).
        controller: The controller.
        steps: Number of control periods.
        recorders: What to record (see `Recorder`).
        label: Label of the progress bar.
        show_progress: Show the progress bar.

    Returns:
        The loop's timing.
    """
    sensors = robot.read()
    controller.reset(sensors)
    for recorder in recorders:
        recorder.start(sensors, controller)
    step_us: list[float] = []
    # As a real-time loop would: no collector pauses inside the control steps, and no OpenMP
    # thread team (pykdtree's) waking up for single-point queries, which costs milliseconds
    # now and then on a busy machine. The objects alive now are frozen, so the collector's
    # passes during the loop walk only what the loop allocates; a full collection first
    # (90 ms on an evaluation's heap, four loops a condition) is not needed for that: what is
    # garbage now is collected after the loop.
    gc.freeze()
    start = time.perf_counter()
    try:
        with (
            threadpool_limits(limits=1, user_api="openmp"),
            progress_bar(label, steps, enabled=show_progress) as advance,
        ):
            for k in range(steps):
                tick = time.perf_counter()
                command = controller.step(sensors)
                step_us.append((time.perf_counter() - tick) * 1e6)
                for recorder in recorders:
                    recorder.after_step(k, sensors, controller)
                robot.command(command)
                sensors = robot.read()
                for recorder in recorders:
                    recorder.after_command(k, sensors, controller)
                advance()
    finally:
        gc.unfreeze()
    wall_s = time.perf_counter() - start
    for recorder in recorders:
        recorder.finish(sensors, controller)
    return LoopTiming(wall_s, tuple(step_us))
