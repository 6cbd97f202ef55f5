"""Figures every run reports: whether it fell, how the loop went, which picture was rendered."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from exobench.experiments.scenario import ScenarioRun
from exobench.sim.snapshot import SnapshotResult


@dataclass(frozen=True)
class FallFigures:
    """Whether and when the robot fell (from the ground truth).

    Attributes:
        fell: True if the base dropped or tilted past the thresholds.
        fall_time_s: When it first did [s] (None if it did not).
        fall_reason: What was exceeded.
    """

    fell: bool
    fall_time_s: float | None
    fall_reason: str

    @classmethod
    def of(cls, run: ScenarioRun) -> FallFigures:
        """The fall verdict of a run."""
        verdict = run.fall()
        return cls(verdict.fell, verdict.time_s, verdict.reason)

    def as_json(self) -> dict[str, Any]:
        """As ``summary.json`` holds it."""
        return {"fell": self.fell, "fall_time_s": self.fall_time_s, "fall_reason": self.fall_reason}


@dataclass(frozen=True)
class LoopFigures:
    """How the run went in the simulator and the loop.

    Attributes:
        mujoco_warnings: MuJoCo warnings (instabilities, contact overflow, ...).
        wall_time_s: Wall time of the loop [s].
        realtime_factor: Simulated over wall time [-].
    """

    mujoco_warnings: int
    wall_time_s: float
    realtime_factor: float

    @classmethod
    def of(cls, run: ScenarioRun, duration_s: float) -> LoopFigures:
        """The loop figures of a run of ``duration_s`` simulated seconds."""
        wall = run.timing.wall_s
        return cls(run.plant.warning_count(), wall, duration_s / wall)

    def as_json(self) -> dict[str, Any]:
        """As ``summary.json`` holds it."""
        return {
            "mujoco_warnings": self.mujoco_warnings,
            "wall_time_s": self.wall_time_s,
            "realtime_factor": self.realtime_factor,
        }


@dataclass(frozen=True)
class SnapshotFigures:
    """Which picture was rendered, by which backend, or why none was.

    Attributes:
        snapshot: The picture's file name (None: not rendered).
        snapshot_backend: The GL backend that rendered it.
        snapshot_skipped: Why it was not rendered (None when it was).
    """

    snapshot: str | None
    snapshot_backend: str | None
    snapshot_skipped: str | None

    @classmethod
    def of(cls, shot: SnapshotResult) -> SnapshotFigures:
        """The record of a render attempt."""
        name = shot.path.name if shot.path else None
        return cls(name, shot.backend, shot.reason if shot.path is None else None)

    def as_json(self) -> dict[str, Any]:
        """As ``summary.json`` holds it (the reason only when skipped)."""
        data: dict[str, Any] = {
            "snapshot": self.snapshot,
            "snapshot_backend": self.snapshot_backend,
        }
        if self.snapshot is None:
            data["snapshot_skipped"] = self.snapshot_skipped
        return data
