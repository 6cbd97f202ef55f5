"""Shared fixtures: the bundled robot model and its scene are built once per session."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from exobench.robot.model import RobotModel, load_robot_model
from exobench.robot.point_mass import PointMass

DATA_ENV = "EXOBENCH_DATA"
REQUIRE_DATA_ENV = "EXOBENCH_REQUIRE_DATA"


def shared_data_dir() -> Path | None:
    """The folder of third-party recordings, or None when absent."""
    candidate = Path(os.environ.get(DATA_ENV, Path(__file__).parents[2] / "shared" / "data"))
    return candidate if candidate.is_dir() else None


@pytest.fixture(scope="session")
def data_dir() -> Path:
    """The shared recordings; skips the test when they are absent (fails when required)."""
    found = shared_data_dir()
    if found is None:
        if os.environ.get(REQUIRE_DATA_ENV):
            pytest.fail(f"{REQUIRE_DATA_ENV} is set but the shared data folder is missing")
        pytest.skip(f"shared data folder absent (set {DATA_ENV})")
    return found


@pytest.fixture(scope="session")
def jvrc() -> RobotModel:
    """JVRC-1 with a free-flyer base."""
    return load_robot_model()


@pytest.fixture(scope="session")
def jvrc_loaded(jvrc: RobotModel) -> RobotModel:
    """JVRC-1 with 2 kg at each wrist and 5 kg on the trunk's back."""
    return jvrc.with_point_masses(
        [
            PointMass("load_right_wrist", "right_wrist", 2.0),
            PointMass("load_left_wrist", "left_wrist", 2.0, (0.01, 0.0, -0.02)),
            PointMass("device_back", "trunk", 5.0, (-0.15, 0.0, 0.2)),
        ]
    )
