"""`CampaignPoint`: one evaluation of a campaign, and the id its resolved config gives it."""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from typing import Any

from exobench.evaluation.config import EvaluationConfig

ID_LENGTH = 16
"""Hex digits of a point's id (64 bits of SHA-256: no two of a campaign's points collide)."""


def point_id(config: EvaluationConfig) -> str:
    """The id of an evaluation: a hash of its resolved config (every default filled in).

    The same settings give the same id wherever and whenever they are resolved, so a point that
    finished is recognised on a resumed run and two combinations that give the same evaluation
    run once. The exobench version is not part of it: a point's tables do not depend on when it
    was run, only on its config.
    """
    text = json.dumps(config.model_dump(mode="json"), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:ID_LENGTH]


@dataclass(frozen=True)
class CampaignPoint:
    """One point of a campaign.

    Attributes:
        index: Its place in the campaign's order.
        id: `point_id` of its config: its folder ``points/<id>/``.
        labels: Each axis's level, by label.
        columns: Each axis's value as ``results.parquet`` holds it.
        config: The evaluation it runs.
    """

    index: int
    id: str
    labels: dict[str, str]
    columns: dict[str, Any]
    config: EvaluationConfig

    @property
    def title(self) -> str:
        """``device=passive, load_kg=4`` (the levels by label)."""
        return ", ".join(f"{name}={label}" for name, label in self.labels.items())
