"""`read_mesh_file`: a robot description's mesh read by trimesh, or one line saying why not."""

from __future__ import annotations

from pathlib import Path
from typing import cast

import trimesh

from exobench.errors import RobotModelError


def read_mesh_file(path: Path | str) -> trimesh.Trimesh:
    """Read a mesh file (DAE, STL, OBJ, ...) as one triangle mesh.

    Raises:
        RobotModelError: If trimesh cannot read it (a damaged file, or not a mesh), or it holds
            no triangles.
    """
    try:
        mesh = cast(trimesh.Trimesh, trimesh.load(str(path), force="mesh"))
    except Exception as error:  # trimesh raises many kinds; all mean "unreadable"
        raise RobotModelError(
            f"cannot read mesh {path}: {' '.join(str(error).split()) or type(error).__name__}",
            hint="the file is damaged or not a mesh: restore it from the robot's description",
        ) from None
    if len(getattr(mesh, "faces", ())) == 0:
        raise RobotModelError(
            f"mesh {path} has no triangles",
            hint="the file is damaged or not a mesh: restore it from the robot's description",
        )
    return mesh
