"""`ConditionFacts`: what running one condition's steps 1 and 2 established, for the metrics."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any


@dataclass(frozen=True)
class StripOutcome:
    """The rendered strip of step 1's postures.

    Attributes:
        strip: The picture's file name, or None when it could not be rendered.
        strip_skipped: Why it was not rendered (None when it was).
    """

    strip: str | None
    strip_skipped: str | None


@dataclass(frozen=True)
class ConditionFacts:
    """Facts of one condition's runs.

    Attributes:
        step1_fall: How and when the robot fell in step 1 (None: it did not).
        step2_fall: The same for step 2.
        mujoco_warnings: MuJoCo warnings in both steps.
        wall_time_s: Wall time of both loops [s].
        simulated_s: Simulated time of both steps [s].
        lift_end_x: Path parameter at the end of the lift [-].
        hold_end_x: Path parameter at the end of the hold (None: no hold) [-].
        waist_joint: The assisted joint.
        controller: The tracker of step 1.
        load_kg_per_wrist: Mass at each wrist [kg].
        target_pressure_MPa: The device's regulated pressure (None: not pneumatic) [MPa].
        replay_max_error_deg: Largest gap between step 2's and step 1's measured angle of the
            assisted joint [°].
        replay_max_error_deg_by_joint: The same for every joint [°].
        replays: Replays run in step 2 (the first and its corrections).
        replay_kept: Which of them was kept for step 3 (the smallest largest angle gap).
        faults: The device faults injected (`exobench.devices.faults`), one line each.
        fault_starts_s: When each of them starts [s].
        safety_stop: When and why the safety monitor held step 1's tracker (None: it did not).
        rendered: The strip, when rendering was asked for (None: it was not).
        device_contacts: The device's forces on the robot as step 1's readings give them
            (`estimate_device_contacts`, its table left out; None: not asked for).
    """

    step1_fall: str | None
    step2_fall: str | None
    mujoco_warnings: int
    wall_time_s: float
    simulated_s: float
    lift_end_x: float
    hold_end_x: float | None
    waist_joint: str
    controller: str
    load_kg_per_wrist: float
    target_pressure_MPa: float | None
    replay_max_error_deg: float = 0.0
    replay_max_error_deg_by_joint: dict[str, float] = field(default_factory=dict)
    replays: int = 1
    replay_kept: int = 1
    faults: list[str] = field(default_factory=list)
    fault_starts_s: list[float] = field(default_factory=list)
    safety_stop: str | None = None
    rendered: StripOutcome | None = None
    device_contacts: dict[str, Any] | None = None

    def as_json(self) -> dict[str, Any]:
        """The facts as ``summary.json`` holds them (the strip's keys only when rendered)."""
        data = asdict(self)
        if data["device_contacts"] is None:
            del data["device_contacts"]  # not asked for: the summary as it was
        rendered = data.pop("rendered")
        if rendered is not None:
            data |= rendered
        return data
