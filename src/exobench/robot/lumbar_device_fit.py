"""How a lumbar exoskeleton sits on one robot and how strong its muscles are (a fitting)."""

from __future__ import annotations

from pydantic import Field

from exobench.io.config_file import StrictConfig

Vector3 = tuple[float, float, float]


class LumbarDeviceFit(StrictConfig):
    """How a lumbar device sits on one robot (left side; the right one is mirrored).

    Points are in the robot's trunk link frame (``trunk`` role) or thigh link frame
    (``left_thigh``), with all joints at zero.

    Attributes:
        hinge_in_trunk_m: Left hinge centre, beside the hip [m].
        shoulder_anchor_in_trunk_m: Left shoulder strap on the back [m].
        back_pad_anchor_in_trunk_m: Back pad, on the spine [m].
        cuff_anchor_in_thigh_m: Thigh cuff, on the front of the thigh [m].
        frame_center_in_trunk_m: The back frame's centre of mass [m].
        muscle_diameter_m: The McKibben muscles' nominal diameter ``D₀`` [m].
    """

    hinge_in_trunk_m: Vector3
    shoulder_anchor_in_trunk_m: Vector3
    back_pad_anchor_in_trunk_m: Vector3
    cuff_anchor_in_thigh_m: Vector3
    frame_center_in_trunk_m: Vector3
    muscle_diameter_m: float = Field(gt=0, le=0.2)
