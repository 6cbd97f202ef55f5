"""Controllers: plain objects with ``reset(...)`` and ``step(sensors) -> command``.

They never touch the simulator: what they know comes through `exobench.robot.interface`.
"""
