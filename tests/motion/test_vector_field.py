import numpy as np
import pytest

from exobench.motion.vector_field import VectorField, VectorFieldConfig

X = np.linspace(0.0, 1.0, 301)


def _sequence():
    # Lift (−90 → −10 N·m), hold, lower (−10 → −90): the same torques twice.
    third = 1.0 / 3.0
    up = np.clip(X / third, 0, 1)
    down = np.clip((X - 2 * third) / third, 0, 1)
    blend = lambda s: 0.5 - 0.5 * np.cos(np.pi * s)  # noqa: E731
    return -90.0 + 80.0 * blend(up) - 80.0 * blend(down)


def test_nearest_point_is_the_brute_force_one():
    field = VectorField(X, _sequence())
    rng = np.random.default_rng(0)
    w = field.config.x_weight
    for x, tau in zip(rng.uniform(0, 1, 200), rng.uniform(-110, 10, 200), strict=True):
        eta = field.normalize(tau)
        brute = int(np.argmin((w * (field.x - x)) ** 2 + (field.eta - eta) ** 2))
        i = field.nearest(float(x), float(tau))
        d_i = (w * (field.x[i] - x)) ** 2 + (field.eta[i] - eta) ** 2
        d_b = (w * (field.x[brute] - x)) ** 2 + (field.eta[brute] - eta) ** 2
        assert d_i == pytest.approx(d_b, rel=1e-9)


def test_field_moves_only_as_the_interaction_warrants():
    field = VectorField(X, _sequence(), VectorFieldConfig())
    # Bent, no device (τ̂ = 0): under-supported, the field holds the robot at the start.
    assert field.at(0.0, 0.0).x_rate < 0.0
    # Bent, the device pushing more than needed: it lifts.
    assert field.at(0.0, -95.0).x_rate > 0.0
    assert field.at(0.15, -60.0).x_rate > 0.0
    # Mid-lift, less support than needed: back down.
    assert field.at(0.15, -20.0).x_rate < 0.0
    # In the hold the flow carries it on; at the start of the lowering, a device still
    # supporting pushes it back, one switched off lets it bend.
    assert field.at(0.5, -10.0).x_rate == pytest.approx(field.config.flow_gain_per_s, rel=1e-6)
    assert field.at(0.75, -45.0).x_rate < 0.0
    assert field.at(0.75, -5.0).x_rate > 0.0


def test_a_lift_that_first_needs_more_torque_still_rises_under_over_support():
    # A person's stoop: lifting the load off the floor, the waist needs more torque for a while
    # as it starts to extend (−80 → −85 N·m), then less; the waist extends all along the lift.
    lift = np.clip(X / 0.4, 0.0, 1.0)
    torque = -80.0 - 5.0 * np.sin(np.pi * np.clip(lift / 0.3, 0, 1)) + 70.0 * lift**2
    waist = 0.8 * (1.0 - lift)
    thesis = VectorField(X, torque)
    body = VectorField(X, torque, joint_rad=waist)
    # Where the need rises, the thesis's sign turns a device pushing more than needed into a
    # bend; taken from the waist, the device's excess extends the body along the path.
    assert thesis.at(0.04, -100.0).x_rate < 0.0
    assert body.at(0.04, -100.0).x_rate > 0.0
    # Under-support still holds it back, and where the need falls both fields agree.
    assert body.at(0.04, -60.0).x_rate < 0.0
    assert body.at(0.3, -45.0).x_rate == pytest.approx(thesis.at(0.3, -45.0).x_rate)


def test_bad_curves_are_refused():
    from exobench.errors import InvalidParameterError

    with pytest.raises(InvalidParameterError):
        VectorField(np.array([0.0, 0.5]), np.array([1.0, 2.0]))
