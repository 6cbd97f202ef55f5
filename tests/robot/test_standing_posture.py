import numpy as np
import pytest

from exobench.errors import RobotModelError
from exobench.robot.dynamics import frame_placement
from exobench.robot.standing_posture import solve_standing_posture


@pytest.mark.parametrize("loaded", [False, True], ids=["bare", "loaded"])
def test_standing_posture_balances_with_feet_flat_on_the_floor(jvrc, jvrc_loaded, loaded):
    robot = jvrc_loaded if loaded else jvrc
    posture = solve_standing_posture(robot, knee_rad=0.5)
    data = robot.create_data()
    for side in ("right", "left"):
        sole = frame_placement(robot, data, posture.q, f"{side}_sole")
        assert sole.translation[2] == pytest.approx(0.0, abs=1e-7)
        np.testing.assert_allclose(sole.rotation, np.eye(3), atol=1e-9)
    # Fore-aft balance is solved exactly; sideways the robot is symmetric up to the loads.
    assert posture.com_m[0] == pytest.approx(posture.support_center_m[0], abs=1e-8)
    assert posture.com_m[1] == pytest.approx(posture.support_center_m[1], abs=1e-3)
    assert posture.joint_positions[robot.joint_index("R_KNEE")] == pytest.approx(0.5)


def test_knee_bend_beyond_the_limit_is_reported(jvrc):
    with pytest.raises(RobotModelError, match="KNEE"):
        solve_standing_posture(jvrc, knee_rad=2.9)
