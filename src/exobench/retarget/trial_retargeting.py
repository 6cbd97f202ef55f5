"""A recording put on the robot with what the person carried, and a session's trial, cached.

`retarget_recording` is what `exobench retarget` does: the load scaled to the robot
(`robot_load_kg`), the device's masses when the person wore it, then `retarget_markers`.
`RetargetedTrialConfig` is the ``motion:`` of a run or evaluation config that names a session
and a trial instead of a trajectory file: it is retargeted on first use and cached in exobench's
cache folder under a hash of everything the result depends on (the session file, the trial's
marker file, the retargeting config, the robot), so a second run reads the trajectory back.
"""

from __future__ import annotations

import hashlib
import json
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pydantic import Field

from exobench.errors import RetargetError
from exobench.human.session import load_session
from exobench.io.cache import cache_dir, write_cache_file
from exobench.io.config_file import StrictConfig
from exobench.io.run_directory import write_json
from exobench.motion.recorded_motion import RecordedMotionConfig
from exobench.retarget.outputs import retarget_summary
from exobench.retarget.recording import Recording, session_recording
from exobench.retarget.retargeting import RetargetConfig, RetargetResult, retarget_markers
from exobench.retarget.robot_loads import WornDeviceMass, robot_load_kg, with_load_and_device
from exobench.robot.model import RobotModel

CACHE_VERSION = 1
"""Bumped when the retargeting changes what it gives for the same inputs."""


@dataclass(frozen=True)
class RetargetedRecording:
    """A recording retargeted with its load and device.

    Attributes:
        result: The retargeting.
        robot: The robot with the load and the device as point masses.
        source: What was retargeted (``summary.json``'s ``source``).
    """

    result: RetargetResult
    robot: RobotModel
    source: dict[str, Any]


def retarget_recording(
    recording: Recording,
    robot: RobotModel,
    config: RetargetConfig,
    device: bool = False,
    input_name: str = "",
    progress: Callable[[str], None] | None = None,
) -> RetargetedRecording:
    """Put a recording on the robot carrying the person's load (scaled) and the device.

    Args:
        recording: The person's recording.
        robot: The bare robot.
        config: The retargeting.
        device: The robot wears the device even if the person did not.
        input_name: What the recording was read from (for the summary).
        progress: Called with a line of text at each stage.
    """
    load = robot_load_kg(recording.load_kg, recording.person_mass_kg, robot.total_mass_kg)
    worn = WornDeviceMass() if recording.device or device else None
    loaded = with_load_and_device(robot, load, worn)
    start = time.perf_counter()
    result = retarget_markers(recording.markers, loaded, config, progress)
    wall = time.perf_counter() - start
    source = {
        "input": input_name,
        "trial": recording.name,
        "person_load_kg": recording.load_kg,
        "robot_load_kg": load,
        "device": worn is not None,
        "frames_per_s": result.quality.frames / wall,
    }
    return RetargetedRecording(result, loaded, source)


class RetargetedTrialConfig(StrictConfig):
    """A session's trial as the motion of a run or an evaluation, retargeted on first use.

    Attributes:
        session: The session file (`exobench human synth` writes one).
        trial: The trial's name.
        retarget: How it is retargeted.
        hold_duration_s: Duration of the hold at the top [s] (`RecordedMotionConfig`).
        min_depth_m: How far the chest must go down for the trial to count as a lift [m].
        own_share: The person's own share along the trial, on the retargeted time
            (`RecordedMotionConfig`).
        max_pace: The tracker's fastest pace along it, in multiples of its own
            (`RecordedMotionConfig`).
    """

    session: Path
    trial: str
    retarget: RetargetConfig = RetargetConfig()
    hold_duration_s: float = Field(default=4.0, gt=0, le=60)
    min_depth_m: float = Field(default=0.1, gt=0)
    own_share: Path | None = None
    max_pace: float = Field(default=0.6, gt=0.0, le=10.0)

    def recorded(
        self, robot: RobotModel, progress: Callable[[str], None] | None = None
    ) -> RecordedMotionConfig:
        """The cached trajectory as a `RecordedMotionConfig` (retargeted if not cached yet).

        Raises:
            RetargetError: If the robot cannot follow the trial (the verdict is not ``ok``).
        """
        path = retargeted_trial(self.session, self.trial, robot, self.retarget, progress)
        return RecordedMotionConfig(
            trajectory=path,
            hold_duration_s=self.hold_duration_s,
            min_depth_m=self.min_depth_m,
            own_share=self.own_share,
            max_pace=self.max_pace,
        )


def _digest(session: Path, trial: str, robot: RobotModel, config: RetargetConfig) -> str:
    recording_files = [session]
    markers = _markers_file(session, trial)
    if markers is not None:
        recording_files.append(markers)
    hasher = hashlib.sha256()
    for file in recording_files:
        hasher.update(file.read_bytes())
    key = {
        "trial": trial,
        "config": config.model_dump(mode="json"),
        "marker_map": config.marker_map.read_text() if config.marker_map else None,
        "urdf": str(robot.urdf_path),
        "inertias": robot.inertial_parameters(),
        "masses": [(m.name, m.frame, m.mass_kg, m.offset_m) for m in robot.point_masses],
        "version": CACHE_VERSION,
    }
    hasher.update(json.dumps(key, sort_keys=True).encode())
    return hasher.hexdigest()[:20]


def _markers_file(session: Path, trial: str) -> Path | None:
    chosen = next((t for t in load_session(session).trials if t.name == trial), None)
    if chosen is None or chosen.markers is None:
        return None
    return session.parent / chosen.markers


def retargeted_trial(
    session: Path,
    trial: str,
    robot: RobotModel,
    config: RetargetConfig | None = None,
    progress: Callable[[str], None] | None = None,
) -> Path:
    """The trajectory file of a session's trial on the robot, from the cache when it is there.

    Beside it in the cache: the retargeting's ``summary.json`` (``<digest>.summary.json``).

    Raises:
        ConfigError: If the session has no such trial or it has no markers.
        RetargetError: If the robot cannot follow the trial (the verdict is not ``ok``).
    """
    config = config or RetargetConfig()
    session = Path(session)
    recording = session_recording(session, trial)
    digest = _digest(session, trial, robot, config)
    folder = cache_dir() / "retargeted"
    path = folder / f"{trial}-{digest}.csv"
    summary_path = path.with_suffix(".summary.json")
    if not (path.is_file() and summary_path.is_file()):
        say = progress or (lambda _: None)
        say(f"retargeting {session.name}'s trial {trial} (cached for later runs)")
        done = retarget_recording(recording, robot, config, input_name=str(session), progress=say)
        summary = retarget_summary(done.result, done.robot, done.source)
        # The summary first: a process that finds the trajectory finds both.
        write_cache_file(summary_path, lambda p: write_json(p, summary))
        write_cache_file(path, done.result.trajectory.save)
    verdict = json.loads(summary_path.read_text())["verdict"]
    if verdict != "ok":
        raise RetargetError(
            f"the robot cannot follow trial '{trial}' of {session}: {verdict}",
            hint="see `exobench retarget` on that trial for its figures",
        )
    return path
