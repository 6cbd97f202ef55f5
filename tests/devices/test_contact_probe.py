"""The contact probe's force on the robot is J_pᵀ F, as Pinocchio computes it independently."""

import mujoco
import numpy as np
import pinocchio as pin
import pytest
from pydantic import ValidationError

from exobench.devices.contact_probe import ContactProbe, ContactProbeConfig, ForcePoint
from exobench.experiments.scenario import Scenario, hold_posture, run_scenario
from exobench.robot.robot_config import RobotConfig
from exobench.robot.standing_posture import solve_standing_posture
from exobench.sim.config import SimConfig
from exobench.sim.scene import build_scene
from tests.mujoco_state import pin_to_mujoco, random_state

PULL = ContactProbeConfig(
    name="elbow",
    link="L_ELBOW_P_S",
    point_in_link_m=(0.02, 0.01, -0.1),
    direction=(0.0, 1.0, 0.2),
    turn_deg_per_s=30.0,
    profile=(ForcePoint(time_s=0.0, force_N=0.0), ForcePoint(time_s=0.5, force_N=30.0)),
)


def test_the_generalized_force_is_the_point_jacobian_transposed_times_the_force(jvrc):
    probe = ContactProbe(jvrc, PULL)
    scene = build_scene(jvrc, SimConfig(), [probe])
    data = mujoco.MjData(scene.model)
    rng = np.random.default_rng(4)
    for _ in range(3):
        q, v, a = random_state(jvrc, rng)
        qpos, qvel, _ = pin_to_mujoco(scene, q, v, a)
        data.qpos[:], data.qvel[:] = qpos, qvel
        data.time = float(rng.uniform(0.6, 3.0))
        mujoco.mj_forward(scene.model, data)
        data.qfrc_applied[:] = 0.0
        probe.step(data, scene.model.opt.timestep)
        # Pinocchio: the link's Jacobian moved to the point, in world axes.
        model, pdata = jvrc.pinocchio, jvrc.create_data()
        frame = jvrc.frame_id("L_ELBOW_P_S")
        pin.computeJointJacobians(model, pdata, q)
        pin.updateFramePlacements(model, pdata)
        placement = pdata.oMf[frame]
        point = placement.act(np.array(PULL.point_in_link_m))
        jacobian = pin.getFrameJacobian(model, pdata, frame, pin.LOCAL_WORLD_ALIGNED)
        lever = point - placement.translation
        linear = jacobian[:3] - pin.skew(lever) @ jacobian[3:]
        expected = linear.T @ probe.force_N
        np.testing.assert_allclose(probe.point_m, point, atol=1e-9)
        np.testing.assert_allclose(probe.robot_force, expected, atol=1e-8)
        assert np.linalg.norm(probe.force_N) == pytest.approx(30.0)


def test_the_direction_turns_about_the_vertical_and_the_profile_is_followed(jvrc):
    probe = ContactProbe(jvrc, PULL)
    at_0, at_3 = probe.force_at(0.5), probe.force_at(3.5)
    assert np.linalg.norm(at_0) == pytest.approx(30.0)
    assert np.linalg.norm(probe.force_at(0.25)) == pytest.approx(15.0)
    horizontal = np.degrees(np.arctan2(at_3[1], at_3[0]) - np.arctan2(at_0[1], at_0[0]))
    assert horizontal % 360.0 == pytest.approx(90.0)
    assert at_3[2] == pytest.approx(at_0[2])


def test_a_standing_robot_pulled_at_the_elbow_logs_the_truth_and_stands():
    def plan(robot):
        return hold_posture(solve_standing_posture(robot))

    scenario = Scenario.assemble(RobotConfig(), SimConfig(), 0.0, None, 1.5, plan)
    probe = ContactProbe(scenario.robot, PULL.model_copy(update={"turn_deg_per_s": 0.0}))
    pulled = Scenario(scenario.robot, scenario.sim, scenario.plan, 1.5, (probe,))
    run = run_scenario(pulled, show_progress=False)
    assert not run.fall().fell
    columns = list(run.device_columns)
    truth = run.device_truth
    force = truth[:, [columns.index(f"elbow_f{a}_N") for a in "xyz"]]
    late = truth[:, 0] > 0.6
    assert np.allclose(np.linalg.norm(force[late], axis=1), 30.0)
    # The pull shows in the left arm's joint torques, not the right's.
    tau = truth[:, [columns.index(f"device_tau_{j}_Nm") for j in ("L_SHOULDER_R", "R_SHOULDER_R")]]
    assert abs(tau[late, 0]).mean() > 1.0 and np.allclose(tau[late, 1], 0.0)


def test_a_bad_probe_is_refused(jvrc):
    with pytest.raises(ValidationError):
        ContactProbeConfig(
            link="L_ELBOW_P_S", direction=(0, 0, 0), profile=(ForcePoint(time_s=0, force_N=1),)
        )
    with pytest.raises(ValidationError):
        ContactProbeConfig(
            link="L_ELBOW_P_S",
            profile=(ForcePoint(time_s=1, force_N=1), ForcePoint(time_s=0.5, force_N=2)),
        )
    from exobench.errors import ExobenchError

    with pytest.raises(ExobenchError):
        ContactProbe(
            jvrc,
            ContactProbeConfig(link="NO_SUCH_LINK", profile=(ForcePoint(time_s=0, force_N=1),)),
        )
