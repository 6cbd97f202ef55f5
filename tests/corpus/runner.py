"""Run one corpus case in-process and judge what it did."""

from __future__ import annotations

import contextlib
import io
import os
import shutil
import signal
import traceback
from dataclasses import dataclass
from pathlib import Path

from exobench.cli import main
from tests.corpus.cases import Case
from tests.corpus.workspace import Workspace

CASE_TIME_LIMIT_S = 120
"""A case still running after this long was accepted and is doing real work: a failure."""


class CaseTookTooLong(BaseException):
    """Raised by the alarm: the command accepted the input and went to work."""


def _tree(folder: Path) -> dict[str, tuple[int, int]]:
    entries = {}
    for path in folder.rglob("*"):
        info = path.lstat()
        entries[str(path.relative_to(folder))] = (info.st_size, info.st_mtime_ns)
    return entries


@dataclass(frozen=True)
class Outcome:
    """What a case did.

    Attributes:
        exit_code: The command's exit code (None where it raised).
        stdout: Everything it printed on standard output.
        stderr: Everything it printed on standard error.
        crash: The traceback of an exception that escaped the command line, or "".
        written: Paths that appeared or changed.
        deleted: Paths that disappeared.
    """

    exit_code: int | None
    stdout: str
    stderr: str
    crash: str
    written: tuple[str, ...]
    deleted: tuple[str, ...]

    def problems(self, case: Case) -> list[str]:
        """What breaks the promise (one line, exit 2, nothing written or deleted, named)."""
        found = []
        lines = self.stderr.strip().splitlines()
        if case.expect != "error":
            if self.crash:
                found.append(f"traceback: {self.crash.strip().splitlines()[-1]}")
            elif self.exit_code != 0:
                found.append(f"exit code {self.exit_code}: {lines[-1:]}")
            others = [line for line in lines if not line.startswith("exobench: warning: ")]
            if others:
                found.append(f"stderr holds more than warnings: {others[:3]}")
            warned = [line for line in lines if line.startswith("exobench: warning: ")]
            if case.expect == "accepted":
                found += [f"stdout lacks {m!r}" for m in case.mentions if m not in self.stdout]
            if case.expect == "warning" and not any(
                all(m.lower() in line.lower() for m in case.mentions) for line in warned
            ):
                found.append(f"no warning mentions {case.mentions}: {warned[:3]}")
            return found
        if self.crash:
            found.append(f"traceback: {self.crash.strip().splitlines()[-1]}")
        elif self.exit_code != 2:
            found.append(f"exit code {self.exit_code} (accepted?)")
        if not self.crash and (len(lines) != 1 or not lines[0].startswith("exobench: error: ")):
            found.append(f"{len(lines)} lines on stderr: {lines[:3]}")
        if "Traceback" in self.stderr:
            found.append("a traceback on stderr")
        if self.written:
            found.append(f"wrote {list(self.written)[:3]}")
        if self.deleted:
            found.append(f"deleted {list(self.deleted)[:3]}")
        line = lines[-1] if lines else ""
        found += [f"does not mention {m!r}" for m in case.mentions if m.lower() not in line.lower()]
        return found


def run_case(case: Case, base: Path, root: Path) -> Outcome:
    """Copy the valid world under `root`, break it as the case says, run the command line.

    Args:
        case: The case.
        base: The valid world (`build_base`).
        root: An empty folder for this case.
    """
    workspace = Workspace(root)
    shutil.copytree(base, workspace.inputs, symlinks=True)
    (root / "cwd").mkdir()
    args = [str(a) for a in case.build(workspace)]
    before = _tree(root)
    stderr, stdout = io.StringIO(), io.StringIO()
    crash = ""
    exit_code: int | None = None
    previous_folder = Path.cwd()

    def alarm(signum: int, frame: object) -> None:
        raise CaseTookTooLong(f"still running after {CASE_TIME_LIMIT_S} s")

    previous_alarm = signal.signal(signal.SIGALRM, alarm)
    signal.alarm(CASE_TIME_LIMIT_S)
    try:
        os.chdir(root / "cwd")
        with contextlib.redirect_stderr(stderr), contextlib.redirect_stdout(stdout):
            try:
                exit_code = main(args)
            except SystemExit as stop:
                exit_code = stop.code if isinstance(stop.code, int) else 1
            except BaseException:
                crash = traceback.format_exc()
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous_alarm)
        os.chdir(previous_folder)
    after = _tree(root)
    written = tuple(sorted(p for p, v in after.items() if before.get(p) != v))
    deleted = tuple(sorted(p for p in before if p not in after))
    return Outcome(exit_code, stdout.getvalue(), stderr.getvalue(), crash, written, deleted)
