"""The spread over replicates and the ranking, against values worked by hand."""

import math

import pytest

from exobench.campaign.columns import FIGURES
from exobench.campaign.point import CampaignPoint
from exobench.campaign.ranking import ranking
from exobench.campaign.results import point_rows
from exobench.campaign.run_campaign import steady_points_per_hour
from exobench.campaign.statistics import group_spreads, spread
from exobench.evaluation.config import EvaluationConfig


def test_spread_is_students_t_interval():
    # 1, 2, 3, 4: mean 2.5, SD sqrt(5/3); t(0.975, 3) = 3.182446 from the tables.
    result = spread([1.0, 2.0, 3.0, 4.0, math.nan])
    assert result.n == 4 and result.mean == pytest.approx(2.5)
    assert result.sd == pytest.approx(math.sqrt(5.0 / 3.0))
    half = 3.182446 * math.sqrt(5.0 / 3.0) / 2.0
    assert result.ci_low == pytest.approx(2.5 - half, abs=1e-5)
    assert result.ci_high == pytest.approx(2.5 + half, abs=1e-5)
    one = spread([7.0])
    assert one.n == 1 and one.mean == 7.0 and math.isnan(one.sd) and math.isnan(one.ci_low)
    assert spread([]).n == 0


def _row(point, device, seed, mean, error, verdict="ok", phase="motion"):
    figures = dict.fromkeys(FIGURES, 0.0)
    figures.update(mean_Nm=mean, peak_Nm=2 * mean, truth_rms_error_pct=error)
    return {
        "point_id": point,
        "device": device,
        "seed": seed,
        "condition": "lift",
        "joint": "waist",
        "phase": phase,
        "verdict": verdict,
        **figures,
    }


def test_groups_take_the_spread_over_the_replicates_only():
    rows = [
        _row("a1", "pneumatic", 1, -40.0, 1.0),
        _row("a2", "pneumatic", 2, -44.0, 2.0),
        _row("b1", "passive", 1, -10.0, 3.0),
        _row("b2", "passive", 2, -12.0, 5.0, verdict="step 1: robot fell"),
    ]
    groups = {g["device"]: g for g in group_spreads(rows, ["device"], "mean_Nm")}
    assert groups["pneumatic"]["n"] == 2 and groups["pneumatic"]["mean"] == pytest.approx(-42.0)
    # A point whose verdict is not ok counts as a point but gives no sample.
    assert groups["passive"]["points"] == 2 and groups["passive"]["ok"] == 1
    assert groups["passive"]["n"] == 1
    table = ranking(rows, ["device"])
    assert [entry["levels"]["device"] for entry in table] == ["pneumatic", "passive"]
    assert table[0]["rank"] == 1 and table[0]["ok"] == 2 and table[1]["ok"] == 1
    assert table[0]["error_pct"]["mean"] == pytest.approx(1.5)


def test_a_failed_point_is_one_row_with_its_reason():
    point = CampaignPoint(
        index=0, id="0" * 16, labels={"seed": "1"}, columns={"seed": 1}, config=EvaluationConfig()
    )
    (row,) = point_rows(point, None, "the worker running it died")
    assert row["status"] == "failed" and row["failure"] == "the worker running it died"
    assert row["seed"] == 1 and row["phase"] is None and math.isnan(row["mean_Nm"])


def test_the_steady_throughput_leaves_each_workers_first_point_out():
    # Two workers, points of 10 s after a 5 s start: ends at 15, 15, 25, 25, 35, 35 s.
    ends = [15.0, 15.0, 25.0, 25.0, 35.0, 35.0]
    assert steady_points_per_hour(ends, 2) == pytest.approx(3600.0 * 4 / 20.0)  # 2 per 10 s
    # One worker: 15, 25, 35: one point per 10 s.
    assert steady_points_per_hour([35.0, 15.0, 25.0], 1) == pytest.approx(360.0)
    assert steady_points_per_hour([15.0, 15.0], 2) is None
