"""Child process that renders a snapshot with the GL backend named in ``MUJOCO_GL``.

A QPOS file with one row per posture renders a strip: the postures side by side in one PNG.

Usage: ``python -m exobench.sim.snapshot_worker SCENE.xml QPOS.npy OUT.png W H AZ EL DIST X Y Z``.
"""

from __future__ import annotations

import sys
from pathlib import Path

import mujoco
import numpy as np
from PIL import Image


def shadow_map_size(width: int, height: int, largest: int) -> int:
    """The shadow map's side for a ``width`` x ``height`` picture [px], at most ``largest``.

    The scene's own map (4096 px by default) is sized for an interactive viewer; rendered in
    software (llvmpipe, OSMesa), a strip of seven 320 x 420 postures took 1.0 s with it and
    0.5 s with 1024 px, the pictures the same to the eye (mean difference 0.05 % of the range).
    Twice the picture's larger side, to the next power of two, keeps the shadows' edges as
    sharp as the picture shows them.
    """
    side = 1
    while side < 2 * max(width, height):
        side *= 2
    return min(side, largest)


def main(argv: list[str]) -> int:
    """Render and save; exit 0 on success."""
    xml, qpos_file, out = argv[0], argv[1], Path(argv[2])
    width, height = int(argv[3]), int(argv[4])
    azimuth, elevation, distance, x, y, z = (float(a) for a in argv[5:11])
    model = mujoco.MjModel.from_xml_path(xml)
    model.vis.quality.shadowsize = shadow_map_size(width, height, model.vis.quality.shadowsize)
    data = mujoco.MjData(model)
    postures = np.atleast_2d(np.load(qpos_file))
    camera = mujoco.MjvCamera()
    camera.azimuth, camera.elevation, camera.distance = azimuth, elevation, distance
    camera.lookat[:] = [x, y, z]
    images = []
    with mujoco.Renderer(model, height=height, width=width) as renderer:
        for qpos in postures:
            data.qpos[:] = qpos
            mujoco.mj_forward(model, data)
            renderer.update_scene(data, camera=camera)
            images.append(renderer.render().copy())
    image = np.hstack(images)
    if image.max() == 0:
        print("rendered an all-black image", file=sys.stderr)
        return 1
    # Pillow directly, not matplotlib's ``imsave`` (which calls it): importing matplotlib and
    # its PNG path cost a strip 0.35 s of the render process's 2 s, on a core the runs share.
    Image.fromarray(image).save(out, format="PNG")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
