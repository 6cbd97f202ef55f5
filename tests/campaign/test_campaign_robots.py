"""One campaign, one report: the same device on JVRC-1, Talos and G1 (each fitted to it)."""

from __future__ import annotations

import csv
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from tests.robot.test_bundled_robots import _needs_provider

pytest.importorskip("ray", reason="campaigns run on Ray: pip install 'exobench[ray]'")

EXAMPLE = Path(__file__).parents[2] / "examples" / "campaign_robots.yaml"


@pytest.mark.slow
def test_the_shipped_robot_campaign_compares_the_three_robots(tmp_path):
    _needs_provider("talos")
    config = yaml.safe_load(EXAMPLE.read_text())
    # The example as shipped, shorter: a 12 s lift with one replay, no point reports.
    config["base"].update(duration_s=12, replay_corrections=0)
    config["point_reports"] = False
    path = tmp_path / "campaign.yaml"
    path.write_text(yaml.safe_dump(config))
    out = tmp_path / "campaign"
    done = subprocess.run(
        [sys.executable, "-m", "exobench", "campaign", str(path), "--out", str(out), "--quiet"],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, done.stderr[-3000:]
    with (out / "results.csv").open(newline="") as table:
        rows = list(csv.DictReader(table))
    waist = {r["robot"]: r for r in rows if r["joint"] == "waist" and r["phase"] == "motion"}
    assert set(waist) == {"jvrc1", "talos", "g1"}
    for robot, row in waist.items():
        assert row["verdict"] == "ok", robot
        assert float(row["mean_Nm"]) < 0.0
        assert float(row["truth_rms_error_pct"]) <= 3.0
    # Each robot lifted its own load: the thesis's 4 kg scaled to its mass.
    loads = {r: float(row["condition_load_kg"]) for r, row in waist.items()}
    assert loads == {"jvrc1": 4.0, "talos": 5.8, "g1": 2.1}
    assert (out / "report.html").is_file()
