"""`load_geometry`: the robot description's visual or collision geometry, as Pinocchio reads it."""

from __future__ import annotations

import warnings

import pinocchio as pin

from exobench.errors import RobotModelError
from exobench.robot.model import RobotModel


def load_geometry(robot: RobotModel, kind: pin.GeometryType) -> pin.GeometryModel:
    """The URDF's ``VISUAL`` or ``COLLISION`` geometry, meshes resolved in the package folders.

    Raises:
        RobotModelError: If the URDF has none of that kind.
    """
    folders = robot.description.package_dirs.values()
    # A package:// path resolves against the package's parent; a plain one against the folder.
    dirs = [str(p.parent) for p in folders] + [str(p) for p in folders]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        # By keyword: given by position, the folders are taken for a geometry model to fill.
        geometry = pin.buildGeomFromUrdf(
            robot.pinocchio, str(robot.urdf_path), kind, package_dirs=dirs
        )
    if geometry.ngeoms == 0:
        element = "collision" if kind == pin.GeometryType.COLLISION else "visual"
        raise RobotModelError(
            f"{robot.description.name}'s URDF has no {element} geometry",
            hint=f"this needs <{element}> elements in the URDF",
        )
    return geometry
