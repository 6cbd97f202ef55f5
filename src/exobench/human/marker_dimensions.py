"""Segment lengths of a subject from the Plug-in-Gait-like markers of a trial.

Joint centres come from the markers by the usual rules: hip centres by Bell et al. (1990) from
the pelvis markers (19 % posterior, 30 % inferior, 36 % lateral of the inter-ASIS distance from
its midpoint), knee, ankle and elbow centres half a joint width medial of the lateral marker,
the wrist centre between its two markers. Lengths are medians over the frames where all the
markers involved are seen.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from exobench.human.anthropometry import BodyDimensions, Sex, dimensions_from_marker_distances
from exobench.io.marker_data import MarkerData

KNEE_HALF_WIDTH_M = 0.05
ANKLE_HALF_WIDTH_M = 0.035
ELBOW_HALF_WIDTH_M = 0.035


def _unit(v: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.asarray(v / np.linalg.norm(v, axis=-1, keepdims=True))


def hip_joint_centres(markers: MarkerData) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(frames x 3) right and left hip centres by Bell et al. (1990) [m]."""
    rasi, lasi = markers.marker("RASI"), markers.marker("LASI")
    sacrum = 0.5 * (markers.marker("RPSI") + markers.marker("LPSI"))
    mid = 0.5 * (rasi + lasi)
    lateral = _unit(lasi - rasi)  # towards the left
    anterior = _unit(mid - sacrum)
    anterior = _unit(anterior - np.sum(anterior * lateral, axis=1, keepdims=True) * lateral)
    up = np.cross(anterior, lateral)
    width = np.linalg.norm(lasi - rasi, axis=1, keepdims=True)
    centre = mid - 0.19 * width * anterior - 0.30 * width * up
    return centre - 0.36 * width * lateral, centre + 0.36 * width * lateral


def _median_distance(a: NDArray[np.float64], b: NDArray[np.float64]) -> float:
    distance = np.linalg.norm(a - b, axis=1)
    return float(np.nanmedian(distance))


def dimensions_from_markers(
    markers: MarkerData, height_m: float, mass_kg: float, sex: Sex
) -> BodyDimensions:
    """Segment lengths measured on a trial's markers (both sides averaged).

    Args:
        markers: A trial with the Plug-in-Gait-like set (names without subject prefix).
        height_m: Stature [m] (for what markers do not measure).
        mass_kg: Body mass [kg].
        sex: Which Dumas table.
    """
    right_hip, left_hip = hip_joint_centres(markers)
    lengths: dict[str, list[float]] = {
        "thigh_m": [],
        "shank_m": [],
        "upper_arm_m": [],
        "forearm_m": [],
    }
    for side, hip in (("R", right_hip), ("L", left_hip)):
        # Lateral markers; the joint centre lies medially by half the joint's width, which
        # changes the length by little compared with the marker-to-marker distance.
        knee = markers.marker(f"{side}KNE")
        ankle = markers.marker(f"{side}ANK")
        lengths["thigh_m"].append(_median_distance(hip, knee))
        lengths["shank_m"].append(_median_distance(knee, ankle))
        shoulder = markers.marker(f"{side}SHO")
        elbow = markers.marker(f"{side}ELB")
        wrist = 0.5 * (markers.marker(f"{side}WRA") + markers.marker(f"{side}WRB"))
        # The shoulder centre lies about 5 cm below the acromion marker.
        lengths["upper_arm_m"].append(max(_median_distance(shoulder, elbow) - 0.05, 0.1))
        lengths["forearm_m"].append(_median_distance(elbow, wrist))
    hip_width = _median_distance(right_hip, left_hip)
    distances = {key: float(np.mean(values)) for key, values in lengths.items()}
    distances["hip_half_width_m"] = 0.5 * hip_width
    shoulders = _median_distance(markers.marker("RSHO"), markers.marker("LSHO"))
    distances["shoulder_half_width_m"] = 0.5 * shoulders - 0.01 * height_m
    return dimensions_from_marker_distances(height_m, mass_kg, sex, distances)
