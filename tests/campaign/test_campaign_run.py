"""Campaigns end to end on Ray: resumed after SIGKILL byte for byte, retries, failures, a
two-node cluster, and the report in a browser."""

import hashlib
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tests.browser import open_report

pytest.importorskip("ray", reason="campaigns run on Ray: pip install 'exobench[ray]'")

EXOBENCH = [sys.executable, "-m", "exobench"]


def _write_campaign(path: Path, seeds: int, extra_axis: str = "") -> Path:
    # The 4 kg lift of 9 s with one replay (no corrections) and no pictures: about 6 s a point.
    path.write_text(
        f"""
name: test campaign
point_reports: false
base:
  duration_s: 9
  render: false
  replay_corrections: 0
  conditions:
    - {{name: lift, load_kg: 4, target_pressure_MPa: 0.3}}
  sim:
    noise: {{joint_torque_Nm: 1.0}}
axes:
  - name: seed
    path: sim.noise.seed
    values: {list(range(1, seeds + 1))}
    replicate: true
{extra_axis}"""
    )
    return path


def _campaign(config: Path, out: Path, *args: str, check: bool = True):
    done = subprocess.run(
        [*EXOBENCH, "campaign", str(config), "--out", str(out), "--quiet", *args],
        capture_output=True,
        text=True,
        timeout=600,
    )
    if check:
        assert done.returncode == 0, done.stderr[-3000:]
    return done


def _events(out: Path, kind: str) -> list[dict]:
    events = []
    for line in (out / "log.jsonl").read_text().splitlines():
        try:
            event = json.loads(line)
        except json.JSONDecodeError:
            continue
        if event["event"] == kind:
            events.append(event)
    return events


def _tables(point: Path) -> dict[str, str]:
    return {
        path.relative_to(point).as_posix(): hashlib.sha1(path.read_bytes()).hexdigest()
        for path in sorted((point / "conditions").rglob("*"))
        if path.is_file()
    }


@pytest.fixture(scope="module")
def interrupted(tmp_path_factory):
    """The same campaign uninterrupted, and SIGKILLed after its first point then rerun."""
    root = tmp_path_factory.mktemp("campaign")
    config = _write_campaign(root / "campaign.yaml", seeds=4)
    whole, resumed = root / "whole", root / "resumed"
    _campaign(config, whole)
    driver = subprocess.Popen(
        [*EXOBENCH, "campaign", str(config), "--out", str(resumed), "--quiet"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline and driver.poll() is None:
        if (resumed / "log.jsonl").is_file() and _events(resumed, "finished"):
            break
        time.sleep(0.2)
    driver.send_signal(signal.SIGKILL)
    driver.wait()
    before = {
        p.name: (p / "campaign_point.json").stat().st_mtime_ns
        for p in (resumed / "points").iterdir()
        if not p.name.startswith(".")
    }
    assert 1 <= len(before) < 4, f"the kill came too late to test a resume: {sorted(before)}"
    rerun = _campaign(config, resumed)
    return whole, resumed, before, rerun


@pytest.mark.slow
def test_a_campaign_killed_half_way_resumes_to_the_same_bytes(interrupted):
    whole, resumed, before, _ = interrupted
    ids = sorted(p.name for p in (whole / "points").iterdir())
    assert len(ids) == 4
    assert sorted(p.name for p in (resumed / "points").iterdir()) == ids, "leftovers remain"
    for point in ids:
        tables = _tables(whole / "points" / point)
        assert len(tables) >= 6
        assert _tables(resumed / "points" / point) == tables, point
    # The points finished before the kill were neither rerun nor rewritten; none ran twice.
    for point, mtime in before.items():
        assert (resumed / "points" / point / "campaign_point.json").stat().st_mtime_ns == mtime
    finished = [event["point"] for event in _events(resumed, "finished")]
    assert sorted(finished) == ids
    runs = {event["point"]: event["run"] for event in _events(resumed, "finished")}
    assert {runs[p] for p in before} == {1} and {runs[p] for p in ids if p not in before} == {2}
    # The table does not depend on the interruption either.
    assert (resumed / "results.csv").read_bytes() == (whole / "results.csv").read_bytes()


@pytest.mark.slow
def test_the_results_table_has_a_row_per_point_condition_joint_and_phase(interrupted):
    import pyarrow.parquet

    whole = interrupted[0]
    table = pyarrow.parquet.read_table(whole / "results.parquet").to_pylist()
    summary = json.loads((whole / "campaign_summary.json").read_text())
    assert summary["finished"] == 4 and summary["failed"] == 0
    seeds = {row["seed"] for row in table}
    assert seeds == {1.0, 2.0, 3.0, 4.0}
    keys = {(row["point_id"], row["condition"], row["joint"], row["phase"]) for row in table}
    assert len(keys) == len(table)
    waist = [r for r in table if r["joint"] == "waist" and r["phase"] == "motion"]
    assert len(waist) == 4 and all(r["verdict"] == "ok" for r in waist)
    for row in waist:
        point = json.loads((whole / "points" / row["point_id"] / "summary.json").read_text())
        assert row["mean_Nm"] == point["lift"]["assist"]["waist"]["mean_Nm"]
        assert row["truth_rms_error_pct"] < 3.0
    # The seeds differ (noise drawn anew), so the spread is a real one.
    assert len({r["mean_Nm"] for r in waist}) == 4
    assert (whole / "results.csv").read_text().count("\n") == len(table) + 1


@pytest.mark.slow
def test_the_campaign_report_opens_in_a_browser(interrupted, tmp_path):
    report = interrupted[0] / "report.html"
    html = report.read_text()
    assert "Ranking" in html and "95 % CI" in html and "± " in html
    # The intervals, the boxes and the error by axis.
    assert open_report(report, tmp_path, screenshot="campaign_report.png") == 3


@pytest.mark.slow
def test_a_rerun_of_a_finished_campaign_runs_nothing(interrupted):
    whole = interrupted[0]
    again = _campaign(whole.parent / "campaign.yaml", whole)
    assert "4 of 4 points finished" in again.stdout
    assert _events(whole, "started")[-1]["to_run"] == 0


@pytest.mark.slow
def test_a_failing_point_is_retried_once_then_recorded_and_the_campaign_goes_on(tmp_path):
    broken = tmp_path / "broken.urdf"
    broken.write_text('<robot name="x"><link name=')
    robot_axis = f"""  - name: robot
    values:
      - {{label: jvrc1, set: {{robot.urdf: null}}}}
      - {{label: broken, set: {{robot.urdf: {broken}}}}}
"""
    config = _write_campaign(tmp_path / "campaign.yaml", seeds=1, extra_axis=robot_axis)
    out = tmp_path / "out"
    done = _campaign(config, out, check=False)
    assert done.returncode == 1, done.stderr[-3000:]
    (failure,) = list((out / "failures").glob("*.json"))
    reason = json.loads(failure.read_text())["reason"]
    assert "broken.urdf is not valid XML" in reason
    summary = json.loads((out / "campaign_summary.json").read_text())
    assert summary["finished"] == 1 and summary["failed"] == 1
    assert "failed" in (out / "report.html").read_text()
    # Recorded failures stay failed on a resume, unless asked to run again.
    again = _campaign(config, out, check=False)
    assert again.returncode == 1 and _events(out, "started")[-1]["to_run"] == 0
    _campaign(config, out, "--retry-failed", check=False)
    assert _events(out, "started")[-1]["to_run"] == 1
    assert len(_events(out, "failed")) == 2


@pytest.mark.slow
def test_a_worker_killed_mid_point_is_retried(tmp_path):
    config = _write_campaign(tmp_path / "campaign.yaml", seeds=2)
    out = tmp_path / "out"
    driver = subprocess.Popen(
        [*EXOBENCH, "campaign", str(config), "--out", str(out), "--quiet"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    killed = None
    deadline = time.monotonic() + 300
    while killed is None and time.monotonic() < deadline and driver.poll() is None:
        # A worker's process title names the task it runs ("ray::IDLE" between tasks).
        busy = subprocess.run(
            ["pgrep", "-f", "ray::evaluate_point"], capture_output=True, text=True
        ).stdout.split()
        if busy:
            time.sleep(1.0)  # into the evaluation, not its start
            os.kill(int(busy[0]), signal.SIGKILL)
            killed = int(busy[0])
        time.sleep(0.2)
    _, stderr = driver.communicate(timeout=600)
    assert killed is not None, "no worker was seen running a point"
    assert driver.returncode == 0, stderr[-3000:]
    assert len(_events(out, "finished")) == 2 and not _events(out, "failed")
    pids = {
        json.loads((p / "campaign_point.json").read_text())["pid"]
        for p in (out / "points").iterdir()
    }
    assert killed not in pids


@pytest.mark.slow
def test_a_campaign_runs_on_a_two_node_cluster_through_address(tmp_path):
    ray = str(Path(sys.executable).parent / "ray")
    if not Path(ray).is_file():
        ray = shutil.which("ray") or pytest.skip("no `ray` command beside this Python")
    port = "6391"
    env = {k: v for k, v in os.environ.items() if k != "RAY_ADDRESS"}
    common = ["--num-cpus=1", "--disable-usage-stats"]
    try:
        subprocess.run(
            [ray, "start", "--head", f"--port={port}", "--include-dashboard=false", *common],
            check=True,
            capture_output=True,
            env=env,
            timeout=180,
        )
        subprocess.run(
            [ray, "start", f"--address=127.0.0.1:{port}", *common],
            check=True,
            capture_output=True,
            env=env,
            timeout=180,
        )
        config = _write_campaign(tmp_path / "campaign.yaml", seeds=2)
        out = tmp_path / "out"
        _campaign(config, out, "--address", f"127.0.0.1:{port}")
    finally:
        # Both nodes of this test (and any Ray process of this machine: CI runs nothing else).
        subprocess.run([ray, "stop", "--force"], capture_output=True, env=env, timeout=180)
    summary = json.loads((out / "campaign_summary.json").read_text())
    assert summary["finished"] == 2 and summary["this_run"]["ray_cpus"] == 2
    nodes = {
        json.loads((p / "campaign_point.json").read_text())["node"]
        for p in (out / "points").iterdir()
    }
    assert len(nodes) == 2, "both points ran on one node"
