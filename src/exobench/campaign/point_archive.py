"""A run directory as bytes: how a point's results travel from a Ray worker to the driver.

The worker runs its evaluation in a folder of its own machine and sends the folder back as an
uncompressed tar; only the driver writes into the campaign's folder, so a cluster needs no shared
file system and a point is unpacked, atomically, by one process.
"""

from __future__ import annotations

import io
import tarfile
from pathlib import Path

from exobench.errors import RunDirectoryError


def pack_folder(folder: Path) -> bytes:
    """The files under ``folder`` as a tar archive, names relative to it, in sorted order."""
    buffer = io.BytesIO()
    with tarfile.open(fileobj=buffer, mode="w") as archive:
        for path in sorted(folder.rglob("*")):
            archive.add(path, arcname=path.relative_to(folder).as_posix(), recursive=False)
    return buffer.getvalue()


def unpack_folder(data: bytes, folder: Path) -> None:
    """Unpack `pack_folder`'s bytes into the existing, empty ``folder``.

    Raises:
        RunDirectoryError: If the bytes are not such an archive, or would write outside it.
    """
    try:
        with tarfile.open(fileobj=io.BytesIO(data), mode="r:") as archive:
            # The "data" filter refuses absolute names, links out of the folder, devices.
            archive.extractall(folder, filter="data")
    except (tarfile.TarError, OSError) as error:
        raise RunDirectoryError(
            f"a point's results could not be unpacked into {folder}: {error}",
            hint="run the campaign again; the point will be run anew",
        ) from None
