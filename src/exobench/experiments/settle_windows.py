"""When a device is settled on and settled off: the windows over which a hold is judged."""

from __future__ import annotations

import numpy as np

from exobench.devices import DeviceConfig
from exobench.devices.config import IdealTorqueConfig
from exobench.devices.schedule import SwitchEvent, SwitchSchedule

SETTLE_WINDOW_S = 1.0
"""Length of the windows over which settled values are averaged [s]."""

SETTLE_TIME_S = 3.0
"""Time after a switching before its window may start [s]."""


def device_schedule(device: DeviceConfig | None) -> SwitchSchedule | None:
    """When the device acts: its valve schedule, or for an ideal source the span of its profile.

    An ideal source counts as switched on at the last zero point before its torque rises and
    off at the first zero point after that.
    """
    if device is None:
        return None
    if isinstance(device, IdealTorqueConfig):
        events = []
        on = False
        points = device.profile
        for point, following in zip(points, (*points[1:], None), strict=True):
            active = point.torque_Nm != 0.0 or (following is not None and following.torque_Nm != 0)
            if active != on:
                events.append(SwitchEvent(time_s=point.time_s, active=active))
                on = active
        return SwitchSchedule(events=tuple(events))
    return getattr(device, "schedule", None)


def settle_windows(
    schedule: SwitchSchedule | None, duration_s: float
) -> tuple[tuple[float, float] | None, tuple[float, float] | None]:
    """Windows over which the device is settled on, and settled off.

    On: the second before the first switch-off (or before the end). Off: the last second of the
    run if the device was switched off at least `SETTLE_TIME_S` before it, else the second before
    the first switch-on if that starts `SETTLE_TIME_S` after the start. Each window needs
    `SETTLE_TIME_S` after the last switching; None where no such window exists.

    Args:
        schedule: The device's schedule.
        duration_s: Length of the run [s].

    Returns:
        The (start, end) of the on window and of the off window [s].
    """
    if schedule is None or schedule.first(True) is None:
        return None, None
    t_on = schedule.first(True)
    assert t_on is not None
    t_off = next((e.time_s for e in schedule.events if not e.active and e.time_s > t_on), None)
    end_on = min(t_off if t_off is not None else duration_s, duration_s)
    on = (end_on - SETTLE_WINDOW_S, end_on) if end_on - t_on >= SETTLE_TIME_S else None
    off: tuple[float, float] | None = None
    if t_off is not None and duration_s - t_off >= SETTLE_TIME_S and not schedule.is_on(duration_s):
        off = (duration_s - SETTLE_WINDOW_S, duration_s)
    elif t_on >= SETTLE_WINDOW_S + SETTLE_TIME_S:
        # The run starts from the posture unloaded; give the robot time to settle first.
        off = (t_on - SETTLE_WINDOW_S, t_on)
    return on, off


def window_mean(times: np.ndarray, values: np.ndarray, window: tuple[float, float]) -> float:
    """Mean of ``values`` at the ``times`` inside ``[start, end)`` of ``window`` [s]."""
    mask = (times >= window[0]) & (times < window[1])
    return float(values[mask].mean())
