"""exobench's cache folder: converted meshes, solved motions.

Outside the source tree, in ``$EXOBENCH_CACHE_DIR`` or ``$XDG_CACHE_HOME/exobench`` (default
``~/.cache/exobench``).
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Callable
from pathlib import Path


def cache_dir() -> Path:
    """The folder holding exobench's cached files (created on demand by its users)."""
    if "EXOBENCH_CACHE_DIR" in os.environ:
        return Path(os.environ["EXOBENCH_CACHE_DIR"])
    return Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "exobench"


def write_cache_file(path: Path, write: Callable[[Path], object]) -> None:
    """Write a cached file whole or not at all: into a temporary file beside it, then renamed.

    Processes filling the cache at once (parallel conditions, validation workers) never read a
    half-written file.

    Args:
        path: The cached file.
        write: Writes the content to the path it is given.
    """
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=f"{path.suffix}.tmp")
    os.close(fd)
    try:
        write(Path(tmp))
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.remove(tmp)
        raise
