"""The synthetic person's stoop lift retargeted to Unitree G1, a robot a third smaller.

G1's zero posture holds the forearms level, its thigh, upper arm and forearm are two joint
placements each, and two of its arm hulls rest 9.5 mm apart: the marker fit starts from the
arms hanging, segments stretch every placement they name, and the self-collision barrier leaves
pairs that touch by design alone.
"""

from __future__ import annotations

import numpy as np
import pytest

from exobench.retarget.recording import session_recording
from exobench.retarget.retargeting import RetargetConfig, retarget_markers
from exobench.retarget.robot_loads import WornDeviceMass, robot_load_kg, with_load_and_device
from exobench.robot.bundled_robots import robot_description
from exobench.robot.model import load_robot_model
from tests.robot.test_bundled_robots import _needs_provider


def _stoop_on(name, session):
    """The 5 kg stoop (with the device) retargeted at 50 Hz to a bundled robot carrying the
    load scaled to its mass and the device's: the robot and the result."""
    _needs_provider(name)
    bare = load_robot_model(robot_description(name))
    recording = session_recording(session, "stoop_5kg_device")
    load = robot_load_kg(recording.load_kg, recording.person_mass_kg, bare.total_mass_kg)
    robot = with_load_and_device(bare, load, WornDeviceMass())
    return robot, retarget_markers(recording.markers, robot, RetargetConfig(frame_step=2))


@pytest.mark.slow
def test_the_stoop_lift_on_g1_is_feasible_and_close_to_the_person(stoop_5kg_session):
    robot, result = _stoop_on("g1", stoop_5kg_session)
    quality = result.quality
    assert result.verdict == "ok", result.verdict
    assert result.identification.marker_rms_m <= 0.02
    assert quality.limit_violations == 0 and quality.velocity_violations == 0
    assert quality.torque_ratio_max <= 1.0
    assert quality.com_margin_min_m >= 0.01 and quality.zmp_margin_min_m >= 0.01
    assert quality.foot_slip_max_m <= 0.002 and quality.self_collision_min_m >= 0.0
    # A person a third taller than the robot: every segment stretched.
    scales = result.identification.morphing.scales
    assert all(scale > 1.0 for scale in scales.values()), scales
    waist = robot.joint_names.index("waist_pitch_joint")
    hip = robot.joint_names.index("right_hip_pitch_joint")
    bend = result.trajectory.positions_rad[:, [waist, hip]]
    # The robot bends as the person does, at the hips (flexion negative) and the waist.
    assert np.degrees(bend[:, 0].max() - bend[0, 0]) > 5.0
    assert np.degrees(bend[0, 1] - bend[:, 1].min()) > 20.0


@pytest.mark.slow
def test_a_knee_that_stops_at_zero_still_lets_the_morphing_fit(stoop_5kg_session, tmp_path):
    # Talos's knees stop at 0 rad, where the person's straighten: the identification holds a
    # joint at its limit still in that frame (an active set) instead of clipping its step, and
    # the legs are stretched to the person's (the feet were 5-7 cm off upright without it).
    # The arm markers are left out: Talos's arms cannot swing forward (docs/robots.md).
    _needs_provider("talos")
    talos = load_robot_model(robot_description("talos"))
    arms = [f"{s}{m}" for s in "RL" for m in ("UPA", "ELB", "FRM", "WRA", "WRB", "FIN")]
    marker_map = tmp_path / "no_arms.yaml"
    marker_map.write_text(f"ignore: [{', '.join(arms)}]\n")
    recording = session_recording(stoop_5kg_session, "stoop_5kg_device")
    config = RetargetConfig(frame_step=5, marker_map=marker_map)
    result = retarget_markers(recording.markers, talos, config)
    identification = result.identification
    assert identification.marker_rms_m <= 0.01
    names = list(result.marker_names)
    feet = [names.index(n) for n in ("RTOE", "LTOE", "RHEE", "LHEE")]
    assert np.nanmax(identification.fit.residuals_m[:, feet]) <= 0.025
    knee = talos.joint_index("leg_right_4_joint")
    assert np.min(identification.fit.q[:, 7 + knee]) == pytest.approx(0.0, abs=1e-9)


@pytest.mark.slow
def test_the_stoop_lift_on_talos_is_feasible_with_every_marker(stoop_5kg_session):
    # Talos's shoulders turn about the vertical: the first full Gauss-Newton steps overshoot,
    # and the identification stopped at the first that raised the objective (2.3 cm RMS); a
    # step is now halved until it lowers it. Its torso stops at 45 degrees, so its hands reach
    # down past its shins: the barrier watches the pairs the solved motion brings near.
    _, result = _stoop_on("talos", stoop_5kg_session)
    history = result.identification.rms_history_m
    # The objective falls at every step; the marker RMS, traded against the priors, nearly so.
    assert len(history) > 6 and history[-1] < 0.6 * history[1]
    assert result.identification.marker_rms_m <= 0.015
    assert result.verdict == "ok", result.verdict
    assert result.quality.foot_slip_max_m <= 0.002
    assert result.quality.self_collision_min_m >= 0.0
