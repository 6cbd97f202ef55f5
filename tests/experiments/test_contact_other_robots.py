"""The contact sweep on Talos and G1: their own links pushed, the estimator on their model."""

from __future__ import annotations

import json

import pytest

from exobench.cli import main
from exobench.robot.bundled_robots import robot_description
from exobench.robot.model import load_robot_model
from tests.robot.test_bundled_robots import _needs_provider


@pytest.mark.slow
@pytest.mark.parametrize("name", ["talos", "g1"])
def test_a_sweep_pushes_the_robots_own_links(name, tmp_path):
    _needs_provider(name)
    out = tmp_path / "sweep"
    args = ["contact-sweep", "--robot", name, "--count", "3", "--out", str(out), "--quiet"]
    assert main(args) == 0
    summary = json.loads((out / "summary.json").read_text())
    contacts = summary["contacts"]
    assert len(contacts) == 3
    robot = load_robot_model(robot_description(name))
    for contact in contacts:
        # Each push is on one of this robot's own links.
        assert robot.pinocchio.existFrame(contact["link"])
    # Measured, all but one at most: on Talos the detector's threshold is raised to 1.5 times
    # its contact-free base force (4.9 N), and a push of 5-6 N can stay below it.
    assert sum(c["force_error_N"] is not None for c in contacts) >= len(contacts) - 1
    # No false detection: the detector's thresholds are the contact-free run's (Talos).
    assert summary["false_positive_s"] <= 0.05
    assert summary["link_accuracy"] is not None
