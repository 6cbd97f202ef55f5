"""Run directories, written atomically: a failed run leaves nothing that looks finished.

Files are written into a hidden sibling folder ``.DIR.partial-XXXX``; only when the run succeeds
is it renamed to ``DIR``. On any exception (Ctrl-C, and SIGTERM, which the command line turns
into the same) the partial folder is removed, and so are the parent folders the run created.

Every run directory carries a marker file (`MARKER`). ``--overwrite`` replaces only a folder that
has it, and never the current folder, a folder above it, or one that holds the run's inputs:
a user's folder of recordings is never a run directory, whatever ``--out`` says.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import BaseModel

from exobench.errors import RunDirectoryError

MARKER = ".exobench-run"
"""The file every run directory holds: what ``--overwrite`` may replace."""


def check_new_run_directory(
    target: Path, overwrite: bool = False, inputs: Sequence[Path] = ()
) -> None:
    """Fail early, before any work, if ``target`` cannot become a run directory.

    Args:
        target: The folder to create.
        overwrite: Whether an existing run directory there may be replaced.
        inputs: The run's input files and folders: ``target`` must not hold any of them.

    Raises:
        RunDirectoryError: If it exists (and ``overwrite`` is false, or it is not a run
            directory exobench wrote, or it is the current folder or one above it, or it holds
            one of ``inputs``) or its parent is not a folder.
    """
    try:
        _check_new_run_directory(target, overwrite, inputs)
    except OSError as error:
        raise RunDirectoryError(
            f"cannot use {target} as a run directory: {error.strerror or error}",
            hint="choose a shorter or simpler --out",
        ) from None


def _check_new_run_directory(target: Path, overwrite: bool, inputs: Sequence[Path]) -> None:
    resolved = target.resolve()
    for item in inputs:
        path = Path(item).resolve()
        if path == resolved or resolved in path.parents:
            raise RunDirectoryError(
                f"output folder {target} holds the run's input {item}",
                hint="choose an --out outside the folders of the inputs",
            )
    if target.exists() and not overwrite:
        raise RunDirectoryError(
            f"output folder {target} exists already",
            hint="choose another --out or pass --overwrite",
        )
    if target.exists() and not target.is_dir():
        raise RunDirectoryError(
            f"{target} exists and is not a folder", hint="give --out a folder's path, new or a run"
        )
    if target.exists():
        here = Path.cwd().resolve()
        if resolved == here or resolved in here.parents:
            raise RunDirectoryError(
                f"--overwrite would replace {target}, the current folder or one above it",
                hint="give --out a new folder below the current one",
            )
        if not (resolved / MARKER).is_file():
            raise RunDirectoryError(
                f"--overwrite replaces only a run directory exobench wrote; {target} is not one "
                f"(no {MARKER} file)",
                hint="choose another --out, or move that folder away yourself",
            )
    parent = resolved.parent
    if parent.exists() and not parent.is_dir():
        raise RunDirectoryError(f"cannot create {target}: {parent} is not a folder")
    existing = next((p for p in (parent, *parent.parents) if p.exists()), None)
    if existing is not None and not os.access(existing, os.W_OK | os.X_OK):
        raise RunDirectoryError(
            f"cannot create {target}: {existing} is not writable",
            hint="choose an --out in a folder you can write to",
        )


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
    created = [p for p in (parent, *parent.parents) if not p.exists()]
    try:
        parent.mkdir(parents=True, exist_ok=True)
        partial = Path(tempfile.mkdtemp(prefix=f".{target.name}.partial-", dir=parent))
    except OSError as error:
        _remove_empty(created)
        raise RunDirectoryError(
            f"cannot create {target}: {error.strerror or error}",
            hint="choose an --out in a folder you can write to",
        ) from None
    try:
        (partial / MARKER).write_text('{"exobench": "run directory"}\n', encoding="utf-8")
        yield partial
    except BaseException:
        shutil.rmtree(partial, ignore_errors=True)
        _remove_empty(created)
        raise
    if target.exists():
        shutil.rmtree(target)
    partial.rename(target)


def _remove_empty(folders: list[Path]) -> None:
    """Remove the folders a failed run created, innermost first, where they are still empty."""
    for folder in folders:
        try:
            folder.rmdir()
        except OSError:
            return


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
