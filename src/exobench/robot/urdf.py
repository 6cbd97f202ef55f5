"""Reading the parts of a URDF that Pinocchio does not keep: mesh files and their placements."""

from __future__ import annotations

import math
import os
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from exobench.errors import (
    MeshNotFoundError,
    RobotModelError,
    URDFNotFoundError,
    format_choices,
    repeated_names,
)


@dataclass(frozen=True)
class LinkMesh:
    """One mesh of a link, as the URDF places it.

    Attributes:
        link: The link name.
        role: ``"visual"`` or ``"collision"``.
        path: The resolved mesh file.
        uri: The filename as written in the URDF.
        origin: 4x4 placement of the mesh in the link frame.
        scale: Per-axis scale of the mesh.
    """

    link: str
    role: str
    path: Path
    uri: str
    origin: NDArray[np.float64]
    scale: tuple[float, float, float]


def rpy_to_matrix(roll: float, pitch: float, yaw: float) -> NDArray[np.float64]:
    """Rotation matrix of URDF roll-pitch-yaw angles, ``R = Rz(yaw) Ry(pitch) Rx(roll)``.

    Args:
        roll: Rotation about x [rad].
        pitch: Rotation about y [rad].
        yaw: Rotation about z [rad].

    Returns:
        The 3x3 rotation matrix.
    """
    cr, sr = np.cos(roll), np.sin(roll)
    cp, sp = np.cos(pitch), np.sin(pitch)
    cy, sy = np.cos(yaw), np.sin(yaw)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return np.asarray(rz @ ry @ rx, dtype=np.float64)


def origin_matrix(element: ET.Element | None) -> NDArray[np.float64]:
    """The 4x4 transform of a URDF ``<origin xyz rpy>`` element (identity when absent)."""
    transform = np.eye(4)
    if element is None:
        return transform
    xyz = [float(v) for v in element.get("xyz", "0 0 0").split()]
    rpy = [float(v) for v in element.get("rpy", "0 0 0").split()]
    transform[:3, :3] = rpy_to_matrix(*rpy)
    transform[:3, 3] = xyz
    return transform


def parse_urdf(path: Path) -> ET.Element:
    """Parse a URDF file.

    Args:
        path: The URDF file.

    Returns:
        The ``<robot>`` root element.

    Raises:
        URDFNotFoundError: If the file does not exist.
        RobotModelError: If it is not a URDF.
    """
    if path.is_dir():
        raise RobotModelError(f"URDF {path} is a folder, not a file", hint="give the .urdf file")
    if not path.is_file():
        raise URDFNotFoundError(
            f"URDF not found: {path}",
            hint="pass an existing file with --urdf, or omit it to use the bundled JVRC-1",
        )
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as error:
        raise RobotModelError(f"{path} is not valid XML: {error}") from None
    if root.tag != "robot":
        raise RobotModelError(f"{path} is not a URDF: its root element is <{root.tag}>")
    _check_numbers(root, path)
    _check_tree(root, path)
    return root


def _check_tree(root: ET.Element, path: Path) -> None:
    """Links and joints have unique names, and the joints join the links into one tree.

    Checked before Pinocchio reads the file: its parser only says the model is not valid.
    """
    for owner in ("link", "joint"):
        names = [element.get("name", "") for element in root.findall(owner)]
        repeated = repeated_names(names)
        if repeated:
            raise RobotModelError(
                f"{path}: {owner} {format_choices(repeated)} is defined twice",
                hint=f"give every {owner} its own name",
            )
    links = {element.get("name", "") for element in root.findall("link")}
    parents: dict[str, str] = {}
    for joint in root.findall("joint"):
        name = joint.get("name", "?")
        child = ""
        for end in ("parent", "child"):
            element = joint.find(end)
            link = element.get("link") if element is not None else None
            child = str(link)
            if link not in links:
                raise RobotModelError(
                    f"{path}: joint '{name}' has {end} link '{link}', which the file does not "
                    "define",
                    hint=f'define <link name="{link}"> or fix the joint\'s <{end} link>',
                )
        if child in parents:
            raise RobotModelError(
                f"{path}: link '{child}' is the child of joints '{parents[child]}' and '{name}'",
                hint="a URDF is a tree: every link has at most one parent joint",
            )
        parents[child] = name
    roots = sorted(links - set(parents))
    if len(roots) != 1:
        raise RobotModelError(
            f"{path}: the links form {len(roots)} trees (roots: {format_choices(roots)}), not one",
            hint="join every link to the robot with a joint",
        )


_NUMBERS = {
    "mass": ("value",),
    "inertia": ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"),
    "limit": ("lower", "upper", "effort", "velocity"),
}
"""The URDF elements whose attributes must be finite numbers (where they are given)."""


def _check_numbers(root: ET.Element, path: Path) -> None:
    """Every link's mass and inertia and every joint's limits are finite numbers.

    Checked before Pinocchio reads the file: its parser prints errors of its own for a ``nan``
    and then loads the link without its mass.
    """
    for owner in ("link", "joint"):
        for element in root.iter(owner):
            name = element.get("name", "?")
            for tag, attributes in _NUMBERS.items():
                for child in element.iter(tag):
                    for attribute in attributes:
                        text = child.get(attribute)
                        if text is None:
                            continue
                        try:
                            value = float(text)
                        except ValueError:
                            value = math.nan
                        if not math.isfinite(value):
                            raise RobotModelError(
                                f"{path}: {owner} '{name}' has <{tag} {attribute}=\"{text}\">",
                                hint=f"give {tag} {attribute} as a finite number",
                            )
                        if tag == "limit" and attribute in ("effort", "velocity") and value < 0:
                            raise RobotModelError(
                                f"{path}: {owner} '{name}' has <limit {attribute}=\"{text}\">, "
                                "a negative limit",
                                hint=f"give limit {attribute} as a number ≥ 0",
                            )


def resolve_mesh_uri(uri: str, urdf_path: Path, package_dirs: dict[str, Path]) -> Path:
    """Resolve a URDF mesh filename (``package://``, ``file://`` or relative) to a file.

    ``package://NAME/rest`` is looked up in ``package_dirs``, then in ``ROS_PACKAGE_PATH``, then in
    the folders above the URDF (a folder called NAME).

    Args:
        uri: The filename attribute.
        urdf_path: The URDF, for relative paths.
        package_dirs: Known package folders.

    Returns:
        The existing mesh file.

    Raises:
        MeshNotFoundError: If no candidate exists.
    """
    candidates: list[Path] = []
    if uri.startswith("package://"):
        package, _, rest = uri[len("package://") :].partition("/")
        if package in package_dirs:
            candidates.append(Path(package_dirs[package]) / rest)
        for entry in os.environ.get("ROS_PACKAGE_PATH", "").split(os.pathsep):
            if entry:
                candidates.append(Path(entry) / package / rest)
        for parent in urdf_path.resolve().parents:
            if parent.name == package:
                candidates.append(parent / rest)
    elif uri.startswith("file://"):
        candidates.append(Path(uri[len("file://") :]))
    else:
        path = Path(uri)
        candidates.append(path if path.is_absolute() else urdf_path.parent / path)
    for candidate in candidates:
        if candidate.is_file():
            return candidate
    tried = ", ".join(str(c) for c in candidates) or "nowhere (unknown package)"
    raise MeshNotFoundError(
        f"mesh '{uri}' of {urdf_path.name} not found; tried {tried}",
        hint="install the package that ships the meshes or set ROS_PACKAGE_PATH",
    )


def read_link_meshes(
    root: ET.Element, urdf_path: Path, package_dirs: dict[str, Path]
) -> tuple[LinkMesh, ...]:
    """All visual and collision meshes of a URDF, resolved to files that exist.

    Args:
        root: The parsed ``<robot>`` element.
        urdf_path: The URDF file.
        package_dirs: Known package folders.

    Returns:
        The meshes in document order.

    Raises:
        MeshNotFoundError: If a mesh file is missing.
    """
    meshes = []
    for link in root.iter("link"):
        for role in ("visual", "collision"):
            for element in link.iter(role):
                mesh = element.find("geometry/mesh")
                if mesh is None:
                    continue
                uri = mesh.get("filename", "")
                scale = tuple(float(s) for s in mesh.get("scale", "1 1 1").split())
                meshes.append(
                    LinkMesh(
                        link=link.get("name", ""),
                        role=role,
                        path=resolve_mesh_uri(uri, urdf_path, package_dirs),
                        uri=uri,
                        origin=origin_matrix(element.find("origin")),
                        scale=(scale[0], scale[1], scale[2]),
                    )
                )
    return tuple(meshes)


def read_link_masses(root: ET.Element) -> dict[str, float]:
    """Mass of every link that has an ``<inertial>`` element [kg], in document order."""
    masses = {}
    for link in root.iter("link"):
        mass = link.find("inertial/mass")
        if mass is not None:
            masses[link.get("name", "")] = float(mass.get("value", "0"))
    return masses
