"""The evaluation's process pool: each worker keeps its math libraries to one thread."""

from __future__ import annotations

import os

from exobench.evaluation.process_pool import THREAD_VARIABLES, spawn_pool


def _thread_counts() -> tuple[dict[str, str | None], list[tuple[str, int]]]:
    # pykdtree brings OpenMP (libgomp), numpy its BLAS: both loaded here, after the start.
    import numpy  # noqa: F401
    import pykdtree.kdtree  # noqa: F401
    from threadpoolctl import threadpool_info

    variables = {name: os.environ.get(name) for name in THREAD_VARIABLES}
    return variables, [(lib["user_api"], lib["num_threads"]) for lib in threadpool_info()]


def test_a_worker_runs_its_openmp_and_blas_on_one_thread():
    with spawn_pool(1) as pool:
        variables, libraries = pool.submit(_thread_counts).result(timeout=120)
    assert variables == {name: "1" for name in THREAD_VARIABLES}
    assert {api for api, _ in libraries} >= {"openmp", "blas"}
    assert all(threads == 1 for _, threads in libraries), libraries
