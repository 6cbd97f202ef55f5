"""The evaluation report: one self-contained HTML file (figures inlined) from a run directory.

`build_report` reads only files of the run directory (``summary.json`` and each condition's
tables), so ``exobench report D`` rebuilds it at any time. Figures are PNGs under ``figures/``
and inlined as data URIs, so the page works offline; a small script marks on ``<body>`` how many
figures loaded, which the browser test reads.
"""

from __future__ import annotations

import base64
import json
from importlib import resources
from pathlib import Path
from typing import Any

import jinja2

from exobench.evaluation import figures
from exobench.evaluation.metrics import ConditionTables
from exobench.io.timeseries import read_timeseries_csv
from exobench.robot.model import RobotModel

TEMPLATE = "report.html.j2"


def _data_uri(path: Path) -> str:
    return "data:image/png;base64," + base64.b64encode(path.read_bytes()).decode("ascii")


def build_report(folder: Path, robot: RobotModel) -> Path:
    """Draw the figures and write ``report.html`` in a run directory.

    Args:
        folder: The run directory (``summary.json`` and ``conditions/<name>/``).
        robot: The robot model the evaluation used (for joint names and groups).

    Returns:
        The report's path.
    """
    summary: dict[str, Any] = json.loads((folder / "summary.json").read_text(encoding="utf-8"))
    figure_dir = folder / "figures"
    figure_dir.mkdir(exist_ok=True)
    images: dict[str, str] = {}
    tables = {
        name: ConditionTables.read(folder / "conditions" / name)
        for name in summary["condition_names"]
    }
    phases_any: dict[str, tuple[float, float]] = {}
    indices: dict[str, dict[str, Any]] = {}
    for name, table in tables.items():
        condition = summary[name]
        phases = {k: (v[0], v[1]) for k, v in condition.get("phases_s", {}).items()}
        phases_any = phases_any or phases
        title = f"{name} ({2 * condition['load_kg_per_wrist']:.0f} kg)"
        for key, draw in (
            (
                "torques",
                lambda p, t=table, ph=phases, ti=title: figures.torque_comparison(
                    p, robot, t, ph, ti
                ),
            ),
            ("all", lambda p, t=table, ti=title: figures.all_joints(p, robot, t, ti)),
            ("xtau", lambda p, t=table, ti=title: figures.interaction_plane(p, t, ti)),
        ):
            path = figure_dir / f"{key}_{name}.png"
            draw(path)
            images[f"{key}_{name}"] = _data_uri(path)
        state_file = folder / "conditions" / name / "device_state.csv"
        if state_file.is_file():
            state_columns, state = read_timeseries_csv(state_file)
            path = figure_dir / f"device_{name}.png"
            figures.device_state(
                path,
                state_columns,
                state,
                table.controller,
                condition.get("faults", []),
                condition.get("fault_starts_s", []),
                title,
            )
            images[f"device_{name}"] = _data_uri(path)
        strip = folder / "conditions" / name / "strip.png"
        if strip.is_file():
            images[f"strip_{name}"] = _data_uri(strip)
        if condition.get("indices"):
            indices[name] = condition["indices"]
    path = figure_dir / "assist_waist.png"
    figures.assist_by_condition(path, robot, tables, phases_any)
    images["assist_waist"] = _data_uri(path)
    if indices:
        path = figure_dir / "assist_vs_flexion.png"
        figures.assist_vs_flexion(path, indices)
        images["flexion"] = _data_uri(path)
    template = resources.files("exobench.evaluation").joinpath(TEMPLATE).read_text("utf-8")
    environment = jinja2.Environment(autoescape=True, undefined=jinja2.StrictUndefined)
    html = environment.from_string(template).render(s=summary, images=images)
    out = folder / "report.html"
    out.write_text(html, encoding="utf-8")
    return out
