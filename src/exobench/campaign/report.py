"""The campaign report: one self-contained HTML page (figures inlined) from the campaign's files.

Built from ``results.parquet``'s rows and the folder's failures only, so that it can be rebuilt
at any time. The same small script as the evaluation report's marks on ``<body>`` how many
figures the page has and how many loaded, which the browser test reads.
"""

from __future__ import annotations

import base64
import math
from importlib import resources
from pathlib import Path
from typing import Any

import jinja2

from exobench.campaign import figures
from exobench.campaign.config import CampaignConfig
from exobench.campaign.figures import JOINT, group_label, phases_present
from exobench.campaign.ranking import ranking
from exobench.campaign.results import WHOLE_MOTION
from exobench.campaign.statistics import group_spreads

TEMPLATE = "report.html.j2"


def _data_uri(path: Path) -> str:
    return "data:image/png;base64," + base64.b64encode(path.read_bytes()).decode("ascii")


def _fmt(value: Any, digits: int = 1) -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "–"
    return f"{value:.{digits}f}"


def build_campaign_report(
    folder: Path, config: CampaignConfig, rows: list[dict[str, Any]], summary: dict[str, Any]
) -> Path:
    """Draw the figures and write ``report.html`` in the campaign's folder.

    Args:
        folder: The campaign's folder.
        config: The campaign.
        rows: `campaign_rows`.
        summary: ``campaign_summary.json``'s content (counts, failures).

    Returns:
        The report's path.
    """
    factors = config.factor_axes
    conditions = {row["condition"] for row in rows if row["condition"] is not None}
    by_condition = len(conditions) > 1
    figure_dir = folder / "figures"
    figure_dir.mkdir(exist_ok=True)
    images: dict[str, str] = {}
    spreads = group_spreads(rows, factors, "mean_Nm")
    drawn = {
        "intervals": figures.assist_intervals(
            figure_dir / "intervals.png", spreads, factors, by_condition
        ),
        "boxes": figures.assist_boxes(figure_dir / "boxes.png", rows, factors, by_condition),
        "error": figures.extraction_error(
            figure_dir / "error.png", rows, [axis.name for axis in config.axes]
        ),
    }
    for name, present in drawn.items():
        if present:
            images[name] = _data_uri(figure_dir / f"{name}.png")
        else:
            # A resumed campaign's report has no figure left from an earlier one.
            (figure_dir / f"{name}.png").unlink(missing_ok=True)
    waist_spreads = [g for g in spreads if g["joint"] == JOINT]
    order = {phase: i for i, phase in enumerate(phases_present(rows))}
    waist_spreads.sort(key=lambda g: order.get(g["phase"], 99))
    for g in waist_spreads:
        g["label"] = group_label(
            tuple(g[f] for f in factors), factors, g["condition"] if by_condition else None
        )
    ranked = ranking(rows, factors)
    for entry in ranked:
        entry["label"] = group_label(
            tuple(entry["levels"].values()), factors, entry["condition"] if by_condition else None
        )
    by_point: dict[str, list[dict[str, Any]]] = {}
    for row in rows:
        by_point.setdefault(row["point_id"], []).append(row)
    points = []
    for point_id, own in by_point.items():
        whole = next((r for r in own if r["joint"] == JOINT and r["phase"] == WHOLE_MOTION), None)
        verdicts = sorted({r["verdict"] for r in own if r["verdict"]})
        points.append(
            {
                "id": point_id,
                "levels": [str(own[0][axis.name]) for axis in config.axes],
                "status": own[0]["status"],
                "verdict": "; ".join(verdicts) or own[0]["failure"],
                "mean": whole["mean_Nm"] if whole else None,
                "error": whole["truth_rms_error_pct"] if whole else None,
                "report": (folder / "points" / point_id / "report.html").is_file(),
            }
        )
    template = resources.files("exobench.campaign").joinpath(TEMPLATE).read_text("utf-8")
    environment = jinja2.Environment(autoescape=True, undefined=jinja2.StrictUndefined)
    environment.filters["f"] = _fmt
    html = environment.from_string(template).render(
        config=config,
        summary=summary,
        images=images,
        spreads=waist_spreads,
        ranked=ranked,
        points=points,
        replicates=config.replicate_axes,
    )
    out = folder / "report.html"
    temporary = folder / ".report.html.tmp"
    temporary.write_text(html, encoding="utf-8")
    temporary.replace(out)
    return out
