import os

import matplotlib.image
import numpy as np
import pytest

from exobench.sim import snapshot
from exobench.sim.snapshot import render_snapshot, scene_xml
from tests.sim.helpers import hold, standing_plant

REQUIRE_GL_ENV = "EXOBENCH_REQUIRE_GL"


def test_snapshot_shows_the_robot_on_the_floor(jvrc, tmp_path):
    plant, _ = standing_plant(jvrc)
    out = tmp_path / "shot.png"
    result = render_snapshot(
        scene_xml(plant.scene.spec), plant.data.qpos, out, width=320, height=240
    )
    if result.path is None:
        if os.environ.get(REQUIRE_GL_ENV):
            pytest.fail(f"{REQUIRE_GL_ENV} is set but no GL backend rendered: {result.reason}")
        pytest.skip(f"no offscreen GL here: {result.reason}")
    image = matplotlib.image.imread(out)
    assert image.shape[:2] == (240, 320)
    # The robot (orange and grey) stands out against floor and sky: the centre column differs
    # from the picture's edges.
    centre = image[60:200, 140:180, :3].reshape(-1, 3)
    edges = image[:, :20, :3].reshape(-1, 3)
    assert np.abs(centre.mean(axis=0) - edges.mean(axis=0)).max() > 0.05
    assert result.backend in snapshot.GL_BACKENDS


def test_without_gl_the_snapshot_is_skipped_with_the_reason(jvrc, tmp_path, monkeypatch):
    monkeypatch.setattr(snapshot, "GL_BACKENDS", ("no-such-backend",))
    plant, _ = standing_plant(jvrc)
    result = render_snapshot(scene_xml(plant.scene.spec), plant.data.qpos, tmp_path / "x.png")
    assert result.path is None and "no-such-backend" in result.reason
    assert not (tmp_path / "x.png").exists()


def test_a_render_started_ahead_is_drawn_while_the_caller_works_or_cancelled(jvrc, tmp_path):
    plant, command = standing_plant(jvrc)
    xml = scene_xml(plant.scene.spec)
    qpos = plant.data.qpos.copy()
    pending = snapshot.start_snapshot(xml, qpos, tmp_path / "a.png", width=160)
    # The caller goes on (here: stepping the world) while the child process renders.
    hold(plant, command, 0.2)
    ahead = pending.result()
    waited = render_snapshot(xml, qpos, tmp_path / "b.png", width=160)
    assert (ahead.path is None) == (waited.path is None)
    if ahead.path is not None:
        # The same picture as the one waited for.
        np.testing.assert_array_equal(
            matplotlib.image.imread(ahead.path), matplotlib.image.imread(waited.path)
        )
    cancelled = snapshot.start_snapshot(xml, plant.data.qpos, tmp_path / "c.png", width=160)
    folder = cancelled._folder.name
    cancelled.cancel()
    assert not os.path.exists(folder)
    assert cancelled._process is None


def test_the_shadow_map_is_sized_to_the_picture_never_above_the_scenes():
    from exobench.sim.snapshot_worker import shadow_map_size

    assert shadow_map_size(320, 420, 4096) == 1024
    assert shadow_map_size(640, 480, 4096) == 2048
    assert shadow_map_size(2048, 1536, 4096) == 4096
    assert shadow_map_size(320, 420, 512) == 512
