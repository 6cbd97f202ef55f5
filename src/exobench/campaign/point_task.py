"""`evaluate_point`: what a Ray worker runs for one point of a campaign."""

from __future__ import annotations

import os
import resource
import socket
import tempfile
import time
from pathlib import Path
from typing import Any

from exobench.campaign.point_archive import pack_folder
from exobench.evaluation.config import EvaluationConfig
from exobench.evaluation.evaluate import run_evaluation


def evaluate_point(config_data: dict[str, Any], point_reports: bool) -> dict[str, Any]:
    """Run one point's evaluation in a scratch folder and return its run directory as bytes.

    Args:
        config_data: The point's resolved evaluation config (``model_dump(mode="json")``).
        point_reports: Whether to build the point's HTML report.

    Returns:
        ``archive`` (`pack_folder` of the run directory) and facts of the run: ``wall_s``,
        ``host``, ``node`` (the Ray node's id), ``pid`` and ``peak_rss_MiB``, the worker
        process's peak resident memory so far [MiB].
    """
    config = EvaluationConfig.model_validate(config_data)
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="exobench-point-") as scratch:
        folder = Path(scratch) / "point"
        # One point per worker, one core each: its conditions run one after the other.
        run_evaluation(config, folder, show_progress=False, workers=1, report=point_reports)
        archive = pack_folder(folder)
    import ray

    # ru_maxrss is in KiB on Linux.
    peak_kib = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return {
        "archive": archive,
        "wall_s": time.perf_counter() - start,
        "host": socket.gethostname(),
        "node": ray.get_runtime_context().get_node_id(),
        "pid": os.getpid(),
        "peak_rss_MiB": peak_kib / 1024.0,
    }
