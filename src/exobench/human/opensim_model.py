"""The human model as an OpenSim model (`.osim`), for OpenSim's IK and ID (extra `opensim`).

Each segment of `HumanModel` becomes an OpenSim `Body` whose frame is the Pinocchio frame of the
joint carrying it (mass, centre of mass and inertia about it, all in that frame). The chain of
one-degree-of-freedom Pinocchio joints between two segments (the pelvis's three translations and
three rotations, the lumbar's flexion–bending–rotation, a hinge) becomes one `CustomJoint` with
the same axes in the same order, each driven by a coordinate of the same name; so an OpenSim
motion file and a `HumanModel` configuration are the same numbers. Markers are OpenSim markers on
the same bodies. Point masses (a load, a worn device) are welded massive bodies
(`add_point_masses`), which works on any `.osim`, not only on an exported one.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from exobench.errors import HumanModelError
from exobench.human.body import HumanModel, HumanPointMass
from exobench.io.optional_module import import_optional

TRANSLATION_RANGE_M = 10.0
"""Range given to the unbounded translations (OpenSim coordinates need a finite range) [m]."""


def import_opensim() -> Any:
    """The `opensim` module, its log at warnings only and without its `opensim.log` file.

    Raises:
        OptionalDependencyError: OpenSim is not installed.
    """
    opensim = import_optional(
        "opensim",
        "OpenSim is not installed",
        "pip install 'exobench[opensim]' (the opensim wheel, Python 3.11–3.12)",
    )
    # OpenSim logs every frame at info level and writes opensim.log in the working directory.
    opensim.Logger.setLevelString("warn")
    opensim.Logger.removeFileSink()
    return opensim


@dataclass(frozen=True)
class _Axis:
    name: str
    prismatic: bool
    axis: NDArray[np.float64]


def _joint_axis(model: pin.Model, data: pin.Data, joint: int) -> _Axis:
    """The axis of a one-degree-of-freedom joint, from its motion subspace at q = 0."""
    if model.joints[joint].nv != 1:
        raise HumanModelError(
            f"joint {model.names[joint]!r} has {model.joints[joint].nv} degrees of freedom",
            hint="the OpenSim export handles chains of one-degree-of-freedom joints",
        )
    subspace = np.asarray(data.joints[joint].S).reshape(6)
    linear, angular = subspace[:3], subspace[3:]
    prismatic = bool(np.linalg.norm(linear) > 0.5)
    axis = linear if prismatic else angular
    return _Axis(model.names[joint], prismatic, axis / np.linalg.norm(axis))


def _chains(human: HumanModel) -> list[tuple[str, str | None, list[int]]]:
    """(segment, parent segment or None for the ground, joints from the parent to it)."""
    model = human.model
    carried = {joint: segment for segment, joint in human.segments.items()}
    chains = []
    for segment, joint in sorted(human.segments.items(), key=lambda item: item[1]):
        joints = [joint]
        parent = int(model.parents[joint])
        while parent != 0 and parent not in carried:
            joints.insert(0, parent)
            parent = int(model.parents[parent])
        chains.append((segment, carried.get(parent), joints))
    return chains


def _independent_axes(axes: list[NDArray[np.float64]]) -> list[NDArray[np.float64]]:
    """Complete 0–3 rotation axes to three independent ones (OpenSim needs three)."""
    completed = list(axes)
    for candidate in np.eye(3):
        if len(completed) == 3:
            break
        trial = np.array([*completed, candidate])
        if np.linalg.matrix_rank(trial) == len(completed) + 1:
            completed.append(candidate)
    return completed


def _vector(values: Any) -> str:
    return " ".join(repr(float(v)) for v in np.asarray(values, dtype=float).reshape(-1))


def _element(
    parent: ET.Element, tag: str, text: str | None = None, **attributes: str
) -> ET.Element:
    element = ET.SubElement(parent, tag, attributes)
    if text is not None:
        element.text = text
    return element


def _offset_frame(frames: ET.Element, name: str, parent: str, translation: Any) -> None:
    frame = _element(frames, "PhysicalOffsetFrame", name=name)
    _element(frame, "socket_parent", parent)
    _element(frame, "translation", _vector(translation))
    _element(frame, "orientation", "0 0 0")


def osim_document(human: HumanModel, name: str = "exobench_human") -> ET.ElementTree:
    """The OpenSim 4 document (`.osim` XML) of `human`.

    Its point masses are merged into the segments carrying them. Written as XML rather than
    through OpenSim's API: the document needs no OpenSim to write, and the Python binding of
    `CustomJoint`'s constructor crashes in OpenSim 4.6.

    Raises:
        HumanModelError: A joint chain that one `CustomJoint` cannot represent (more than three
            rotations or translations, an offset after the first joint, a rotated placement).
    """
    model = human.model
    data = model.createData()
    pin.forwardKinematics(model, data, pin.neutral(model))
    neutral = human.neutral()
    document = ET.Element("OpenSimDocument", Version="40000")
    root = _element(document, "Model", name=name)
    _element(root, "gravity", _vector(model.gravity.linear))
    _element(root, "length_units", "meters")
    _element(root, "force_units", "N")
    _element(root, "Ground", name="ground")
    bodies = _element(_element(root, "BodySet", name="bodyset"), "objects")
    jointset = _element(_element(root, "JointSet", name="jointset"), "objects")
    for segment, parent, joints in _chains(human):
        inertia = model.inertias[joints[-1]]
        tensor = np.asarray(inertia.inertia)
        body = _element(bodies, "Body", name=segment)
        _element(body, "mass", repr(float(inertia.mass)))
        _element(body, "mass_center", _vector(inertia.lever))
        _element(
            body,
            "inertia",
            _vector(
                [tensor[0, 0], tensor[1, 1], tensor[2, 2], tensor[0, 1], tensor[0, 2], tensor[1, 2]]
            ),
        )
        for later in joints[1:]:
            if np.linalg.norm(model.jointPlacements[later].translation) > 1e-12:
                raise HumanModelError(
                    f"joint {model.names[later]!r} has an offset after the chain's first joint"
                )
        first = model.jointPlacements[joints[0]]
        if not np.allclose(first.rotation, np.eye(3)):
            raise HumanModelError(f"joint {model.names[joints[0]]!r} has a rotated placement")
        axes = [_joint_axis(model, data, joint) for joint in joints]
        rotations = [a for a in axes if not a.prismatic]
        translations = [a for a in axes if a.prismatic]
        if len(rotations) > 3 or len(translations) > 3:
            raise HumanModelError(f"segment {segment!r} has more than 3 rotations or translations")
        if any(axes.index(t) > axes.index(r) for t in translations for r in rotations):
            raise HumanModelError(f"segment {segment!r}: translations must come before rotations")
        parent_path = "/ground" if parent is None else f"/bodyset/{parent}"
        parent_name = "ground" if parent is None else parent
        joint = _element(jointset, "CustomJoint", name=f"{segment}_joint")
        _element(joint, "socket_parent_frame", f"{parent_name}_offset")
        _element(joint, "socket_child_frame", f"{segment}_offset")
        coordinates = _element(joint, "coordinates")
        # CustomJoint orders its coordinates as they first appear in the spatial transform.
        for axis in rotations + translations:
            index = model.joints[model.getJointId(axis.name)].idx_q
            bound = TRANSLATION_RANGE_M if axis.prismatic else 2 * np.pi
            low = max(float(model.lowerPositionLimit[index]), -bound)
            high = min(float(model.upperPositionLimit[index]), bound)
            coordinate = _element(coordinates, "Coordinate", name=axis.name)
            _element(coordinate, "default_value", repr(float(neutral[index])))
            _element(coordinate, "range", f"{low!r} {high!r}")
            _element(coordinate, "clamped", "false")
            _element(coordinate, "locked", "false")
        frames = _element(joint, "frames")
        _offset_frame(frames, f"{parent_name}_offset", parent_path, first.translation)
        _offset_frame(frames, f"{segment}_offset", f"/bodyset/{segment}", np.zeros(3))
        transform = _element(joint, "SpatialTransform")
        rotation_axes = _independent_axes([a.axis for a in rotations])
        translation_axes = _independent_axes([a.axis for a in translations])
        for kind, chosen, driven_axes in (
            ("rotation", rotation_axes, rotations),
            ("translation", translation_axes, translations),
        ):
            for k, vector in enumerate(chosen):
                driven = driven_axes[k] if k < len(driven_axes) else None
                axis_element = _element(transform, "TransformAxis", name=f"{kind}{k + 1}")
                _element(axis_element, "coordinates", driven.name if driven else "")
                _element(axis_element, "axis", _vector(vector))
                if driven is None:
                    function = _element(axis_element, "Constant", name="function")
                    _element(function, "value", "0")
                else:
                    function = _element(axis_element, "LinearFunction", name="function")
                    _element(function, "coefficients", "1 0")
    markers = _element(_element(root, "MarkerSet", name="markerset"), "objects")
    for marker in human.markers:
        frame = model.frames[model.getFrameId(marker)]
        segment = next(s for s, j in human.segments.items() if j == frame.parentJoint)
        element = _element(markers, "Marker", name=marker)
        _element(element, "socket_parent_frame", f"/bodyset/{segment}")
        _element(element, "location", _vector(frame.placement.translation))
        _element(element, "fixed", "false")
    tree = ET.ElementTree(document)
    ET.indent(tree)
    return tree


def write_osim(human: HumanModel, path: Path, name: str = "exobench_human") -> Path:
    """Write `human` as an OpenSim model file and return its path."""
    osim_document(human, name).write(path, encoding="UTF-8", xml_declaration=True)
    return path


def load_osim(path: Path) -> Any:
    """Load an `.osim` file as an OpenSim model.

    Raises:
        OptionalDependencyError: OpenSim is not installed.
        HumanModelError: The file is missing or OpenSim cannot read it.
    """
    osim = import_opensim()
    if not path.is_file():
        raise HumanModelError(f"OpenSim model {path} not found")
    try:
        return osim.Model(str(path))
    except RuntimeError as error:
        first = str(error).strip().splitlines()[0] if str(error).strip() else "unreadable"
        raise HumanModelError(f"OpenSim cannot read {path}: {first}") from None


def add_point_masses(osim_model: Any, masses: list[HumanPointMass]) -> Any:
    """Weld each point mass to its body (`segment` names an OpenSim body) and return the model.

    Raises:
        HumanModelError: The model has no body of that name.
    """
    osim = import_opensim()
    for mass in masses:
        if not osim_model.getBodySet().contains(mass.segment):
            raise HumanModelError(
                f"the OpenSim model has no body {mass.segment!r} for point mass {mass.name!r}",
                hint="name the hand bodies (opensim.load_bodies) and the device body",
            )
        parent = osim_model.getBodySet().get(mass.segment)
        body = osim.Body(
            f"mass_{mass.name}", mass.mass_kg, osim.Vec3(0.0), osim.Inertia(0.0, 0.0, 0.0)
        )
        osim_model.addBody(body)
        osim_model.addJoint(
            osim.WeldJoint(
                f"mass_{mass.name}_weld",
                parent,
                osim.Vec3(*mass.offset_m),
                osim.Vec3(0.0),
                body,
                osim.Vec3(0.0),
                osim.Vec3(0.0),
            )
        )
    osim_model.finalizeConnections()
    return osim_model
