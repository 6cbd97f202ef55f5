"""`require_input_file`: an input must be a regular file, or one clear line says why not."""

from __future__ import annotations

import stat
from pathlib import Path

from exobench.errors import DataFileError, ExobenchError


def require_input_file(
    path: Path, what: str, error: type[ExobenchError] = DataFileError, hint: str | None = None
) -> None:
    """Check that ``path`` is a regular file, telling a missing one from a folder or a pipe.

    Args:
        path: The input.
        what: What it should be ("TRC file").
        error: The exception to raise.
        hint: The fix (default: check the path).

    Raises:
        ExobenchError: ``error``, naming the path and what it is instead.
    """
    try:
        mode = path.stat().st_mode
    except FileNotFoundError:
        raise error(f"{what} {path} does not exist", hint=hint or "check the path") from None
    except OSError as problem:
        raise error(
            f"{what} {path} cannot be read: {problem.strerror or problem}",
            hint=hint or "check the path and its permissions",
        ) from None
    if stat.S_ISDIR(mode):
        raise error(f"{what} {path} is a folder, not a file", hint=hint or "give the file itself")
    if not stat.S_ISREG(mode):
        raise error(
            f"{what} {path} is not a regular file (a pipe or a device)",
            hint=hint or "give a file on disk",
        )
