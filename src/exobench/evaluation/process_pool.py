"""Process pools for independent runs: workers that use one core each, stopped at once on demand.

`ProcessPoolExecutor.shutdown` waits for the tasks under way; on Ctrl-C or SIGTERM an evaluation's
workers would go on writing into a run directory that is being removed (`stop_workers`). And a
worker's OpenMP and BLAS libraries would each start a thread per core: two conditions on two
cores then ran 30 % slower side by side than one after the other (`spawn_pool`).
"""

from __future__ import annotations

import concurrent.futures
import multiprocessing
import os

THREAD_VARIABLES = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")
"""The variables the math libraries read their thread count from when they load."""


def _one_thread_each() -> None:
    """A worker's start: its math libraries keep to one thread (the pool has one per core)."""
    # Before the task's modules are unpickled and load them (pykdtree's libgomp reads the
    # variable then); the libraries already loaded are limited at run time.
    os.environ.update({name: "1" for name in THREAD_VARIABLES})
    from threadpoolctl import threadpool_limits

    threadpool_limits(limits=1)


def spawn_pool(workers: int) -> concurrent.futures.ProcessPoolExecutor:
    """A pool of ``workers`` spawned processes, each keeping its math libraries to one thread.

    Spawned, not forked: MuJoCo's and the BLAS threads' state is not copied.
    """
    context = multiprocessing.get_context("spawn")
    return concurrent.futures.ProcessPoolExecutor(
        workers, mp_context=context, initializer=_one_thread_each
    )


def stop_workers(pool: concurrent.futures.ProcessPoolExecutor) -> None:
    """Terminate a process pool's workers (Python 3.14's ``terminate_workers``, else by hand)."""
    terminate = getattr(pool, "terminate_workers", None)
    if terminate is not None:
        terminate()
        return
    for process in list(getattr(pool, "_processes", {}).values()):
        process.terminate()
