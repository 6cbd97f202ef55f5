"""`run_person_to_robot`: the whole chain in one run, from a person's lift to the device's assist.

1. The person: a session (the synthetic subject of `exobench human synth` unless one is given).
2. The human analysis (METHOD.md Chapter 2): lumbar moment, EMG-based own torque, the device's
   share, for every trial.
3. The trial retargeted to the robot carrying the load (scaled) and the device (Chapter 4.1).
4. The person's own share of the lumbar moment along the trial, put on the robot's time
   (`write_own_share`): the robot's waist gives what the person gave, the device the rest.
5. The evaluation on the robot wearing the simulated device (Chapter 6), the retargeted trial
   as the motion.
6. One figure and one summary with the person's figures and the robot's on the person's time
   (`person_to_robot_report`).
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

from pydantic import Field

from exobench.evaluation.config import ConditionConfig, EvaluationConfig
from exobench.evaluation.evaluate import run_evaluation
from exobench.evaluation.person_to_robot_report import person_to_robot_report
from exobench.human.analysis import analyze_session
from exobench.human.outputs import write_analysis
from exobench.human.session import load_session
from exobench.human.synthetic import write_synthetic_session
from exobench.io.config_file import StrictConfig
from exobench.io.run_directory import run_directory, write_json, write_resolved_config
from exobench.motion.recorded_motion import RecordedMotionConfig
from exobench.retarget.outputs import write_retarget
from exobench.retarget.own_share import write_own_share
from exobench.retarget.recording import find_marker_trial, session_recording
from exobench.retarget.retargeting import RetargetConfig
from exobench.retarget.trial_retargeting import retarget_recording
from exobench.robot.robot_config import RobotConfig


class PersonToRobotConfig(StrictConfig):
    """The chain's choices.

    Attributes:
        trial: The trial put on the robot (one with the device).
        target_pressure_MPa: The pneumatic device's pressure on the robot [MPa].
        duration_s: Length of each evaluation step [s].
        retarget: How the trial is retargeted.
        robot: The robot it is put on.
    """

    trial: str = "stoop_5kg_device"
    target_pressure_MPa: float = Field(default=0.5, ge=0.0, le=1.0)
    duration_s: float = Field(default=28.0, gt=0.0, le=600.0)
    retarget: RetargetConfig = RetargetConfig()
    robot: RobotConfig = RobotConfig()


def run_person_to_robot(
    out: Path,
    session: Path | None = None,
    config: PersonToRobotConfig | None = None,
    *,
    overwrite: bool = False,
    progress: Callable[[str], None] | None = None,
) -> dict[str, Any]:
    """Run the chain into the run directory ``out`` (nothing is left there if it fails).

    Args:
        out: The run directory to create: ``person/`` (the synthetic session, when none is
            given), ``human/``, ``retarget/``, ``robot/`` (an evaluation run directory),
            ``robot_own_share.csv``, ``person_and_robot.png`` and ``summary.json``.
        session: A session file (None: the synthetic subject's, written to ``out/person``).
        config: The chain's choices.
        overwrite: Replace ``out`` if it exists.
        progress: Called with a line of text at each stage.

    Returns:
        The summary (also ``summary.json``).
    """
    config = config or PersonToRobotConfig()
    say = progress or (lambda _: None)
    with run_directory(out, overwrite) as folder:
        if session is None:
            say("the person: the synthetic subject")
            (folder / "person").mkdir()
            session = write_synthetic_session(folder / "person", progress=say)
        session = Path(session)
        # The trial is looked up before minutes of analysis, not after.
        find_marker_trial(load_session(session), session, config.trial)
        say("the human analysis")
        analysis = analyze_session(load_session(session), session.parent, say)
        (folder / "human").mkdir()
        human = write_analysis(folder / "human", analysis)
        say(f"retargeting trial {config.trial}")
        recording = session_recording(session, config.trial)
        done = retarget_recording(
            recording,
            config.robot.load(False, 0.0),
            config.retarget,
            input_name=str(session),
            progress=say,
        )
        (folder / "retarget").mkdir()
        retargeted = write_retarget(folder / "retarget", done.result, done.robot, done.source)
        share_file = folder / "robot_own_share.csv"
        write_own_share(
            share_file, folder / "human" / "trials" / f"{config.trial}.csv", done.result.time_scale
        )
        say("the evaluation on the robot")
        evaluation = EvaluationConfig(
            conditions=(
                ConditionConfig(
                    name=config.trial.replace(".", "_"),
                    load_kg=done.source["robot_load_kg"],
                    target_pressure_MPa=config.target_pressure_MPa,
                ),
            ),
            motion=RecordedMotionConfig(
                trajectory=folder / "retarget" / "trajectory.csv", own_share=share_file
            ),
            duration_s=config.duration_s,
            robot=config.robot,
        )
        run_evaluation(evaluation, folder / "robot", show_progress=progress is not None)
        # The evaluation ran on the partial folder's files; its config names them where they
        # will be, so that `exobench evaluate robot/config.yaml` runs it again.
        final = out.resolve()
        motion = RecordedMotionConfig(
            trajectory=final / "retarget" / "trajectory.csv", own_share=final / share_file.name
        )
        write_resolved_config(
            folder / "robot" / "config.yaml", evaluation.model_copy(update={"motion": motion})
        )
        robot = json.loads((folder / "robot" / "summary.json").read_text())
        summary = person_to_robot_report(
            folder, config.trial, human, retargeted, robot, config.robot.load(False, 0.0)
        )
        write_json(folder / "summary.json", summary)
    return summary
