"""The ranking table: each group's whole-motion waist assist, its spread and its error."""

from __future__ import annotations

import math
from typing import Any

from exobench.campaign.figures import JOINT
from exobench.campaign.results import WHOLE_MOTION
from exobench.campaign.statistics import group_key, spread


def ranking(rows: list[dict[str, Any]], factors: list[str]) -> list[dict[str, Any]]:
    """Groups (factor levels × condition) ranked by the magnitude of their mean waist assist.

    The assist a device gives is what it is bought for, so the group whose mean whole-motion
    waist assist is largest in magnitude comes first; a group without any valid figure comes
    last. Each entry counts its points (``points``: all, failed ones included; ``ok``: those
    whose verdict is ``ok``) and gives the spread of the assist's mean and peak and of the
    extraction error over the replicates.
    """
    points: dict[tuple[Any, ...], set[str]] = {}
    for row in rows:
        points.setdefault(group_key(row, factors), set()).add(row["point_id"])
    groups: dict[tuple[Any, ...], dict[str, Any]] = {}
    for row in rows:
        if row["condition"] is None:
            continue
        key = (*group_key(row, factors), row["condition"])
        entry = groups.setdefault(
            key,
            {
                "levels": dict(zip(factors, group_key(row, factors), strict=True)),
                "condition": row["condition"],
                "points": len(points[group_key(row, factors)]),
                "ok_points": set(),
                "mean": [],
                "peak": [],
                "error": [],
            },
        )
        if row["verdict"] != "ok" or row["joint"] != JOINT or row["phase"] != WHOLE_MOTION:
            continue
        entry["ok_points"].add(row["point_id"])
        entry["mean"].append(float(row["mean_Nm"]))
        entry["peak"].append(float(row["peak_Nm"]))
        entry["error"].append(float(row["truth_rms_error_pct"]))
    table = []
    for entry in groups.values():
        table.append(
            {
                "levels": entry["levels"],
                "condition": entry["condition"],
                "points": entry["points"],
                "ok": len(entry["ok_points"]),
                "assist_mean_Nm": spread(entry["mean"]).__dict__,
                "assist_peak_Nm": spread(entry["peak"]).__dict__,
                "error_pct": spread(entry["error"]).__dict__,
            }
        )

    def order(entry: dict[str, Any]) -> tuple[float, float]:
        mean = entry["assist_mean_Nm"]["mean"]
        error = entry["error_pct"]["mean"]
        return (
            -abs(mean) if math.isfinite(mean) else math.inf,
            error if math.isfinite(error) else math.inf,
        )

    table.sort(key=order)
    for rank, entry in enumerate(table, start=1):
        entry["rank"] = rank
    return table
