"""Where the markers of a Plug-in-Gait-like set sit on JVRC-1: link frames and nominal offsets.

These are the starting values of the morphing's marker offsets (identified from the trial, see
`identify_morphing`), so they need to be near, not exact: the surface of the robot's link where
the marker's human landmark would be. Offsets are in the link's frame (x forward, y left, z up
in the robot's zero posture) [m].
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class RobotLandmark:
    """A marker's place on the robot.

    Attributes:
        link: The link frame it is attached to (a Pinocchio frame of the robot model).
        offset_m: Nominal position in that frame [m].
    """

    link: str
    offset_m: tuple[float, float, float]


def _sided(side: str, sign: float) -> dict[str, RobotLandmark]:
    s = side
    return {
        f"{s}ASI": RobotLandmark("PELVIS_S", (0.09, sign * 0.10, 0.05)),
        f"{s}PSI": RobotLandmark("PELVIS_S", (-0.10, sign * 0.04, 0.08)),
        f"{s}SHO": RobotLandmark("WAIST_R_S", (0.0, sign * 0.24, 0.38)),
        f"{s}FHD": RobotLandmark("NECK_P_S", (0.08, sign * 0.05, 0.12)),
        f"{s}BHD": RobotLandmark("NECK_P_S", (-0.06, sign * 0.05, 0.11)),
        f"{s}UPA": RobotLandmark(f"{s}_SHOULDER_Y_S", (-0.03, sign * 0.05, -0.17)),
        f"{s}ELB": RobotLandmark(f"{s}_SHOULDER_Y_S", (0.0, sign * 0.05, -0.305)),
        f"{s}FRM": RobotLandmark(f"{s}_ELBOW_P_S", (0.0, sign * 0.04, -0.12)),
        f"{s}WRA": RobotLandmark(f"{s}_ELBOW_Y_S", (0.03, 0.0, 0.0)),
        f"{s}WRB": RobotLandmark(f"{s}_ELBOW_Y_S", (-0.03, 0.0, 0.0)),
        f"{s}FIN": RobotLandmark(f"{s}_WRIST_Y_S", (0.0, 0.0, -0.12)),
        f"{s}THI": RobotLandmark(f"{s}_HIP_Y_S", (0.02, sign * 0.08, -0.20)),
        f"{s}KNE": RobotLandmark(f"{s}_HIP_Y_S", (0.0, sign * 0.06, -0.389)),
        f"{s}TIB": RobotLandmark(f"{s}_KNEE_S", (0.02, sign * 0.06, -0.18)),
        f"{s}ANK": RobotLandmark(f"{s}_KNEE_S", (0.04, sign * 0.05, -0.357)),
        f"{s}HEE": RobotLandmark(f"{s}_ANKLE_P_S", (-0.08, 0.0, -0.07)),
        f"{s}TOE": RobotLandmark(f"{s}_ANKLE_P_S", (0.13, 0.0, -0.055)),
    }


JVRC1_LANDMARKS: dict[str, RobotLandmark] = {
    "C7": RobotLandmark("WAIST_R_S", (-0.08, 0.0, 0.42)),
    "T10": RobotLandmark("WAIST_R_S", (-0.12, 0.0, 0.20)),
    "CLAV": RobotLandmark("WAIST_R_S", (0.08, 0.0, 0.36)),
    "STRN": RobotLandmark("WAIST_R_S", (0.13, 0.0, 0.20)),
    "RBAK": RobotLandmark("WAIST_R_S", (-0.12, -0.08, 0.30)),
    **_sided("R", -1.0),
    **_sided("L", 1.0),
}
"""The Plug-in-Gait-like set of `exobench human synth` (Vicon's names) on JVRC-1."""
