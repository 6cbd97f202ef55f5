"""Run directories, written atomically: a failed run leaves nothing that looks finished.

Files are written into a hidden sibling folder ``.DIR.partial-XXXX``; only when the run succeeds
is it renamed to ``DIR``. On any exception (Ctrl-C included) the partial folder is removed.
"""

from __future__ import annotations

import json
import shutil
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import BaseModel

from exobench.errors import RunDirectoryError


def check_new_run_directory(target: Path, overwrite: bool = False) -> None:
    """Fail early, before any work, if ``target`` cannot become a run directory.

    Raises:
        RunDirectoryError: If it exists (and ``overwrite`` is false) or its parent is not a folder.
    """
    if target.exists() and not overwrite:
        raise RunDirectoryError(
            f"output folder {target} exists already",
            hint="choose another --out or pass --overwrite",
        )
    if target.exists() and not target.is_dir():
        raise RunDirectoryError(f"{target} exists and is not a folder")
    parent = target.resolve().parent
    if parent.exists() and not parent.is_dir():
        raise RunDirectoryError(f"cannot create {target}: {parent} is not a folder")


@contextmanager
def run_directory(target: Path, overwrite: bool = False) -> Iterator[Path]:
    """Create a run directory atomically.

    Args:
        target: The final folder.
        overwrite: Replace an existing folder.

    Yields:
        The partial folder to write into; it becomes ``target`` when the block succeeds.
    """
    check_new_run_directory(target, overwrite)
    parent = target.resolve().parent
    parent.mkdir(parents=True, exist_ok=True)
    partial = Path(tempfile.mkdtemp(prefix=f".{target.name}.partial-", dir=parent))
    try:
        yield partial
    except BaseException:
        shutil.rmtree(partial, ignore_errors=True)
        raise
    if target.exists():
        shutil.rmtree(target)
    partial.rename(target)


def _json_default(value: Any) -> Any:
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, Path):
        return str(value)
    raise TypeError(f"cannot write {type(value).__name__} to JSON")


def write_json(path: Path, data: Any) -> None:
    """Write ``data`` as indented JSON (NumPy values converted)."""
    path.write_text(json.dumps(data, indent=2, default=_json_default) + "\n", encoding="utf-8")


def write_resolved_config(path: Path, config: BaseModel) -> None:
    """Write a config with every default filled in, as YAML that can be run again."""
    import yaml

    data = config.model_dump(mode="json")
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
