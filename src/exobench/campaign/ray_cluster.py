"""Ray, the engine a campaign runs on: found, started or joined, and its failures named.

Ray is an optional dependency (``pip install 'exobench[ray]'``). A campaign runs on a local
Ray instance with the machine's cores (or ``--workers``) by default, or on an existing cluster
given by ``--address`` or ``RAY_ADDRESS``.
"""

from __future__ import annotations

import logging
import os
from types import ModuleType
from typing import Any

from exobench.errors import ClusterError
from exobench.io.optional_module import import_optional


def require_ray() -> ModuleType:
    """The ``ray`` module.

    Raises:
        OptionalDependencyError: If Ray is not installed.
    """
    ray: ModuleType = import_optional(
        "ray", "campaigns run on Ray, which is not installed", "pip install 'exobench[ray]'"
    )
    return ray


def start_ray(address: str | None, workers: int | None) -> ModuleType:
    """Join the cluster at ``address`` (or ``RAY_ADDRESS``), or start a local Ray instance.

    Args:
        address: A Ray cluster's address (``host:port``, or ``auto``); None: ``RAY_ADDRESS``
            if set, else a new local instance.
        workers: CPUs of a local instance (None: the machine's cores); with a cluster, its own
            CPUs count and this must be None.

    Returns:
        The ``ray`` module, initialized.

    Raises:
        OptionalDependencyError: If Ray is not installed.
        ClusterError: If the cluster cannot be reached.
    """
    ray = require_ray()
    address = address or os.environ.get("RAY_ADDRESS") or None
    options: dict[str, Any] = {
        "include_dashboard": False,
        "log_to_driver": False,
        "logging_level": logging.WARNING,
    }
    try:
        if address is None:
            # "local": a new instance of our own, even where `ray start` left a cluster running
            # on this machine (Ray joins that one otherwise, and then refuses num_cpus).
            ray.init(address="local", num_cpus=workers or os.cpu_count() or 1, **options)
        else:
            ray.init(address=address, **options)
    except (ConnectionError, RuntimeError, ValueError) as error:
        first = str(error).strip().splitlines()[0] if str(error).strip() else type(error).__name__
        if address is None:
            raise ClusterError(
                f"cannot start a local Ray instance: {first}",
                hint="check that Ray runs on this machine (`ray start --head`), or give --address",
            ) from None
        raise ClusterError(
            f"cannot reach the Ray cluster at {address}: {first}",
            hint="check --address (or RAY_ADDRESS) and that `ray start --head` runs there",
        ) from None
    return ray


def cluster_cpus(ray: ModuleType) -> int:
    """The CPUs the cluster offers (one point runs per CPU)."""
    return int(ray.cluster_resources().get("CPU", 1))


def failure_reason(ray: ModuleType, error: BaseException) -> str:
    """A failed point's reason in one line, from the error ``ray.get`` raised."""
    exceptions = ray.exceptions
    if isinstance(error, exceptions.OutOfMemoryError):
        return "the worker ran out of memory (Ray's memory monitor stopped it)"
    if isinstance(error, exceptions.WorkerCrashedError | exceptions.NodeDiedError):
        return "the worker running it died (killed, or out of memory)"
    if isinstance(error, exceptions.RayTaskError):
        cause = error.cause
        one_line = getattr(cause, "one_line", None)
        if callable(one_line):
            return str(one_line())
        text = " ".join(str(cause).split())
        return f"{type(cause).__name__}: {text}" if text else type(cause).__name__
    text = " ".join(str(error).split())
    return f"{type(error).__name__}: {text}"[:500]
