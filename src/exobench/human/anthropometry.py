"""Body segment inertial parameters: Dumas, Chèze & Verriest (2007), by sex.

Dumas R., Chèze L., Verriest J.-P. (2007) "Adjustments to McConville et al. and Young et al.
body segment inertial parameters", J. Biomech. 40(3):543–553. Each segment's mass is a fraction
of the body mass; its centre of mass and its radii of gyration (products included, signed) are
fractions of the segment's length, in the segment's ISB frame (x anterior, y superior, z right;
origin at the proximal joint, for the torso at the lower neck joint). Values are the paper's for
the right side; the left side is its mirror image (z negated).

Segment lengths when only the stature is known come from the Drillis–Contini proportions
(Winter, "Biomechanics and Motor Control of Human Movement", 4th ed., Fig. 4.1), with the joint
centres Dumas uses: L5/S1 above the hip centres, C7/T1 at the neck's base.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

Sex = Literal["male", "female"]


@dataclass(frozen=True)
class SegmentInertiaTable:
    """One segment's parameters relative to body mass and segment length.

    Attributes:
        mass_fraction: Segment mass / body mass.
        com: Centre of mass / segment length, ISB frame (x, y, z), right side.
        radii: Radii of gyration / segment length: (xx, yy, zz, xy, xz, yz); a negative
            product radius stands for a negative product of inertia (the paper's "i").
    """

    mass_fraction: float
    com: tuple[float, float, float]
    radii: tuple[float, float, float, float, float, float]


DUMAS_2007: dict[Sex, dict[str, SegmentInertiaTable]] = {
    "male": {
        "head": SegmentInertiaTable(
            0.067, (-0.062, 0.555, 0.001), (0.31, 0.25, 0.33, -0.09, -0.02, 0.03)
        ),
        "torso": SegmentInertiaTable(
            0.333, (-0.036, -0.420, -0.002), (0.27, 0.25, 0.28, 0.18, 0.02, -0.04)
        ),
        "pelvis": SegmentInertiaTable(
            0.142, (0.028, -0.280, -0.006), (1.01, 1.06, 0.95, -0.25, -0.12, -0.08)
        ),
        "upper_arm": SegmentInertiaTable(
            0.024, (0.017, -0.452, -0.026), (0.31, 0.14, 0.32, 0.06, 0.05, 0.02)
        ),
        "forearm": SegmentInertiaTable(
            0.017, (0.010, -0.417, 0.014), (0.28, 0.11, 0.27, 0.03, 0.02, -0.08)
        ),
        "hand": SegmentInertiaTable(
            0.006, (0.035, -0.357, 0.032), (0.26, 0.16, 0.24, 0.09, 0.07, -0.08)
        ),
        "thigh": SegmentInertiaTable(
            0.123, (-0.041, -0.429, 0.033), (0.29, 0.15, 0.30, 0.07, -0.02, -0.07)
        ),
        "shank": SegmentInertiaTable(
            0.048, (-0.048, -0.410, 0.007), (0.28, 0.10, 0.28, -0.04, -0.02, 0.05)
        ),
        "foot": SegmentInertiaTable(
            0.012, (0.436, -0.025, -0.007), (0.11, 0.25, 0.25, 0.09, -0.06, 0.0)
        ),
    },
    "female": {
        "head": SegmentInertiaTable(
            0.067, (-0.070, 0.597, 0.0), (0.32, 0.27, 0.34, -0.06, 0.01, -0.01)
        ),
        "torso": SegmentInertiaTable(
            0.304, (-0.016, -0.436, -0.006), (0.29, 0.27, 0.29, 0.22, 0.05, -0.05)
        ),
        "pelvis": SegmentInertiaTable(
            0.146, (-0.009, -0.232, 0.002), (0.91, 1.00, 0.79, -0.34, -0.01, -0.01)
        ),
        "upper_arm": SegmentInertiaTable(
            0.022, (-0.073, -0.454, -0.028), (0.33, 0.17, 0.33, 0.03, -0.05, -0.14)
        ),
        "forearm": SegmentInertiaTable(
            0.013, (0.021, -0.411, 0.019), (0.26, 0.14, 0.25, 0.10, 0.04, -0.13)
        ),
        "hand": SegmentInertiaTable(
            0.005, (0.033, -0.327, 0.021), (0.27, 0.18, 0.25, 0.12, 0.10, -0.12)
        ),
        "thigh": SegmentInertiaTable(
            0.146, (-0.077, -0.377, 0.009), (0.31, 0.19, 0.32, 0.07, -0.02, -0.07)
        ),
        "shank": SegmentInertiaTable(
            0.045, (-0.049, -0.404, 0.031), (0.28, 0.10, 0.28, 0.02, 0.01, 0.06)
        ),
        "foot": SegmentInertiaTable(
            0.010, (0.443, 0.044, -0.025), (0.12, 0.25, 0.25, -0.07, 0.05, -0.03)
        ),
    },
}

# Drillis–Contini proportions of stature (Winter Fig. 4.1) and the joint centres built on them.
HIP_HEIGHT = 0.530  # greater trochanter ≈ hip joint centre
KNEE_HEIGHT = 0.285
ANKLE_HEIGHT = 0.039
SHOULDER_HEIGHT = 0.818  # acromion
UPPER_ARM = 0.186
FOREARM = 0.146
HAND_TO_KNUCKLES = 0.045  # wrist to the 2nd–5th metacarpal heads (Dumas's hand length)
FOOT_ANKLE_TO_TOES = 0.095  # ankle centre to the metatarsal heads (Dumas's foot length)
PELVIS = 0.055  # hip-centre midpoint to L5/S1
NECK_BASE_HEIGHT = 0.835  # C7/T1, a little above the acromia
HEAD_AND_NECK = 0.165  # C7/T1 to the vertex
SHOULDER_HALF_WIDTH = 0.100  # shoulder centre from the mid-sagittal plane
HIP_HALF_WIDTH = 0.050  # hip centre from the mid-sagittal plane


@dataclass(frozen=True)
class BodyDimensions:
    """Segment lengths [m] between the joint centres of the skeletal model.

    Attributes:
        height_m: Stature [m].
        mass_kg: Body mass [kg].
        sex: Which Dumas table to use.
        pelvis_m: Hip-centre midpoint to L5/S1.
        torso_m: L5/S1 to C7/T1.
        head_m: C7/T1 to the vertex.
        upper_arm_m: Shoulder to elbow centre.
        forearm_m: Elbow to wrist centre.
        hand_m: Wrist centre to the knuckles.
        thigh_m: Hip to knee centre.
        shank_m: Knee to ankle centre.
        foot_m: Ankle centre to the metatarsal heads.
        ankle_height_m: Ankle centre above the sole.
        hip_half_width_m: Hip centre from the mid-sagittal plane.
        shoulder_half_width_m: Shoulder centre from the mid-sagittal plane.
        shoulder_drop_m: Shoulder centre below C7/T1.
    """

    height_m: float
    mass_kg: float
    sex: Sex
    pelvis_m: float
    torso_m: float
    head_m: float
    upper_arm_m: float
    forearm_m: float
    hand_m: float
    thigh_m: float
    shank_m: float
    foot_m: float
    ankle_height_m: float
    hip_half_width_m: float
    shoulder_half_width_m: float
    shoulder_drop_m: float


STERNOCLAVICULAR_FORWARD = 0.025
"""The sternoclavicular joint ahead of C7/T1, as a fraction of stature (the jugular notch)."""
STERNOCLAVICULAR_LATERAL = 0.012
"""The sternoclavicular joint from the mid-sagittal plane, as a fraction of stature."""


def sternoclavicular_offset_m(d: BodyDimensions, sign: float) -> NDArray[np.float64]:
    """The sternoclavicular joint relative to C7/T1 (x anterior, y left, z up) [m].

    At the shoulder centres' height, so that the clavicle (to the shoulder centre) lies level in
    the neutral pose. `sign` is +1 for the left side, −1 for the right.
    """
    h = d.height_m
    return np.array(
        [STERNOCLAVICULAR_FORWARD * h, sign * STERNOCLAVICULAR_LATERAL * h, -d.shoulder_drop_m]
    )


def dimensions_from_height(height_m: float, mass_kg: float, sex: Sex) -> BodyDimensions:
    """Segment lengths in proportion to stature (Drillis–Contini)."""
    h = height_m
    return BodyDimensions(
        height_m=h,
        mass_kg=mass_kg,
        sex=sex,
        pelvis_m=PELVIS * h,
        torso_m=(NECK_BASE_HEIGHT - HIP_HEIGHT - PELVIS) * h,
        head_m=HEAD_AND_NECK * h,
        upper_arm_m=UPPER_ARM * h,
        forearm_m=FOREARM * h,
        hand_m=HAND_TO_KNUCKLES * h,
        thigh_m=(HIP_HEIGHT - KNEE_HEIGHT) * h,
        shank_m=(KNEE_HEIGHT - ANKLE_HEIGHT) * h,
        foot_m=FOOT_ANKLE_TO_TOES * h,
        ankle_height_m=ANKLE_HEIGHT * h,
        hip_half_width_m=HIP_HALF_WIDTH * h,
        shoulder_half_width_m=SHOULDER_HALF_WIDTH * h,
        shoulder_drop_m=(NECK_BASE_HEIGHT - SHOULDER_HEIGHT) * h,
    )


def segment_mass_fractions(sex: Sex) -> dict[str, float]:
    """Mass fractions, normalized so that the whole body (both sides) sums to exactly 1.

    The paper's rounded fractions sum to 1.002 (male) and 0.999 (female).
    """
    table = DUMAS_2007[sex]
    bilateral = ("upper_arm", "forearm", "hand", "thigh", "shank", "foot")
    total = sum(t.mass_fraction * (2 if name in bilateral else 1) for name, t in table.items())
    return {name: t.mass_fraction / total for name, t in table.items()}


# ISB segment axes (x anterior, y superior, z right) to the model's (x anterior, y left, z up).
ISB_TO_MODEL: NDArray[np.float64] = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])


def _signed_square(r: float) -> float:
    """r·|r|: a negative radius stands for a negative product of inertia (the paper's "i")."""
    return float(r * abs(r))


def segment_inertia(
    name: str, sex: Sex, mass_kg: float, length_m: float, left: bool
) -> tuple[float, NDArray[np.float64], NDArray[np.float64]]:
    """Mass [kg], centre of mass [m] and inertia tensor at the CoM [kg·m²], model axes.

    The centre of mass is relative to the segment's proximal joint (the lower neck joint for the
    torso, as Dumas defines it), in the model's axes (x anterior, y left, z up).
    """
    table = DUMAS_2007[sex][name]
    mass = segment_mass_fractions(sex)[name] * mass_kg
    com = np.array(table.com) * length_m
    xx, yy, zz, xy, xz, yz = table.radii
    tensor = (
        mass
        * length_m**2
        * np.array(
            [
                [_signed_square(xx), _signed_square(xy), _signed_square(xz)],
                [_signed_square(xy), _signed_square(yy), _signed_square(yz)],
                [_signed_square(xz), _signed_square(yz), _signed_square(zz)],
            ]
        )
    )
    if left:
        mirror = np.diag([1.0, 1.0, -1.0])
        com = mirror @ com
        tensor = mirror @ tensor @ mirror
    com_model = ISB_TO_MODEL @ com
    tensor_model = ISB_TO_MODEL @ tensor @ ISB_TO_MODEL.T
    return mass, com_model, tensor_model


def dimensions_from_marker_distances(
    height_m: float,
    mass_kg: float,
    sex: Sex,
    distances_m: dict[str, float],
) -> BodyDimensions:
    """Segment lengths from measured distances, the rest in proportion to stature.

    Args:
        height_m: Stature [m].
        mass_kg: Body mass [kg].
        sex: Which Dumas table.
        distances_m: Any of the `BodyDimensions` length fields (``"thigh_m"``, ...) measured on
            the subject; fields not given keep their stature-based value.
    """
    base = dimensions_from_height(height_m, mass_kg, sex)
    values = {**base.__dict__}
    for key, value in distances_m.items():
        if key not in values or key in ("height_m", "mass_kg", "sex"):
            raise KeyError(key)
        values[key] = float(value)
    return BodyDimensions(**values)
