"""Experiments: every run assembled as one `Scenario` and run through the one control loop.

`scenario` puts robot, loads, device, motion and controller together; `control_loop` runs them
with pluggable recorders; each command (stand, hold, run) adds its config, summary and plots.
"""
