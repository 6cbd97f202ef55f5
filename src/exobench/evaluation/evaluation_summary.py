"""`EvaluationSummary`: the figures of an evaluation (``summary.json`` of ``exobench evaluate``)."""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

from exobench.evaluation.condition_facts import ConditionFacts
from exobench.evaluation.indices import LumbarIndices
from exobench.evaluation.metrics import ConditionMetrics


@dataclass(frozen=True)
class ConditionResult:
    """Everything found for one condition.

    Attributes:
        facts: What running steps 1 and 2 established.
        metrics: Step 3's figures.
        indices: The standard-style indices (None unless the verdict is ``ok``).
    """

    facts: ConditionFacts
    metrics: ConditionMetrics
    indices: LumbarIndices | None

    @property
    def verdict(self) -> str:
        """``ok`` or why the assist figures are left out."""
        return self.metrics.verdict

    def as_json(self) -> dict[str, Any]:
        """As ``summary.json`` holds it under the condition's name."""
        indices = self.indices.as_json() if self.indices is not None else None
        return {**self.facts.as_json(), **self.metrics.as_json(), "indices": indices}


@dataclass(frozen=True)
class EvaluationSummary:
    """The figures of an evaluation.

    Attributes:
        exobench_version: The version that produced them.
        robot: The robot's name.
        device: The device's type.
        controller: The tracker of step 1.
        indices_label: What the indices approximate.
        moment_arm_m: The moment arm of the compression estimate [m].
        conditions: Each condition's result, in the config's order.
        wall_time_s: Wall time of the whole evaluation [s].
        simulated_s: Simulated time of all steps [s].
        realtime_factor: Simulated over wall time [-].
    """

    exobench_version: str
    robot: str
    device: str
    controller: str
    indices_label: str
    moment_arm_m: float
    conditions: dict[str, ConditionResult]
    wall_time_s: float = 0.0
    simulated_s: float = 0.0
    realtime_factor: float = 0.0

    @property
    def condition_names(self) -> list[str]:
        """The conditions' names, in order."""
        return list(self.conditions)

    @property
    def verdict(self) -> str:
        """``ok`` when every condition is, else the verdicts of those that are not."""
        failed = [f"{n}: {c.verdict}" for n, c in self.conditions.items() if c.verdict != "ok"]
        return "ok" if not failed else "; ".join(failed)

    def timed(self, wall_time_s: float) -> EvaluationSummary:
        """The same figures with the wall time (and the real-time factor) of the whole run."""
        simulated = sum(c.facts.simulated_s for c in self.conditions.values())
        return replace(
            self,
            wall_time_s=wall_time_s,
            simulated_s=simulated,
            realtime_factor=simulated / wall_time_s,
        )

    def as_json(self) -> dict[str, Any]:
        """As ``summary.json`` holds it (each condition under its name)."""
        data: dict[str, Any] = {
            "exobench_version": self.exobench_version,
            "robot": self.robot,
            "device": self.device,
            "controller": self.controller,
            "indices_label": self.indices_label,
            "moment_arm_m": self.moment_arm_m,
            "condition_names": self.condition_names,
        }
        data |= {name: result.as_json() for name, result in self.conditions.items()}
        data["verdict"] = self.verdict
        data["wall_time_s"] = self.wall_time_s
        data["simulated_s"] = self.simulated_s
        data["realtime_factor"] = self.realtime_factor
        return data
