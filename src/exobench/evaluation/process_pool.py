"""`stop_workers`: a process pool's workers stopped now, not waited for.

`ProcessPoolExecutor.shutdown` waits for the tasks under way; on Ctrl-C or SIGTERM an evaluation's
workers would go on writing into a run directory that is being removed.
"""

from __future__ import annotations

import concurrent.futures


def stop_workers(pool: concurrent.futures.ProcessPoolExecutor) -> None:
    """Terminate a process pool's workers (Python 3.14's ``terminate_workers``, else by hand)."""
    terminate = getattr(pool, "terminate_workers", None)
    if terminate is not None:
        terminate()
        return
    for process in list(getattr(pool, "_processes", {}).values()):
        process.terminate()
