"""The switch schedule of a device's valve or source: when the operator turns it on and off.

The schedule belongs to the scenario; no controller can read it (the thesis's controllers did not
know when the operator pushed the switch).
"""

from __future__ import annotations

import itertools
import math

from pydantic import Field, model_validator

from exobench.errors import ConfigError
from exobench.io.config_file import StrictConfig


class SwitchEvent(StrictConfig):
    """One switching of the device.

    Attributes:
        time_s: When it happens [s].
        active: Whether the device is switched on (true) or off (false). (Not ``on``: YAML
            reads an unquoted ``on`` key as a boolean.)
    """

    time_s: float = Field(ge=0)
    active: bool


class SwitchSchedule(StrictConfig):
    """Switch events in strictly increasing time; the device starts off.

    Attributes:
        events: The events.
    """

    events: tuple[SwitchEvent, ...] = ()

    @model_validator(mode="after")
    def _in_order(self) -> SwitchSchedule:
        times = [e.time_s for e in self.events]
        if any(b <= a for a, b in itertools.pairwise(times)):
            raise ValueError(f"switch events must be in strictly increasing time, got {times}")
        return self

    def is_on(self, time_s: float) -> bool:
        """Whether the device is switched on at ``time_s``."""
        state = False
        for event in self.events:
            if event.time_s > time_s:
                break
            state = event.active
        return state

    def first(self, active: bool) -> float | None:
        """Time of the first event that switches to ``active`` (None if there is none)."""
        return next((e.time_s for e in self.events if e.active == active), None)


def parse_schedule(text: str) -> SwitchSchedule:
    """Parse the command-line form ``on=2,off=8,on=12`` (times in seconds).

    Args:
        text: Comma-separated ``on=T`` / ``off=T`` items.

    Returns:
        The schedule.

    Raises:
        ConfigError: If an item is malformed or the times are out of order.
    """
    events = []
    for item in filter(None, (part.strip() for part in text.split(","))):
        state, sep, value = item.partition("=")
        if not sep or state not in ("on", "off"):
            raise ConfigError(
                f"bad schedule item '{item}'", hint="write it as on=T,off=T with T in seconds"
            )
        try:
            time_s = float(value)
        except ValueError:
            raise ConfigError(f"bad time in schedule item '{item}'") from None
        if not math.isfinite(time_s):
            raise ConfigError(
                f"schedule time in '{item}' is not a finite number", hint="give T in seconds"
            )
        if time_s < 0:
            raise ConfigError(f"schedule time {time_s} s is negative")
        events.append(SwitchEvent(time_s=time_s, active=state == "on"))
    times = [e.time_s for e in events]
    if any(b <= a for a, b in itertools.pairwise(times)):
        raise ConfigError(
            f"schedule '{text}' is out of order", hint="give the switch times in increasing order"
        )
    return SwitchSchedule(events=tuple(events))
