"""The exception hierarchy: every error exobench raises on purpose derives from `ExobenchError`.

Each exception carries a one-line message that names the problem and, through `hint`, what to do
about it. The CLI prints ``error: <message> (<hint>)`` and exits with code 2.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable


class ExobenchError(Exception):
    """Root of all exobench errors.

    Args:
        message: What went wrong, in one line.
        hint: What the user can do about it, in one line (optional).
    """

    def __init__(self, message: str, hint: str | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.hint = hint

    def __str__(self) -> str:
        return self.one_line()

    def one_line(self) -> str:
        """The message and the hint on one line, as the CLI prints them."""
        text = " ".join(self.message.split())
        if self.hint:
            text += f" ({' '.join(self.hint.split())})"
        return text


class ConfigError(ExobenchError):
    """A configuration file or option is malformed, has unknown keys or invalid values."""


class InvalidParameterError(ConfigError):
    """A numeric parameter is out of its valid range (a negative mass, a zero time step, ...)."""


class RobotModelError(ExobenchError):
    """The robot description cannot be loaded or is inconsistent."""


class URDFNotFoundError(RobotModelError):
    """The URDF file does not exist."""


class MeshNotFoundError(RobotModelError):
    """A mesh referenced by the URDF cannot be found."""


class UnknownJointError(RobotModelError):
    """A joint name is not in the robot model."""


class UnknownFrameError(RobotModelError):
    """A frame or link name is not in the robot model."""


class SimulationError(ExobenchError):
    """The simulation diverged or could not be built."""


class RunDirectoryError(ExobenchError):
    """A run directory cannot be written (exists already, not writable, ...)."""


class DataFileError(ExobenchError):
    """A recording (C3D, TRC, OpenSim table, EMG CSV) is missing, truncated or garbled."""


class ChannelNotFoundError(DataFileError):
    """A marker, EMG channel or table column asked for is not in the recording."""


class ForcePlateMismatchError(DataFileError):
    """Force plates that do not fit their trial (they miss part of it, or do not carry the body)."""


class MarkerGapError(DataFileError):
    """Markers have gaps (NaN) too long to fill by interpolation."""


class SignalError(ExobenchError):
    """A signal cannot be processed as asked (a sampling rate too low for the band, ...)."""


class HumanModelError(ExobenchError):
    """The human skeletal model cannot be built or fitted (missing markers, bad dimensions)."""


class IdentificationError(ExobenchError):
    """The EMG-to-torque gains cannot be identified (no no-device trial, degenerate data)."""


class RetargetError(ExobenchError):
    """A human motion cannot be put on the robot (unmapped markers, a failed identification)."""


class MarkerMapError(RetargetError, ConfigError):
    """A marker map names a marker or landmark that cannot be placed on the robot."""


class OptionalDependencyError(ExobenchError):
    """An optional part is asked for but its extra is not installed (OpenSim, ...)."""


class ClusterError(ExobenchError):
    """The Ray cluster a campaign runs on cannot be reached or started."""


class OpenSimError(ExobenchError):
    """An OpenSim tool (IK, ID) failed or wrote no result."""


def format_choices(names: list[str] | tuple[str, ...], limit: int = 12) -> str:
    """Format a list of valid names for an error message, shortened past ``limit`` entries.

    Args:
        names: The valid names.
        limit: How many names to show before eliding the rest.

    Returns:
        A comma-separated list, e.g. ``"a, b, c, ... (40 in all)"``.
    """
    shown = ", ".join(names[:limit])
    if len(names) > limit:
        shown += f", ... ({len(names)} in all)"
    return shown


def repeated_names(names: Iterable[str]) -> list[str]:
    """The names given more than once, sorted (for a message saying which)."""
    counts = Counter(names)
    return sorted(name for name, count in counts.items() if count > 1)
