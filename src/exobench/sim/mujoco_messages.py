"""MuJoCo's warnings kept for exobench's messages, not printed nor logged to ``MUJOCO_LOG.TXT``.

By default MuJoCo prints every warning (an unstable simulation prints one per step) and appends
it to ``MUJOCO_LOG.TXT`` in the current folder. exobench counts warnings per run
(`MujocoPlant.warning_count`) and names the last one in the error that ends a diverged run, so
MuJoCo's own printing is routed here instead: the command line keeps to one line.
"""

from __future__ import annotations

from collections import deque

import mujoco

_RECENT: deque[str] = deque(maxlen=20)


def _keep(message: str) -> None:
    _RECENT.append(" ".join(str(message).split()))


def route_mujoco_warnings() -> None:
    """Send MuJoCo's warnings to `recent_warnings` (idempotent)."""
    if mujoco.get_mju_user_warning() is not _keep:
        mujoco.set_mju_user_warning(_keep)


def recent_warnings() -> list[str]:
    """The last warnings MuJoCo raised in this process, oldest first."""
    return list(_RECENT)


def last_warning() -> str | None:
    """The last warning MuJoCo raised in this process, if any."""
    return _RECENT[-1] if _RECENT else None
