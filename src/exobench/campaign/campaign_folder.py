"""`CampaignFolder`: the campaign's folder on disk, which a stopped campaign resumes from.

    D/.exobench-campaign      marker: what --overwrite may replace
    D/campaign.yaml           the resolved campaign (a resumed run must be the same campaign)
    D/log.jsonl               one line per run of the command and per point finished or failed
    D/points/<id>/            each finished point: an ordinary evaluation run directory
    D/failures/<id>.json      each point that failed twice, and why
    D/results.parquet, .csv   the table; D/report.html, D/figures/ the report

A point's folder appears in one rename, after its files are all written (unpacked into a hidden
``points/.<id>.partial-*`` first), so a folder ``points/<id>/`` is a finished point whatever
moment the driver was killed at; the hidden leftovers of a killed run are removed when the
campaign resumes. One driver at a time holds the folder's lock.
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import os
import shutil
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path
from typing import IO, Any

import yaml

from exobench.campaign.config import CampaignConfig
from exobench.campaign.point import CampaignPoint
from exobench.campaign.point_archive import unpack_folder
from exobench.errors import RunDirectoryError
from exobench.io.run_directory import MARKER, check_new_run_directory, write_json

CAMPAIGN_MARKER = ".exobench-campaign"
"""The file every campaign folder holds."""

POINT_FILE = "campaign_point.json"
"""What a point's run directory holds beside the evaluation's files: its place in the campaign."""


def _campaign_text(config: CampaignConfig) -> str:
    return yaml.safe_dump(config.model_dump(mode="json"), sort_keys=False)


class CampaignFolder:
    """A campaign's folder, opened by one driver.

    Args:
        root: The folder.
        config: The campaign it holds (or will).
    """

    def __init__(self, root: Path, config: CampaignConfig) -> None:
        self.root = root
        self.config = config
        self._lock: IO[str] | None = None

    @property
    def points_dir(self) -> Path:
        """``D/points``."""
        return self.root / "points"

    @property
    def failures_dir(self) -> Path:
        """``D/failures``."""
        return self.root / "failures"

    def point_dir(self, point_id: str) -> Path:
        """A finished point's run directory."""
        return self.points_dir / point_id

    @contextlib.contextmanager
    def opened(self, overwrite: bool = False) -> Iterator[CampaignFolder]:
        """Create or resume the folder and hold its lock.

        Args:
            overwrite: Replace a campaign folder that holds another campaign (or this one).

        Raises:
            RunDirectoryError: If the folder exists and is not a campaign folder, holds another
                campaign (without ``overwrite``), or another driver runs it now.
        """
        text = _campaign_text(self.config)
        if self.root.exists() and overwrite:
            self._remove_for_overwrite()
        if self.root.exists():
            self._check_resumable(text)
        else:
            check_new_run_directory(self.root)
            self._create(text)
        self._take_lock()
        try:
            self._remove_leftovers()
            yield self
        finally:
            self._release_lock()

    def _remove_for_overwrite(self) -> None:
        if not (self.root / CAMPAIGN_MARKER).is_file():
            raise RunDirectoryError(
                f"--overwrite replaces only a campaign folder exobench wrote; {self.root} is "
                f"not one (no {CAMPAIGN_MARKER} file)",
                hint="choose another --out, or move that folder away yourself",
            )
        here = Path.cwd().resolve()
        resolved = self.root.resolve()
        if resolved == here or resolved in here.parents:
            raise RunDirectoryError(
                f"--overwrite would replace {self.root}, the current folder or one above it",
                hint="give --out a new folder below the current one",
            )
        self._take_lock()
        self._release_lock()
        shutil.rmtree(self.root)

    def _check_resumable(self, text: str) -> None:
        if not self.root.is_dir() or not (self.root / CAMPAIGN_MARKER).is_file():
            raise RunDirectoryError(
                f"output folder {self.root} exists and is not a campaign folder",
                hint="choose another --out",
            )
        stored = self.root / "campaign.yaml"
        if not stored.is_file() or stored.read_text(encoding="utf-8") != text:
            raise RunDirectoryError(
                f"{self.root} holds another campaign (its campaign.yaml differs from this "
                "config's)",
                hint="give the config it was started with to resume it, another --out for a "
                "new campaign, or --overwrite to replace it",
            )

    def _create(self, text: str) -> None:
        # Built beside, renamed into place: a folder with the marker always has its config.
        parent = self.root.resolve().parent
        parent.mkdir(parents=True, exist_ok=True)
        partial = Path(tempfile.mkdtemp(prefix=f".{self.root.name}.partial-", dir=parent))
        try:
            (partial / "campaign.yaml").write_text(text, encoding="utf-8")
            (partial / "points").mkdir()
            (partial / "failures").mkdir()
            (partial / CAMPAIGN_MARKER).write_text('{"exobench": "campaign"}\n', encoding="utf-8")
            partial.rename(self.root)
        except BaseException:
            shutil.rmtree(partial, ignore_errors=True)
            raise

    def _take_lock(self) -> None:
        handle = (self.root / ".lock").open("a", encoding="utf-8")
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            handle.close()
            raise RunDirectoryError(
                f"another exobench campaign is running in {self.root} now",
                hint="wait for it to finish, or stop it; it resumes where it stopped",
            ) from None
        self._lock = handle

    def _release_lock(self) -> None:
        if self._lock is not None:
            fcntl.flock(self._lock, fcntl.LOCK_UN)
            self._lock.close()
            self._lock = None

    def _remove_leftovers(self) -> None:
        # A killed driver leaves the hidden folder of the point it was unpacking, never a
        # visible one (the lock says no other driver is unpacking now).
        for leftover in self.points_dir.glob(".*.partial-*"):
            shutil.rmtree(leftover, ignore_errors=True)
        for leftover in self.failures_dir.glob(".*.tmp"):
            leftover.unlink(missing_ok=True)

    def finished(self, point_id: str) -> bool:
        """Whether the point's run directory is here (complete: it appears in one rename)."""
        folder = self.point_dir(point_id)
        return (folder / MARKER).is_file() and (folder / "summary.json").is_file()

    def failure(self, point_id: str) -> dict[str, Any] | None:
        """The failure recorded for a point, if any."""
        path = self.failures_dir / f"{point_id}.json"
        if not path.is_file():
            return None
        data: dict[str, Any] = json.loads(path.read_text(encoding="utf-8"))
        return data

    def write_point(self, point: CampaignPoint, result: dict[str, Any], run: int) -> None:
        """Unpack a point's run directory from its worker's result and move it into place.

        Args:
            point: The point.
            result: `evaluate_point`'s return.
            run: The number of this run of the command (in ``log.jsonl``).
        """
        partial = Path(tempfile.mkdtemp(prefix=f".{point.id}.partial-", dir=self.points_dir))
        try:
            unpack_folder(result["archive"], partial)
            facts = {
                "id": point.id,
                "index": point.index,
                "labels": point.labels,
                "run": run,
                "host": result["host"],
                "node": result["node"],
                "pid": result["pid"],
                "wall_s": result["wall_s"],
                "peak_rss_MiB": result["peak_rss_MiB"],
            }
            write_json(partial / POINT_FILE, facts)
            target = self.point_dir(point.id)
            if target.exists() and not self.finished(point.id):
                # Not this driver's doing (a folder only appears whole): one damaged by hand.
                shutil.rmtree(target)
            partial.rename(target)
        except BaseException:
            shutil.rmtree(partial, ignore_errors=True)
            raise
        self._discard_failure(point.id)
        self.log(
            {
                "event": "finished",
                "run": run,
                "point": point.id,
                "wall_s": round(result["wall_s"], 3),
                "peak_rss_MiB": round(result["peak_rss_MiB"], 1),
            }
        )

    def write_failure(self, point: CampaignPoint, reason: str, run: int) -> None:
        """Record that a point failed (after its retry), and why."""
        path = self.failures_dir / f"{point.id}.json"
        temporary = self.failures_dir / f".{point.id}.tmp"
        write_json(temporary, {"id": point.id, "labels": point.labels, "reason": reason})
        temporary.replace(path)
        self.log({"event": "failed", "run": run, "point": point.id, "reason": reason})

    def _discard_failure(self, point_id: str) -> None:
        (self.failures_dir / f"{point_id}.json").unlink(missing_ok=True)

    def log(self, event: dict[str, Any]) -> None:
        """Append one event to ``log.jsonl`` (written through to the disk)."""
        line = json.dumps({"time": time.strftime("%Y-%m-%dT%H:%M:%S%z"), **event})
        with (self.root / "log.jsonl").open("a", encoding="utf-8") as handle:
            handle.write(line + "\n")
            handle.flush()
            os.fsync(handle.fileno())

    def next_run_number(self) -> int:
        """1 for the first run of the command on this folder, then 2, ..."""
        path = self.root / "log.jsonl"
        if not path.is_file():
            return 1
        runs = [0]
        for line in path.read_text(encoding="utf-8").splitlines():
            try:
                event = json.loads(line)
            except json.JSONDecodeError:
                continue  # the last line of a driver killed while writing it
            if isinstance(event, dict) and event.get("event") == "started":
                runs.append(int(event.get("run", 0)))
        return max(runs) + 1
