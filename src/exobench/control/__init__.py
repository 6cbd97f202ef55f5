"""Controllers: plain objects with ``reset(sensors)`` and ``step(sensors) -> command``.

They never touch the simulator: what they know comes through `exobench.robot.interface`, and
the `Controller` protocol (`exobench.control.controller`) is all the control loop asks of them.
"""
