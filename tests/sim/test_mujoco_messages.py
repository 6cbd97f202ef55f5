"""MuJoCo's warnings go to exobench, not to the terminal or a MUJOCO_LOG.TXT (issue 14)."""

import mujoco
import numpy as np

from exobench.sim.mujoco_messages import last_warning, recent_warnings, route_mujoco_warnings

BALL = "<mujoco><worldbody><body><freejoint/><geom size='0.1'/></body></worldbody></mujoco>"


def test_an_unstable_step_is_kept_not_printed_nor_logged(tmp_path, monkeypatch, capfd):
    monkeypatch.chdir(tmp_path)
    route_mujoco_warnings()
    route_mujoco_warnings()  # idempotent
    model = mujoco.MjModel.from_xml_string(BALL)
    data = mujoco.MjData(model)
    data.qvel[:] = np.nan
    mujoco.mj_step(model, data)
    said = last_warning()
    assert said is not None and "Nan" in said
    assert said in recent_warnings()
    assert not (tmp_path / "MUJOCO_LOG.TXT").exists()
    out, err = capfd.readouterr()
    assert "Nan" not in out + err
