"""`run_path_scenario`: a scenario whose controller follows a path, with its state and postures."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from exobench.experiments.path_state_recorder import PathStateRecorder
from exobench.experiments.posture_recorder import PostureRecorder, RecordedPosture, every
from exobench.experiments.scenario import PlanT, Scenario, ScenarioRun, run_scenario
from exobench.motion.path_table import PathTable

POSTURE_EVERY = 20
"""Control periods between the postures kept for the strip (0.1 s at 5 ms)."""


@dataclass(frozen=True)
class PathRunRecording:
    """What a path-following run recorded.

    Attributes:
        run: The plant after the run, the sensor table, the timing.
        controller_log: Rows of `CONTROLLER_COLUMNS`, one per control period.
        postures: Configurations every `POSTURE_EVERY` control periods.
    """

    run: ScenarioRun
    controller_log: NDArray[np.float64]
    postures: list[RecordedPosture]


def run_path_scenario(
    scenario: Scenario[PlanT],
    reference: PathTable,
    *,
    label: str = "run",
    show_progress: bool = True,
) -> PathRunRecording:
    """Run a scenario whose controller is a `PathFollower`; record its state and postures.

    Args:
        scenario: The scenario.
        reference: ``f(x)`` of the assisted joint, logged beside the state.
        label: Label of the progress bar.
        show_progress: Show a progress bar.

    Returns:
        The recording.
    """
    plant = scenario.build_plant()
    state = PathStateRecorder(reference)
    postures = PostureRecorder(plant, every(POSTURE_EVERY))
    run = run_scenario(
        scenario, (state, postures), plant=plant, label=label, show_progress=show_progress
    )
    return PathRunRecording(run, state.table(), postures.postures)
