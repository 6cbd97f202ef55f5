"""The spread over replicates: mean ± SD and a 95 % confidence interval per group.

A group is one combination of the factor axes (those not marked ``replicate``), one condition,
one joint and one phase; its samples are the replicates' values (seeds, subjects) of the points
whose verdict is ``ok``. The interval is Student's t interval of the mean,
``mean ± t_{0.975, n−1} · SD / √n``, with SD the sample standard deviation (``n − 1``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy import stats

CONFIDENCE = 0.95
"""The confidence level of the intervals."""


@dataclass(frozen=True)
class Spread:
    """One figure's spread over a group's replicates.

    Attributes:
        n: Replicates with a valid figure.
        mean: Their mean.
        sd: Their sample standard deviation (NaN for fewer than two).
        ci_low: Lower end of the 95 % interval of the mean (NaN for fewer than two).
        ci_high: Its upper end.
    """

    n: int
    mean: float
    sd: float
    ci_low: float
    ci_high: float


def spread(values: list[float]) -> Spread:
    """`Spread` of the finite ``values``."""
    samples = np.array([v for v in values if math.isfinite(v)], dtype=float)
    n = int(samples.size)
    if n == 0:
        return Spread(0, math.nan, math.nan, math.nan, math.nan)
    mean = float(samples.mean())
    if n < 2:
        return Spread(1, mean, math.nan, math.nan, math.nan)
    sd = float(samples.std(ddof=1))
    half = float(stats.t.ppf(0.5 + CONFIDENCE / 2.0, n - 1)) * sd / math.sqrt(n)
    return Spread(n, mean, sd, mean - half, mean + half)


def group_key(row: dict[str, Any], factors: list[str]) -> tuple[Any, ...]:
    """The factor levels of a row, in the axes' order."""
    return tuple(row[name] for name in factors)


def group_spreads(
    rows: list[dict[str, Any]], factors: list[str], figure: str
) -> list[dict[str, Any]]:
    """The spread of one figure per group (factors × condition × joint × phase).

    Args:
        rows: `campaign_rows`.
        factors: The factor axes.
        figure: The column (``mean_Nm``, ``truth_rms_error_pct``, ...).

    Returns:
        One mapping per group, in the rows' order: the factor levels, ``condition``, ``joint``,
        ``phase``, ``points`` (how many points the group has), ``ok`` (how many have verdict
        ``ok``), and the `Spread` fields of the figure.
    """
    groups: dict[tuple[Any, ...], dict[str, Any]] = {}
    for row in rows:
        if row["phase"] is None:
            continue
        key = (*group_key(row, factors), row["condition"], row["joint"], row["phase"])
        entry = groups.setdefault(
            key,
            {
                **{name: row[name] for name in factors},
                "condition": row["condition"],
                "joint": row["joint"],
                "phase": row["phase"],
                "points": 0,
                "ok": 0,
                "values": [],
            },
        )
        entry["points"] += 1
        if row["verdict"] == "ok":
            entry["ok"] += 1
            entry["values"].append(float(row[figure]))
    out = []
    for entry in groups.values():
        result = spread(entry.pop("values"))
        out.append({**entry, **result.__dict__})
    return out
