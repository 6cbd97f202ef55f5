"""Where the markers of a Plug-in-Gait-like set sit on the model's segments.

Positions are in each segment's frame (x anterior, y left, z up in the neutral pose; origin at
the segment's proximal joint centre), as fractions of stature or of the segment's length. They
are generic: `calibrate_marker_placements` (inverse_kinematics.py) moves them to where a
subject's markers really are.
"""

from __future__ import annotations

import numpy as np

from exobench.human.anthropometry import BodyDimensions, sternoclavicular_offset_m

MarkerPlacements = dict[str, tuple[str, tuple[float, float, float]]]


def default_marker_placements(d: BodyDimensions) -> MarkerPlacements:
    """The Plug-in-Gait-like marker set on a body of dimensions `d` (names as Vicon's)."""
    h = d.height_m
    placements: MarkerPlacements = {
        "C7": ("torso", (-0.035 * h, 0.0, d.torso_m + 0.005 * h)),
        "T10": ("torso", (-0.055 * h, 0.0, 0.45 * d.torso_m)),
        "CLAV": ("torso", (0.035 * h, 0.0, d.torso_m - 0.02 * h)),
        "STRN": ("torso", (0.075 * h, 0.0, 0.45 * d.torso_m)),
        "RBAK": ("torso", (-0.055 * h, -0.045 * h, 0.7 * d.torso_m)),
    }
    for side, sign in (("R", -1.0), ("L", 1.0)):
        s = side.lower()
        placements.update(
            {
                f"{side}ASI": ("pelvis", (0.035 * h, sign * 0.07 * h, 0.03 * h)),
                f"{side}PSI": ("pelvis", (-0.06 * h, sign * 0.025 * h, 0.05 * h)),
                # The acromion, on the shoulder girdle (frame at the sternoclavicular joint).
                f"{side}SHO": (
                    f"shoulder_girdle_{s}",
                    tuple(
                        np.array([0.0, sign * (d.shoulder_half_width_m + 0.01 * h), -0.005 * h])
                        - sternoclavicular_offset_m(d, sign)
                    ),
                ),
                f"{side}FHD": ("head", (0.06 * h, sign * 0.03 * h, 0.12 * h)),
                f"{side}BHD": ("head", (-0.04 * h, sign * 0.03 * h, 0.11 * h)),
                f"{side}UPA": (
                    f"upper_arm_{s}",
                    (-0.015 * h, sign * 0.025 * h, -0.55 * d.upper_arm_m),
                ),
                f"{side}ELB": (f"upper_arm_{s}", (0.0, sign * 0.02 * h, -d.upper_arm_m)),
                f"{side}FRM": (f"forearm_{s}", (0.0, sign * 0.025 * h, -0.5 * d.forearm_m)),
                f"{side}WRA": (f"forearm_{s}", (0.015 * h, 0.0, -d.forearm_m)),
                f"{side}WRB": (f"forearm_{s}", (-0.015 * h, 0.0, -d.forearm_m)),
                f"{side}FIN": (f"hand_{s}", (0.0, 0.0, -d.hand_m - 0.005 * h)),
                f"{side}THI": (f"thigh_{s}", (0.01 * h, sign * 0.05 * h, -0.55 * d.thigh_m)),
                f"{side}KNE": (f"thigh_{s}", (0.0, sign * 0.03 * h, -d.thigh_m)),
                f"{side}TIB": (f"shank_{s}", (0.0, sign * 0.035 * h, -0.5 * d.shank_m)),
                f"{side}ANK": (f"shank_{s}", (0.0, sign * 0.025 * h, -d.shank_m)),
                f"{side}HEE": (f"foot_{s}", (-0.035 * h, 0.0, -0.03 * h)),
                f"{side}TOE": (f"foot_{s}", (d.foot_m, 0.0, -0.02 * h)),
            }
        )
    return placements
