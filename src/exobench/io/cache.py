"""exobench's cache folder: converted meshes, solved motions.

Outside the source tree, in ``$EXOBENCH_CACHE_DIR`` or ``$XDG_CACHE_HOME/exobench`` (default
``~/.cache/exobench``).
"""

from __future__ import annotations

import os
from pathlib import Path


def cache_dir() -> Path:
    """The folder holding exobench's cached files (created on demand by its users)."""
    if "EXOBENCH_CACHE_DIR" in os.environ:
        return Path(os.environ["EXOBENCH_CACHE_DIR"])
    return Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "exobench"
