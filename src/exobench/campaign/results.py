"""The campaign's table: one row per point × condition × joint × phase, with the axes' values.

``phase`` is ``motion`` for the whole lift–hold–lower window, then each phase found. A point that
failed has one row (``status`` ``failed``, its reason in ``failure``); a condition without
valid assist figures (a fall, a lift not completed) has one row with its verdict and no figures.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from exobench.campaign.campaign_folder import CampaignFolder
from exobench.campaign.columns import FIGURES
from exobench.campaign.point import CampaignPoint
from exobench.io.optional_module import import_optional

WHOLE_MOTION = "motion"
"""``phase`` of the rows over the whole lift–hold–lower window."""


def _number(value: Any) -> float:
    return float(value) if isinstance(value, int | float) else math.nan


def point_rows(
    point: CampaignPoint, summary: dict[str, Any] | None, failure: str | None
) -> list[dict[str, Any]]:
    """The rows of one point.

    Args:
        point: The point.
        summary: Its ``summary.json`` (None if it failed or has not run).
        failure: Why it failed, if it did.
    """
    head: dict[str, Any] = {"point_id": point.id, **point.columns}
    if summary is None:
        return [
            {
                **head,
                "status": "failed" if failure is not None else "missing",
                "failure": failure or "",
                "condition": None,
                "condition_load_kg": math.nan,
                "joint": None,
                "phase": None,
                "verdict": "",
                **dict.fromkeys(FIGURES, math.nan),
                "replay_difference_rms_deg": math.nan,
            }
        ]
    rows = []
    for name in summary["condition_names"]:
        condition = summary[name]
        common = {
            **head,
            "status": "done",
            "failure": "",
            "condition": name,
            "condition_load_kg": 2.0 * float(condition["load_kg_per_wrist"]),
            "verdict": condition["verdict"],
        }
        replay = _number(condition.get("replay_difference_rms_deg"))
        windows: dict[str, dict[str, Any]] = {}
        if condition.get("assist"):
            windows[WHOLE_MOTION] = condition["assist"]
            windows |= condition.get("per_phase") or {}
        if not windows:
            rows.append(
                {
                    **common,
                    "joint": None,
                    "phase": None,
                    **dict.fromkeys(FIGURES, math.nan),
                    "replay_difference_rms_deg": replay,
                }
            )
            continue
        for phase, joints in windows.items():
            for joint, figures in joints.items():
                rows.append(
                    {
                        **common,
                        "joint": joint,
                        "phase": phase,
                        **{key: _number(figures.get(key)) for key in FIGURES},
                        "replay_difference_rms_deg": replay,
                    }
                )
    return rows


def campaign_rows(folder: CampaignFolder, points: list[CampaignPoint]) -> list[dict[str, Any]]:
    """Every point's rows, in the campaign's order, from the folder's files."""
    rows = []
    for point in points:
        summary = None
        if folder.finished(point.id):
            path = folder.point_dir(point.id) / "summary.json"
            summary = json.loads(path.read_text(encoding="utf-8"))
        failure = folder.failure(point.id)
        rows.extend(point_rows(point, summary, failure["reason"] if failure else None))
    return rows


def require_pyarrow() -> Any:
    """The ``pyarrow`` module (``results.parquet``'s writer).

    Raises:
        OptionalDependencyError: If it is not installed.
    """
    return import_optional(
        "pyarrow",
        "the campaign's results.parquet needs pyarrow, which is not installed",
        "pip install 'exobench[ray]'",
    )


def write_results(rows: list[dict[str, Any]], parquet: Path, csv: Path) -> None:
    """Write the table as Parquet and as its CSV twin (each written beside, then renamed).

    Columns keep one type each: an axis whose levels are all whole numbers is an integer
    column, one whose levels are all numbers a float column, any other a string column.
    """
    require_pyarrow()
    import pyarrow
    import pyarrow.csv
    import pyarrow.parquet

    columns: dict[str, list[Any]] = {}
    for row in rows:
        for key in row:
            columns.setdefault(key, [])
    for key in columns:
        columns[key] = [row.get(key) for row in rows]
    arrays = {}
    for key, values in columns.items():
        present = [v for v in values if v is not None]
        numbers = [isinstance(v, int | float) and not isinstance(v, bool) for v in present]
        if present and all(numbers) and all(isinstance(v, int) for v in present):
            arrays[key] = pyarrow.array(values, pyarrow.int64())
        elif present and all(numbers):
            arrays[key] = pyarrow.array(
                [float(v) if v is not None else None for v in values], pyarrow.float64()
            )
        else:
            arrays[key] = pyarrow.array(
                [None if v is None else _text(v) for v in values], pyarrow.string()
            )
    table = pyarrow.table(arrays)
    parquet_tmp = parquet.with_name(f".{parquet.name}.tmp")
    pyarrow.parquet.write_table(table, str(parquet_tmp))
    parquet_tmp.replace(parquet)
    csv_tmp = csv.with_name(f".{csv.name}.tmp")
    pyarrow.csv.write_csv(table, str(csv_tmp))
    csv_tmp.replace(csv)


def _text(value: Any) -> str:
    return str(value).lower() if isinstance(value, bool) else str(value)
