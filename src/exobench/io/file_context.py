"""`naming_file`: an error raised while a file's data are used names that file.

Signal processing deep inside an analysis (resampling, channel lookup, filtering) knows arrays,
not where they came from; its errors would leave a user with five recordings guessing which one
is wrong. Wrapped in ``naming_file(path)``, such an error gets the file's path in front.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from exobench.errors import ExobenchError


@contextmanager
def naming_file(path: Path) -> Iterator[None]:
    """Put ``path`` in front of the message of an `ExobenchError` raised inside.

    A message that names the file already is left as it is.

    Args:
        path: The file whose data the block uses.
    """
    try:
        yield
    except ExobenchError as error:
        if path.name not in error.message:
            error.message = f"{path}: {error.message}"
        raise
