"""`--overwrite` never destroys what is not a run; SIGTERM cleans up like Ctrl-C (issue 14)."""

import os
import signal
import subprocess
import sys
import time

import pytest

from exobench.cli import main


def _one_error_line(capsys):
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("exobench: error: "), err
    return err[0]


def _tree(folder):
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*"))


def test_out_dot_overwrite_touches_nothing(tmp_path, monkeypatch, capsys):
    (tmp_path / "notes.txt").write_text("mine")
    monkeypatch.chdir(tmp_path)
    before = _tree(tmp_path)
    assert main(["sim", "stand", "--duration", "0.1", "--out", ".", "--overwrite"]) == 2
    assert "current folder or one above" in _one_error_line(capsys)
    assert _tree(tmp_path) == before
    assert not [p for p in tmp_path.parent.iterdir() if "partial-" in p.name]


def test_analyze_into_the_session_folder_keeps_the_recordings(tmp_path, capsys):
    session = tmp_path / "S"
    session.mkdir()
    (session / "session.yaml").write_text("subject: {}\n")
    (session / "trial_markers.trc").write_text("recording")
    before = _tree(tmp_path)
    args = ["human", "analyze", str(session / "session.yaml"), "--out", str(session)]
    assert main([*args, "--overwrite"]) == 2
    assert "holds the run's input" in _one_error_line(capsys)
    assert _tree(tmp_path) == before


def test_overwrite_of_a_folder_exobench_did_not_write_is_refused(tmp_path, capsys):
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "data.csv").write_text("1,2,3")
    assert main(["sim", "stand", "--duration", "0.1", "--out", str(mine), "--overwrite"]) == 2
    assert "not one" in _one_error_line(capsys)
    assert (mine / "data.csv").read_text() == "1,2,3"


def test_a_run_directory_exobench_wrote_is_replaced(tmp_path):
    out = tmp_path / "stand"
    args = ["sim", "stand", "--duration", "0.1", "--no-snapshot", "--out", str(out), "--quiet"]
    assert main(args) == 0
    assert main([*args, "--overwrite"]) == 0
    assert (out / "summary.json").is_file()


@pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")
def test_sigterm_leaves_no_partial_folder_and_no_parents(tmp_path):
    out = tmp_path / "new" / "stand"
    command = [sys.executable, "-m", "exobench.cli", "sim", "stand", "--duration", "600"]
    process = subprocess.Popen(
        [*command, "--no-snapshot", "--quiet", "--out", str(out)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and not list((tmp_path / "new").glob(".stand.partial-*")):
        time.sleep(0.2)
    assert list((tmp_path / "new").glob(".stand.partial-*")), "the run never started"
    time.sleep(1.0)
    os.kill(process.pid, signal.SIGTERM)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 143, err
    assert "terminated" in err and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.skipif(sys.platform == "win32", reason="POSIX pipes")
def test_a_reader_that_stops_reading_is_no_traceback():
    # `exobench config-schema evaluate | head -c 100`: the pipe closes under a large output.
    result = subprocess.run(
        f"{sys.executable} -m exobench.cli config-schema evaluate | head -c 100",
        shell=True,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert len(result.stdout) == 100
    assert "Traceback" not in result.stderr and "BrokenPipe" not in result.stderr


def _conditions_running(tmp_path, config_text: str) -> subprocess.Popen[str]:
    """An evaluation of two conditions in two processes, started and past its set-up."""
    config = tmp_path / "two.yaml"
    config.write_text(config_text)
    out = tmp_path / "new" / "eval"
    command = [sys.executable, "-m", "exobench.cli", "evaluate", str(config), "--workers", "2"]
    process = subprocess.Popen(
        [*command, "--quiet", "--out", str(out)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
    deadline = time.monotonic() + 120
    conditions = tmp_path / "new"
    while time.monotonic() < deadline and not list(conditions.glob(".eval.partial-*/conditions/*")):
        time.sleep(0.2)
    assert list(conditions.glob(".eval.partial-*/conditions/*")), "the conditions never started"
    time.sleep(2.0)
    return process


TWO_CONDITIONS = (
    "duration_s: 60\nrender: false\n"
    "conditions:\n  - {name: a, load_kg: 4}\n  - {name: b, load_kg: 6}\n"
)


@pytest.mark.slow
@pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")
@pytest.mark.parametrize("how", ["sigterm", "ctrl-c", "a-worker-killed"])
def test_parallel_conditions_stop_cleanly(tmp_path, how):
    # Issue 16's worker processes: stopped with the command, nothing left, none still running.
    run = tmp_path / "run"
    run.mkdir()
    process = _conditions_running(run, TWO_CONDITIONS)
    group = subprocess.run(["pgrep", "-g", str(process.pid)], capture_output=True, text=True)
    workers = [int(p) for p in group.stdout.split() if int(p) != process.pid]
    assert workers, "no worker processes"
    if how == "sigterm":
        os.kill(process.pid, signal.SIGTERM)
    elif how == "ctrl-c":
        os.killpg(process.pid, signal.SIGINT)
    else:
        os.kill(workers[-1], signal.SIGKILL)
    _, err = process.communicate(timeout=120)
    expected = {"sigterm": 143, "ctrl-c": 130, "a-worker-killed": 2}[how]
    assert process.returncode == expected, err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    assert sorted(run.iterdir()) == [run / "two.yaml"]
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline and any(_alive(p) for p in workers):
        time.sleep(0.2)
    assert not any(_alive(p) for p in workers)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    # A zombie (exited, not yet reaped by its dead parent's reaper) counts as gone.
    with open(f"/proc/{pid}/stat") as stat:
        return stat.read().split()[2] != "Z"
