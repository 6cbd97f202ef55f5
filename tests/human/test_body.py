"""The human model: masses, Jacobians by finite differences, inverse kinematics, dynamics."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from exobench.human.anthropometry import dimensions_from_height, segment_mass_fractions
from exobench.human.body import HumanPointMass, build_human_model
from exobench.human.dynamics import (
    lumbar_moment_bottom_up,
    lumbar_moment_top_down,
    root_wrench_world,
)
from exobench.human.inverse_kinematics import MarkerFit, solve_ik
from exobench.human.kinematics_filter import JointKinematics, smooth_and_differentiate
from exobench.human.synthetic import bend_profile, lift_configuration
from exobench.io.marker_data import MarkerData


@pytest.fixture(scope="module")
def human():
    return build_human_model(dimensions_from_height(1.75, 75.0, "male"))


def test_mass_and_tables(human) -> None:
    assert human.total_mass_kg() == pytest.approx(75.0)
    for sex in ("male", "female"):
        fractions = segment_mass_fractions(sex)
        bilateral = sum(
            fractions[s] for s in ("upper_arm", "forearm", "hand", "thigh", "shank", "foot")
        )
        assert fractions["head"] + fractions["torso"] + fractions[
            "pelvis"
        ] + 2 * bilateral == pytest.approx(1.0)
    for inertia in human.model.inertias[1:]:
        if inertia.mass > 0:
            assert np.all(np.linalg.eigvalsh(inertia.inertia) > 0)


def test_marker_jacobian_finite_differences(human) -> None:
    fit = MarkerFit(human, human.markers)
    rng = np.random.default_rng(0)
    q = human.neutral() + rng.uniform(-0.3, 0.3, human.model.nq)
    fit.positions(q)
    jac = fit.jacobian(q)
    step = 1e-6
    numeric = np.empty_like(jac)
    for i in range(human.model.nq):
        dq = np.zeros(human.model.nq)
        dq[i] = step
        numeric[:, i] = (fit.positions(q + dq) - fit.positions(q - dq)).reshape(-1) / (2 * step)
    np.testing.assert_allclose(jac, numeric, atol=1e-7)


def test_ik_recovers_known_motion(human) -> None:
    times = np.arange(0, 5.0, 0.01)
    q = lift_configuration(human, "stoop", bend_profile(times, 5.0))
    fit = MarkerFit(human, human.markers)
    rng = np.random.default_rng(3)
    positions = np.array([fit.positions(c) for c in q[::5]])
    positions += rng.normal(scale=0.002, size=positions.shape)
    result = solve_ik(human, MarkerData(human.markers, positions, 20.0))
    assert result.rms_m < 0.004  # noise of 2 mm per coordinate: 3.5 mm per marker
    names = human.coordinate_names
    for joint in ("lumbar_flexion", "hip_flexion_r", "knee_flexion_l", "pelvis_tilt"):
        i = names.index(joint)
        assert np.max(np.abs(result.q[:, i] - q[::5, i])) < np.deg2rad(3.0)


def test_static_lumbar_moment_is_the_upper_body_weight_lever(human) -> None:
    # Quasi-static bent posture: τ = Σ m g (x_com − x_L5S1) over the body above L5/S1,
    # computed here from the segment inertias directly.
    loaded = human.with_point_masses(
        [
            HumanPointMass("load_r", "hand_r", 5.0, (0, 0, -human.dimensions.hand_m)),
            HumanPointMass("load_l", "hand_l", 5.0, (0, 0, -human.dimensions.hand_m)),
        ]
    )
    q = lift_configuration(human, "stoop", np.array([0.8]))
    zeros = np.zeros_like(q)
    tau = lumbar_moment_top_down(loaded, JointKinematics(np.zeros(1), q, zeros, zeros))[0]
    model, data = loaded.model, loaded.model.createData()
    pin.forwardKinematics(model, data, q[0])
    lumbar = model.getJointId("lumbar_flexion")
    x_l5s1 = data.oMi[lumbar].translation[0]
    moment = 0.0
    for joint in range(1, model.njoints):
        ancestors = set(model.supports[joint])
        if lumbar in ancestors:
            inertia = model.inertias[joint]
            x = data.oMi[joint].act(inertia.lever)[0]
            moment += inertia.mass * 9.81 * (x - x_l5s1)
    assert tau == pytest.approx(moment, rel=1e-9)
    assert tau > 50.0  # an extension moment, positive


def test_bottom_up_equals_top_down_with_exact_ground(human) -> None:
    times = np.arange(0, 5.0, 0.01)
    q = lift_configuration(human, "squat", bend_profile(times, 5.0))
    kinematics = smooth_and_differentiate(times, q, cutoff_hz=None)
    top = lumbar_moment_top_down(human, kinematics)
    bottom = lumbar_moment_bottom_up(human, kinematics, root_wrench_world(human, kinematics))
    np.testing.assert_allclose(bottom, top, atol=1e-8)
    # The ground carries the body's weight when still.
    assert root_wrench_world(human, kinematics).force_N[0, 2] == pytest.approx(
        75.0 * 9.81, rel=1e-3
    )


def test_tennis_serve_ik_reports_error(data_dir: Path) -> None:
    from exobench.human.marker_dimensions import dimensions_from_markers
    from exobench.io.c3d import read_c3d

    markers = read_c3d(
        data_dir / "kineticstoolkit/kinematics_tennis_serve.c3d"
    ).markers.without_prefix()
    short = markers.select(list(markers.names))
    short = MarkerData(short.names, short.positions_m[:100], short.rate_hz)
    model = build_human_model(dimensions_from_markers(short, 1.75, 75.0, "male"))
    result = solve_ik(model, short)
    assert np.isfinite(result.marker_rms_m).all()
    assert result.rms_m < 0.06
    assert set(result.per_marker_rms_m) == set(model.markers)


def test_tennis_serve_ik_within_two_centimetres(data_dir: Path) -> None:
    # The whole serve (1092 frames, gaps filled where short, left out where long), lengths
    # measured on the markers and placements calibrated on the still first 1.2 s: the marker
    # RMS is within OpenSim's 2 cm guidance.
    from exobench.human.inverse_kinematics import calibrate_marker_placements
    from exobench.human.marker_dimensions import dimensions_from_markers
    from exobench.io.c3d import read_c3d
    from exobench.io.marker_gaps import fill_marker_gaps

    markers = read_c3d(
        data_dir / "kineticstoolkit/kinematics_tennis_serve_nan.c3d"
    ).markers.without_prefix()
    filled = fill_marker_gaps(markers, 0.1)
    assert filled.filled and filled.unfilled
    generic = build_human_model(dimensions_from_markers(filled.markers, 1.75, 75.0, "male"))
    model = calibrate_marker_placements(generic, filled.markers, frames=list(range(0, 60, 6)))
    result = solve_ik(model, filled.markers)
    assert result.rms_m < 0.02
    assert np.nanmax(result.marker_rms_m) < 0.06
