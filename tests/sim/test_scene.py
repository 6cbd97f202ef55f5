import numpy as np
import pytest
import trimesh

from exobench.errors import SimulationError, UnknownJointError
from exobench.robot.model import load_robot_model
from exobench.robot.servo_gains import ServoGains
from exobench.sim.config import ServoConfig, SimConfig
from exobench.sim.mesh_cache import mujoco_mesh
from exobench.sim.scene import build_scene


def test_scene_compiles_with_the_robot_and_its_point_masses(jvrc_loaded):
    scene = build_scene(jvrc_loaded)
    model = scene.model
    assert model.nu == jvrc_loaded.n_joints
    assert model.nq == jvrc_loaded.nq  # free joint (7) + joints, as in Pinocchio
    assert model.body_subtreemass[scene.root_body] == pytest.approx(jvrc_loaded.total_mass_kg)
    assert model.opt.timestep == pytest.approx(0.001)
    for name in ("right_ft_force", "left_ft_torque", "base_gyro", "base_accelerometer"):
        assert model.sensor(name).dim[0] == 3


def test_servo_gains_by_group_and_joint(jvrc):
    config = SimConfig(
        servo=ServoConfig(
            groups={"waist": ServoGains(kp_Nm_per_rad=1234.0, kd_Nms_per_rad=5.0)},
            joints={"WAIST_P": ServoGains(kp_Nm_per_rad=999.0, kd_Nms_per_rad=1.0)},
        )
    )
    scene = build_scene(jvrc, config)
    assert scene.kp[jvrc.joint_index("WAIST_Y")] == 1234.0
    assert scene.kp[jvrc.joint_index("WAIST_P")] == 999.0
    # Not in the config: the description's group gains, HRP-4-like on JVRC-1.
    legs = jvrc.description.servo_gains["right_leg"]
    assert scene.kp[jvrc.joint_index("R_KNEE")] == legs.kp_Nm_per_rad == 3000.0
    assert scene.kd[jvrc.joint_index("R_KNEE")] == legs.kd_Nms_per_rad
    assert scene.kd[jvrc.joint_index("WAIST_P")] == 1.0


def test_servo_gains_of_a_joint_in_no_group_with_gains_are_the_default(jvrc):
    description = jvrc.description.model_copy(
        update={"servo_gains": {"waist": jvrc.description.servo_gains["waist"]}}
    )
    robot = load_robot_model(description)
    config = SimConfig()
    scene = build_scene(robot, config)
    assert scene.kp[robot.joint_index("R_KNEE")] == config.servo.default.kp_Nm_per_rad
    assert scene.kp[robot.joint_index("WAIST_Y")] == 3000.0
    actuator = scene.model.actuator("WAIST_P_servo")
    np.testing.assert_allclose(actuator.forcerange, [-100.0, 100.0])


def test_unknown_joint_in_sim_config_is_rejected(jvrc):
    config = SimConfig(
        servo=ServoConfig(joints={"KNEE": ServoGains(kp_Nm_per_rad=1, kd_Nms_per_rad=0)})
    )
    with pytest.raises(UnknownJointError, match="KNEE"):
        build_scene(jvrc, config)


def test_unknown_group_in_sim_config_is_rejected(jvrc):
    config = SimConfig(
        servo=ServoConfig(groups={"tail": ServoGains(kp_Nm_per_rad=1, kd_Nms_per_rad=0)})
    )
    with pytest.raises(UnknownJointError, match="tail"):
        build_scene(jvrc, config)


def test_base_kind_must_match_the_model(jvrc):
    with pytest.raises(SimulationError, match="fixed_base"):
        build_scene(jvrc, SimConfig(fixed_base=True))


def test_control_period_must_be_a_multiple_of_the_step():
    with pytest.raises(ValueError, match="multiple"):
        SimConfig(physics_dt_s=0.002, control_period_s=0.005)


def test_converted_meshes_keep_the_collada_geometry(jvrc, tmp_path, monkeypatch):
    monkeypatch.setenv("EXOBENCH_CACHE_DIR", str(tmp_path))
    source = next(m.path for m in jvrc.meshes if m.path.name == "R_KNEE_S.dae")
    converted = mujoco_mesh(source)
    assert converted.suffix == ".stl" and tmp_path in converted.parents
    original = trimesh.load(source, force="mesh")
    stl = trimesh.load(converted)
    np.testing.assert_allclose(stl.bounds, original.bounds, atol=1e-6)
    assert stl.area == pytest.approx(original.area, rel=1e-5)
    stamp = converted.stat().st_mtime_ns
    assert mujoco_mesh(source) == converted and converted.stat().st_mtime_ns == stamp
