"""Every device compiles with the robot, steps, stays finite and is deterministic."""

import numpy as np
import pytest

from exobench.devices.config import (
    DEVICE_TYPES,
    IdealTorqueConfig,
    PassiveElasticConfig,
    PneumaticLumbarConfig,
    TorquePoint,
)
from exobench.devices.passive_elastic import spring_extension_torque
from exobench.devices.schedule import parse_schedule
from tests.devices.helpers import plant_with_device
from tests.sim.helpers import hold

CONFIGS = {
    "pneumatic-lumbar": PneumaticLumbarConfig(schedule=parse_schedule("on=0.1")),
    "passive-elastic": PassiveElasticConfig(),
    "ideal-torque": IdealTorqueConfig(profile=(TorquePoint(time_s=0.0, torque_Nm=20.0),)),
}


def _run(kind):
    plant, device, command = plant_with_device(CONFIGS[kind])
    hold(plant, command, 0.6)
    return plant, device


@pytest.mark.parametrize("kind", DEVICE_TYPES)
def test_device_steps_finite_and_deterministic(kind):
    plant, device = _run(kind)
    truth = plant.device_truth.as_array()
    assert truth.shape == (600, 1 + len(device.truth_columns))
    assert np.all(np.isfinite(truth))
    assert plant.warning_count() == 0
    again = _run(kind)[0].device_truth.as_array()
    np.testing.assert_array_equal(truth, again)


def test_passive_spring_follows_its_torque_angle_curve():
    plant, device = _run("passive-elastic")
    cols = plant.device_truth.columns
    truth = plant.device_truth.as_array()
    c = device.config
    for side in ("right", "left"):
        angles = truth[:, cols.index(f"hinge_{side}_angle_rad")]
        torques = truth[:, cols.index(f"hinge_{side}_extension_torque_Nm")]
        expected = [
            spring_extension_torque(a, c.stiffness_Nm_per_rad, c.engage_angle_rad, c.max_torque_Nm)
            for a in angles
        ]
        np.testing.assert_allclose(torques, expected)
    assert spring_extension_torque(0.3, 40.0, 0.4, 30.0) == 0.0
    assert spring_extension_torque(0.6, 40.0, 0.4, 30.0) == pytest.approx(8.0)
    assert spring_extension_torque(2.0, 40.0, 0.4, 30.0) == 30.0


def test_pneumatic_truth_is_consistent_with_its_models():
    plant, device = _run("pneumatic-lumbar")
    cols = plant.device_truth.columns
    truth = plant.device_truth.as_array()
    pressure = truth[:, cols.index("pressure_MPa")] * 1e6
    geometry = device.geometry
    from exobench.devices.mckibben import mckibben_force

    for side in ("right", "left"):
        angle = truth[:, cols.index(f"hinge_{side}_angle_rad")]
        force = truth[:, cols.index(f"muscle_{side}_force_N")]
        torque = truth[:, cols.index(f"hinge_{side}_extension_torque_Nm")]
        expected = [
            mckibben_force(
                p,
                geometry.contraction(a),
                device.diameter_m,
                np.radians(device.config.muscle.braid_angle_deg),
            )
            for p, a in zip(pressure, angle, strict=True)
        ]
        np.testing.assert_allclose(force, expected, rtol=1e-12)
        arms = np.array([geometry.moment_arm(a) for a in angle])
        np.testing.assert_allclose(torque, force * arms, rtol=1e-12)
    assert pressure.max() > 1e5


def test_muscle_moment_arm_is_the_derivative_of_its_length():
    _, device = _run("pneumatic-lumbar")
    geometry = device.geometry
    for angle in (0.0, 0.5, 1.0, 1.5):
        h = 1e-6
        numeric = (geometry.length(angle + h) - geometry.length(angle - h)) / (2 * h)
        assert geometry.moment_arm(angle) == pytest.approx(numeric, rel=1e-6)
        assert geometry.moment_arm(angle) > 0  # flexing stretches the muscle
