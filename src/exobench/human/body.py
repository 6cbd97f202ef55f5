"""The human skeletal model: Dumas 2007 segments on a 30-DoF Pinocchio tree with an L5/S1 joint.

Axes of the model and of the laboratory: x anterior, y left, z up (as the robot's). In the
neutral pose the subject stands upright, arms hanging, facing +x. Every joint is a revolute
joint whose positive direction is the anatomical one named first in its name (``hip_flexion``
positive flexes the hip); the pelvis is placed by three translations and three rotations
(yaw, then tilt about y, then list about x), so that the configuration is a plain vector that
bounded least squares can work on.

`HumanModel` is immutable: a Pinocchio model and the names that matter. Loads and devices are
added as point masses by `HumanModel.with_point_masses`, which returns a new model.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from exobench.errors import HumanModelError, format_choices
from exobench.human.anthropometry import BodyDimensions, segment_inertia, sternoclavicular_offset_m
from exobench.human.marker_placement import default_marker_placements

X = np.array([1.0, 0.0, 0.0])
Y = np.array([0.0, 1.0, 0.0])
Z = np.array([0.0, 0.0, 1.0])

GRAVITY_MPS2 = 9.81
LUMBAR_FLEXION = "lumbar_flexion"
L5S1_FRAME = "L5S1"


@dataclass(frozen=True)
class HumanPointMass:
    """A mass carried by the body (a load in the hands, a worn device).

    Attributes:
        name: Its name.
        segment: The body segment carrying it (`HumanModel.segments`).
        mass_kg: Its mass [kg].
        offset_m: Its position in the segment's frame [m].
    """

    name: str
    segment: str
    mass_kg: float
    offset_m: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class HumanModel:
    """The skeletal model of one subject.

    Attributes:
        model: The Pinocchio model (40 DoF, plain vector configuration).
        dimensions: The segment lengths and body mass it was built from.
        segments: Segment name → the Pinocchio joint that carries it.
        markers: Marker names (frames of the model).
        point_masses: The masses added to the body.
    """

    model: pin.Model
    dimensions: BodyDimensions
    segments: dict[str, int]
    markers: tuple[str, ...]
    point_masses: tuple[HumanPointMass, ...] = field(default=())

    @property
    def coordinate_names(self) -> tuple[str, ...]:
        """The coordinate (joint) names, in configuration order."""
        return tuple(self.model.names[1:])

    def coordinate_index(self, name: str) -> int:
        """Index of a coordinate in q.

        Raises:
            HumanModelError: No such coordinate.
        """
        try:
            return self.coordinate_names.index(name)
        except ValueError:
            raise HumanModelError(
                f"the human model has no coordinate {name!r}",
                hint=f"coordinates: {format_choices(list(self.coordinate_names), limit=40)}",
            ) from None

    def frame_id(self, name: str) -> int:
        """Id of a frame (marker, segment or joint centre).

        Raises:
            HumanModelError: No such frame.
        """
        if not self.model.existFrame(name):
            raise HumanModelError(f"the human model has no frame {name!r}")
        return int(self.model.getFrameId(name))

    def neutral(self) -> NDArray[np.float64]:
        """The upright configuration with the pelvis on the floor's origin."""
        q = np.zeros(self.model.nq)
        d = self.dimensions
        q[self.coordinate_index("pelvis_tz")] = d.ankle_height_m + d.shank_m + d.thigh_m
        return q

    def total_mass_kg(self) -> float:
        """Mass of the body and everything it carries [kg]."""
        return float(sum(inertia.mass for inertia in self.model.inertias))

    def with_point_masses(
        self, masses: list[HumanPointMass] | tuple[HumanPointMass, ...]
    ) -> HumanModel:
        """A new model carrying these masses as well (the original is left unchanged)."""
        model = self.model.copy()
        for mass in masses:
            if mass.segment not in self.segments:
                raise HumanModelError(
                    f"point mass {mass.name!r} is on unknown segment {mass.segment!r}",
                    hint=f"segments: {format_choices(sorted(self.segments), limit=30)}",
                )
            if mass.mass_kg < 0:
                raise HumanModelError(f"point mass {mass.name!r} has a negative mass")
            joint = self.segments[mass.segment]
            placement = model.frames[model.getFrameId(f"segment_{mass.segment}")].placement
            local = placement.act(np.asarray(mass.offset_m, dtype=float))
            model.appendBodyToJoint(
                joint, pin.Inertia(mass.mass_kg, local, np.zeros((3, 3))), pin.SE3.Identity()
            )
            model.addFrame(
                pin.Frame(
                    f"mass_{mass.name}",
                    joint,
                    model.frames[model.getFrameId(f"segment_{mass.segment}")].parentFrame,
                    pin.SE3(np.eye(3), local),
                    pin.FrameType.OP_FRAME,
                )
            )
        return HumanModel(
            model, self.dimensions, self.segments, self.markers, (*self.point_masses, *masses)
        )


def load_and_device_masses(
    human: HumanModel, load_kg: float, device: HumanPointMass | None = None
) -> list[HumanPointMass]:
    """The load (half at each grip, on the hand segments) and the worn device as point masses."""
    hand = human.dimensions.hand_m
    masses = [
        HumanPointMass("load_r", "hand_r", load_kg / 2, (0.0, 0.0, -hand)),
        HumanPointMass("load_l", "hand_l", load_kg / 2, (0.0, 0.0, -hand)),
    ]
    if device is not None:
        masses.append(device)
    return masses


def with_load_and_device(
    human: HumanModel,
    load_kg: float,
    device: HumanPointMass | None = None,
) -> HumanModel:
    """The model holding `load_kg` in its hands (half at each grip) and wearing `device`."""
    return human.with_point_masses(load_and_device_masses(human, load_kg, device))


def _revolute(axis: NDArray[np.float64]) -> pin.JointModel:
    return pin.JointModelRevoluteUnaligned(np.asarray(axis, dtype=float))


def _limits(model: pin.Model, joint: int, low_deg: float, high_deg: float) -> None:
    index = model.joints[joint].idx_q
    model.lowerPositionLimit[index] = np.deg2rad(low_deg)
    model.upperPositionLimit[index] = np.deg2rad(high_deg)


def build_human_model(
    dimensions: BodyDimensions,
    marker_placements: dict[str, tuple[str, tuple[float, float, float]]] | None = None,
) -> HumanModel:
    """Build the skeletal model of a subject.

    Args:
        dimensions: Segment lengths, body mass and sex (`dimensions_from_height` or
            `dimensions_from_markers`).
        marker_placements: Marker name → (segment, position in the segment's frame [m]); the
            Plug-in-Gait-like defaults scaled to the subject when omitted.

    Returns:
        The model, its coordinates in the order pelvis (6), lumbar (3), neck (3), then per side
        the shoulder girdle (elevation, protraction), shoulder (3), elbow, forearm rotation,
        wrist (flexion, deviation), hip (3), knee, ankle.
    """
    d = dimensions
    if d.height_m <= 0 or d.mass_kg <= 0:
        raise HumanModelError(
            f"the subject needs a positive height and mass (got {d.height_m} m, {d.mass_kg} kg)"
        )
    model = pin.Model()
    model.name = "human"
    model.gravity = pin.Motion(np.array([0.0, 0.0, -GRAVITY_MPS2]), np.zeros(3))
    segments: dict[str, int] = {}
    limits: list[tuple[int, float, float]] = []

    def add(
        parent: int,
        joint: pin.JointModel,
        placement: NDArray[np.float64],
        name: str,
        low: float,
        high: float,
    ) -> int:
        index = int(model.addJoint(parent, joint, pin.SE3(np.eye(3), np.asarray(placement)), name))
        limits.append((index, low, high))
        return index

    def body(
        joint: int,
        segment: str,
        length: float,
        origin: NDArray[np.float64],
        left: bool = False,
        table: str | None = None,
    ) -> None:
        mass, com, tensor = segment_inertia(table or segment, d.sex, d.mass_kg, length, left)
        model.appendBodyToJoint(joint, pin.Inertia(mass, origin + com, tensor), pin.SE3.Identity())
        register(joint, segment)

    def register(joint: int, segment: str) -> None:
        """Name the segment a joint carries (markers and point masses attach to it)."""
        segments[segment] = joint
        model.addFrame(
            pin.Frame(f"segment_{segment}", joint, 0, pin.SE3.Identity(), pin.FrameType.OP_FRAME)
        )

    zero = np.zeros(3)
    base = 0
    for name, joint in (
        ("pelvis_tx", pin.JointModelPX()),
        ("pelvis_ty", pin.JointModelPY()),
        ("pelvis_tz", pin.JointModelPZ()),
    ):
        base = add(base, joint, zero, name, -np.inf, np.inf)
    base = add(base, pin.JointModelRZ(), zero, "pelvis_rotation", -np.inf, np.inf)
    base = add(base, pin.JointModelRY(), zero, "pelvis_tilt", -90.0, 90.0)
    pelvis = add(base, pin.JointModelRX(), zero, "pelvis_list", -60.0, 60.0)
    # Pelvis origin: midpoint of the hip centres; L5/S1 above it.
    body(pelvis, "pelvis", d.pelvis_m, np.array([0.0, 0.0, d.pelvis_m]))
    l5s1 = np.array([0.0, 0.0, d.pelvis_m])
    lumbar = add(pelvis, _revolute(Y), l5s1, LUMBAR_FLEXION, -40.0, 100.0)
    lumbar = add(lumbar, _revolute(X), zero, "lumbar_bending", -40.0, 40.0)
    torso = add(lumbar, _revolute(Z), zero, "lumbar_rotation", -50.0, 50.0)
    model.addFrame(pin.Frame(L5S1_FRAME, torso, 0, pin.SE3.Identity(), pin.FrameType.OP_FRAME))
    neck_base = np.array([0.0, 0.0, d.torso_m])
    # Dumas's torso frame has its origin at the lower neck joint.
    body(torso, "torso", d.torso_m, neck_base)
    neck = add(torso, _revolute(Y), neck_base, "neck_flexion", -60.0, 80.0)
    neck = add(neck, _revolute(X), zero, "neck_bending", -50.0, 50.0)
    neck = add(neck, _revolute(Z), zero, "neck_rotation", -80.0, 80.0)
    body(neck, "head", d.head_m, zero)
    for side, sign in (("r", -1.0), ("l", 1.0)):
        left = side == "l"
        shoulder_at = neck_base + np.array(
            [0.0, sign * d.shoulder_half_width_m, -d.shoulder_drop_m]
        )
        # The shoulder girdle (clavicle and scapula, massless: Dumas counts them in the torso)
        # turns about the sternoclavicular joint: elevation and protraction move the shoulder
        # centre and the acromion marker, which an overhead arm needs.
        clavicle_at = neck_base + sternoclavicular_offset_m(d, sign)
        girdle = add(
            torso, _revolute(sign * X), clavicle_at, f"shoulder_elevation_{side}", -15.0, 45.0
        )
        girdle = add(
            girdle, _revolute(-sign * Z), zero, f"shoulder_protraction_{side}", -30.0, 35.0
        )
        register(girdle, f"shoulder_girdle_{side}")
        shoulder = add(
            girdle,
            _revolute(-Y),
            shoulder_at - clavicle_at,
            f"shoulder_flexion_{side}",
            -180.0,
            180.0,
        )
        shoulder = add(
            shoulder, _revolute(sign * X), zero, f"shoulder_abduction_{side}", -180.0, 180.0
        )
        shoulder = add(
            shoulder, _revolute(sign * Z), zero, f"shoulder_rotation_{side}", -180.0, 180.0
        )
        body(shoulder, f"upper_arm_{side}", d.upper_arm_m, zero, left, "upper_arm")
        elbow = add(
            shoulder,
            _revolute(-Y),
            np.array([0.0, 0.0, -d.upper_arm_m]),
            f"elbow_flexion_{side}",
            -5.0,
            150.0,
        )
        elbow = add(elbow, _revolute(sign * Z), zero, f"forearm_rotation_{side}", -90.0, 90.0)
        body(elbow, f"forearm_{side}", d.forearm_m, zero, left, "forearm")
        wrist = add(
            elbow,
            _revolute(-Y),
            np.array([0.0, 0.0, -d.forearm_m]),
            f"wrist_flexion_{side}",
            -80.0,
            80.0,
        )
        wrist = add(wrist, _revolute(sign * X), zero, f"wrist_deviation_{side}", -30.0, 40.0)
        body(wrist, f"hand_{side}", d.hand_m, zero, left, "hand")
        model.addFrame(
            pin.Frame(
                f"grip_{side}",
                wrist,
                0,
                pin.SE3(np.eye(3), np.array([0.0, 0.0, -d.hand_m])),
                pin.FrameType.OP_FRAME,
            )
        )
        hip_at = np.array([0.0, sign * d.hip_half_width_m, 0.0])
        hip = add(pelvis, _revolute(-Y), hip_at, f"hip_flexion_{side}", -40.0, 130.0)
        hip = add(hip, _revolute(-sign * X), zero, f"hip_adduction_{side}", -50.0, 40.0)
        hip = add(hip, _revolute(sign * Z), zero, f"hip_rotation_{side}", -60.0, 60.0)
        body(hip, f"thigh_{side}", d.thigh_m, zero, left, "thigh")
        knee = add(
            hip, _revolute(Y), np.array([0.0, 0.0, -d.thigh_m]), f"knee_flexion_{side}", -5.0, 150.0
        )
        body(knee, f"shank_{side}", d.shank_m, zero, left, "shank")
        ankle = add(
            knee,
            _revolute(-Y),
            np.array([0.0, 0.0, -d.shank_m]),
            f"ankle_dorsiflexion_{side}",
            -60.0,
            40.0,
        )
        # Dumas's foot axes: x from the ankle towards the toes, the length along it.
        body(ankle, f"foot_{side}", d.foot_m, zero, left, "foot")
    for joint, low, high in limits:
        _limits(model, joint, low, high)
    placements = marker_placements or default_marker_placements(d)
    for name, (segment, position) in placements.items():
        if segment not in segments:
            raise HumanModelError(f"marker {name!r} is placed on unknown segment {segment!r}")
        joint = segments[segment]
        model.addFrame(
            pin.Frame(
                name,
                joint,
                0,
                pin.SE3(np.eye(3), np.asarray(position, dtype=float)),
                pin.FrameType.OP_FRAME,
            )
        )
    return HumanModel(model, d, segments, tuple(placements))
