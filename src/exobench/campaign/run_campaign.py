"""`run_campaign`: every point not yet finished, as Ray tasks; then the table and the report.

Each point is a Ray task of one CPU (`evaluate_point`). A task that raises, or whose worker dies,
is retried once by Ray (``max_retries=1`` with ``retry_exceptions``); a point that fails twice is
recorded with its reason and the campaign goes on. The driver alone writes into the campaign's
folder, one point at a time as its task returns (`CampaignFolder.write_point`), so stopping the
driver at any moment loses at most the points under way; the same command resumes.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from contextlib import AbstractContextManager, nullcontext
from pathlib import Path
from typing import Any

from exobench.campaign.campaign_folder import POINT_FILE, CampaignFolder
from exobench.campaign.config import CampaignConfig, resolve_points
from exobench.campaign.point import CampaignPoint
from exobench.campaign.point_task import evaluate_point
from exobench.campaign.ray_cluster import cluster_cpus, failure_reason, require_ray, start_ray
from exobench.campaign.report import build_campaign_report
from exobench.campaign.results import campaign_rows, require_pyarrow, write_results
from exobench.io.run_directory import write_json

RETRIES = 1
"""How often a failed point is run again before it is recorded as failed."""


class PointProgress(AbstractContextManager["PointProgress"]):
    """A progress bar over the points (rich, on stderr), with the time left.

    Args:
        total: Points in the campaign.
        done: Points already finished when the run starts.
        enabled: Show it at all.
    """

    def __init__(self, total: int, done: int, enabled: bool) -> None:
        self._context: Any = nullcontext()
        self._progress: Any = None
        self._failed = 0
        if enabled:
            from rich.console import Console
            from rich.progress import (
                BarColumn,
                MofNCompleteColumn,
                Progress,
                TextColumn,
                TimeElapsedColumn,
                TimeRemainingColumn,
            )

            self._progress = Progress(
                TextColumn("campaign"),
                BarColumn(),
                MofNCompleteColumn(),
                TextColumn("points · {task.fields[failed]} failed ·"),
                TimeElapsedColumn(),
                TextColumn("elapsed ·"),
                TimeRemainingColumn(),
                TextColumn("left"),
                console=Console(stderr=True),
            )
            self._context = self._progress
            self._task = self._progress.add_task("campaign", total=total, failed=0)
            self._progress.update(self._task, completed=done)

    def __enter__(self) -> PointProgress:
        self._context.__enter__()
        return self

    def __exit__(self, *exc: object) -> None:
        self._context.__exit__(*exc)

    def advance(self, failed: bool) -> None:
        """One more point finished (or failed)."""
        if self._progress is None:
            return
        self._failed += int(failed)
        self._progress.update(self._task, advance=1, failed=self._failed)


def steady_points_per_hour(ends: list[float], workers: int) -> float | None:
    """Throughput with the workers warm: each worker's first point left out.

    A worker's first point also pays its start (Python, exobench, the compiled kernels, the
    robot model: a few seconds), which a campaign of hundreds of points pays once per worker.
    With ``w`` workers the ``w`` first points end together; the rate is that of the others,
    ``(n − w) / (t_n − t_w)``.

    Args:
        ends: When each point ended [s], any order.
        workers: The cluster's CPUs.

    Returns:
        Points per hour, or None with no more points than workers.
    """
    times = sorted(ends)
    if workers < 1 or len(times) <= workers or times[-1] <= times[workers - 1]:
        return None
    return 3600.0 * (len(times) - workers) / (times[-1] - times[workers - 1])


def _run_points(
    folder: CampaignFolder,
    todo: list[CampaignPoint],
    *,
    address: str | None,
    workers: int | None,
    run: int,
    progress: PointProgress,
    say: Callable[[str], None],
) -> tuple[int, list[float]]:
    """The points of ``todo`` on Ray, each written as its task returns.

    Returns:
        The cluster's CPUs, and when each point ended (written, or recorded as failed), from
        the first task's submission [s] (the cluster's start left out).
    """
    ray = start_ray(address, workers)
    try:
        cpus = cluster_cpus(ray)
        say(f"{len(todo)} points to run on {cpus} Ray CPUs")
        start = time.perf_counter()
        ends: list[float] = []
        task = ray.remote(num_cpus=1, max_retries=RETRIES, retry_exceptions=True)(evaluate_point)
        reports = folder.config.point_reports
        pending = {
            task.remote(point.config.model_dump(mode="json"), reports): point for point in todo
        }
        try:
            while pending:
                ready, _ = ray.wait(list(pending), num_returns=1)
                for ref in ready:
                    point = pending.pop(ref)
                    try:
                        result = ray.get(ref)
                    except ray.exceptions.RayError as error:
                        reason = failure_reason(ray, error)
                        folder.write_failure(point, reason, run)
                        say(f"{point.id} ({point.title}) failed twice: {reason}")
                        progress.advance(failed=True)
                        ends.append(time.perf_counter() - start)
                        continue
                    folder.write_point(point, result, run)
                    progress.advance(failed=False)
                    ends.append(time.perf_counter() - start)
        except BaseException:
            # Ctrl-C, SIGTERM or an error here: the tasks still queued or running are stopped
            # (on a cluster they would go on for nobody).
            for ref in pending:
                ray.cancel(ref, force=True)
            raise
    finally:
        ray.shutdown()
    return cpus, ends


def run_campaign(
    config: CampaignConfig,
    out: Path,
    *,
    source_folder: Path | None = None,
    address: str | None = None,
    workers: int | None = None,
    retry_failed: bool = False,
    overwrite: bool = False,
    show_progress: bool = True,
    say: Callable[[str], None] | None = None,
) -> dict[str, Any]:
    """Run (or resume) a campaign into ``out`` and write its table and report.

    Args:
        config: The campaign.
        out: Its folder (created, or resumed if it holds this campaign).
        source_folder: Where relative paths in the axes' values are taken from.
        address: A Ray cluster's address (None: ``RAY_ADDRESS``, else a local instance).
        workers: CPUs of a local Ray instance (None: the machine's cores).
        retry_failed: Run the points recorded as failed again (else they stay failed).
        overwrite: Replace a campaign folder that holds another campaign.
        show_progress: The progress bar over the points.
        say: Called with a line of text for what is worth a line (None: silent).

    Returns:
        ``campaign_summary.json``'s content.
    """
    tell = say or (lambda _: None)
    # Both before the folder is made: a missing extra leaves nothing behind.
    require_ray()
    require_pyarrow()
    points = resolve_points(config, source_folder)
    first: dict[str, CampaignPoint] = {}
    for point in points:
        first.setdefault(point.id, point)
    unique = list(first.values())
    folder = CampaignFolder(out, config)
    with folder.opened(overwrite):
        run = folder.next_run_number()
        finished = [p for p in unique if folder.finished(p.id)]
        failed = [p for p in unique if not folder.finished(p.id) and folder.failure(p.id)]
        todo = [
            p
            for p in unique
            if not folder.finished(p.id) and (retry_failed or not folder.failure(p.id))
        ]
        folder.log(
            {
                "event": "started",
                "run": run,
                "points": len(unique),
                "finished_before": len(finished),
                "failed_before": len(failed),
                "to_run": len(todo),
            }
        )
        if len(unique) < len(points):
            tell(
                f"{len(points) - len(unique)} combinations give an evaluation another one "
                "gives too: each runs once"
            )
        if finished:
            tell(f"resuming: {len(finished)} of {len(unique)} points finished already")
        start = time.perf_counter()
        cpus, ends = 0, list[float]()
        if todo:
            with PointProgress(len(unique), len(unique) - len(todo), show_progress) as progress:
                cpus, ends = _run_points(
                    folder,
                    todo,
                    address=address,
                    workers=workers,
                    run=run,
                    progress=progress,
                    say=tell,
                )
        wall = time.perf_counter() - start
        rows = campaign_rows(folder, points)
        write_results(rows, out / "results.parquet", out / "results.csv")
        summary = _summary(folder, config, points, rows, todo, wall, ends, cpus)
        write_json(out / "campaign_summary.json", summary)
        build_campaign_report(out, config, rows, summary)
        folder.log({"event": "done", "run": run, "wall_s": round(wall, 3)})
    return summary


def _summary(
    folder: CampaignFolder,
    config: CampaignConfig,
    points: list[CampaignPoint],
    rows: list[dict[str, Any]],
    todo: list[CampaignPoint],
    wall: float,
    ends: list[float],
    cpus: int,
) -> dict[str, Any]:
    # The counts come from the table's rows, which hold each point's status, failure and
    # verdicts already (`campaign_rows` read the folder once).
    titles = {point.id: point.title for point in reversed(points)}
    status: dict[str, str] = {}
    failure: dict[str, str] = {}
    all_ok: dict[str, bool] = {}
    for row in rows:
        point = row["point_id"]
        status[point] = row["status"]
        failure[point] = row["failure"]
        all_ok[point] = all_ok.get(point, True) and row["verdict"] == "ok"
    failures = [
        {"id": point, "title": titles[point], "reason": failure[point]}
        for point, state in status.items()
        if state == "failed"
    ]
    finished = [point for point, state in status.items() if state == "done"]
    ran = [p for p in todo if folder.finished(p.id)]
    points_wall = max(ends, default=0.0)
    facts = [json.loads((folder.point_dir(p.id) / POINT_FILE).read_text("utf-8")) for p in ran]
    peaks = [float(fact["peak_rss_MiB"]) for fact in facts]
    return {
        "name": config.name,
        "points": len(status),
        "combinations": len(points),
        "finished": len(finished),
        "failed": len(failures),
        "ok_points": sum(all_ok[point] for point in finished),
        "failures": failures,
        "this_run": {
            "points_run": len(ran),
            "wall_s": wall,
            "points_wall_s": points_wall,
            "busy_s": sum(float(fact["wall_s"]) for fact in facts),
            "ray_cpus": cpus,
            "points_per_hour": 3600.0 * len(ran) / points_wall if ran and points_wall else None,
            "steady_points_per_hour": steady_points_per_hour(ends, cpus),
            "peak_rss_MiB": max(peaks, default=None),
        },
        "axes": [axis.name for axis in config.axes],
        "replicate_axes": config.replicate_axes,
        "point_ids": [point.id for point in points],
    }
