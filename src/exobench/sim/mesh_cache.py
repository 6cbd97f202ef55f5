"""Mesh conversion for MuJoCo: COLLADA (.dae) and other formats to binary STL, cached on disk.

MuJoCo reads STL, OBJ and MSH only. Converted meshes are cached in exobench's cache folder
(`exobench.io.cache.cache_dir`), keyed by the SHA-256 of the source file so that an edited mesh is
converted again.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

from exobench.errors import MeshNotFoundError
from exobench.io.cache import cache_dir, write_cache_file
from exobench.robot.mesh_file import read_mesh_file

MUJOCO_MESH_SUFFIXES = (".stl", ".obj", ".msh")


def mujoco_mesh(source: Path) -> Path:
    """A file MuJoCo can read for ``source``: the file itself, or a cached STL conversion.

    Args:
        source: A mesh file (.dae, .stl, .obj, .ply, ...).

    Returns:
        The path of an STL/OBJ/MSH file with the same geometry.

    Raises:
        MeshNotFoundError: If ``source`` does not exist.
        RobotModelError: If trimesh cannot read it.
    """
    if not source.is_file():
        raise MeshNotFoundError(f"mesh not found: {source}")
    if source.suffix.lower() in MUJOCO_MESH_SUFFIXES:
        return source
    digest = hashlib.sha256(source.read_bytes()).hexdigest()[:20]
    target = cache_dir() / "meshes" / f"{source.stem}-{digest}.stl"
    if target.is_file():
        return target
    mesh = read_mesh_file(source)
    write_cache_file(target, lambda p: mesh.export(str(p), file_type="stl"))
    return target
