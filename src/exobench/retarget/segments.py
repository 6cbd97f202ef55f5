"""The morphing's segments: which joint placements of the robot one scale factor stretches.

A segment's scale multiplies the translations of its joints' placements (the vector from the
parent joint to the joint), so a scale of 1.08 on ``thigh`` makes both thighs 8 % longer; the
joints' axes and the links' orientations are unchanged. Left and right share a segment, as the
human model's tables do.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class MorphSegment:
    """One scaled segment.

    Attributes:
        name: The segment (``thigh``, ``trunk``, ...).
        joints: The joints whose placements it scales.
    """

    name: str
    joints: tuple[str, ...]


JVRC1_SEGMENTS: tuple[MorphSegment, ...] = (
    MorphSegment("pelvis", ("R_HIP_P", "L_HIP_P", "WAIST_Y")),
    MorphSegment("thigh", ("R_KNEE", "L_KNEE")),
    MorphSegment("shank", ("R_ANKLE_R", "L_ANKLE_R")),
    MorphSegment("trunk", ("R_SHOULDER_P", "L_SHOULDER_P", "NECK_Y")),
    MorphSegment("upper_arm", ("R_ELBOW_P", "L_ELBOW_P")),
    MorphSegment("forearm", ("R_ELBOW_Y", "L_ELBOW_Y")),
)
"""JVRC-1's segments: hip width and waist height, thigh, shank, shoulder and neck height, arms."""
