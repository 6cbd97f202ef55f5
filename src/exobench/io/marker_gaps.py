"""Marker gaps: find the runs of missing frames, fill the short ones, report the long ones."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.interpolate import CubicSpline

from exobench.errors import MarkerGapError
from exobench.io.marker_data import MarkerData


@dataclass(frozen=True)
class MarkerGap:
    """A run of consecutive frames in which one marker is missing.

    Attributes:
        marker: The marker's name.
        first_frame: Index of the first missing frame.
        n_frames: Length of the run [frames].
        duration_s: Length of the run [s].
    """

    marker: str
    first_frame: int
    n_frames: int
    duration_s: float

    def describe(self) -> str:
        """One line such as ``"LASI: 12 frames (0.120 s) from frame 340"``."""
        return (
            f"{self.marker}: {self.n_frames} frames ({self.duration_s:.3f} s) "
            f"from frame {self.first_frame}"
        )


@dataclass(frozen=True)
class GapFillResult:
    """Markers after filling, and what was and was not filled."""

    markers: MarkerData
    filled: tuple[MarkerGap, ...]
    unfilled: tuple[MarkerGap, ...]


def _runs(missing: NDArray[np.bool_]) -> list[tuple[int, int]]:
    """(start, length) of each run of True values."""
    padded: NDArray[np.bool_] = np.concatenate([[False], missing, [False]])
    edges = np.flatnonzero(np.diff(padded.astype(int)))
    return [
        (int(start), int(stop - start)) for start, stop in zip(edges[::2], edges[1::2], strict=True)
    ]


def find_marker_gaps(markers: MarkerData) -> list[MarkerGap]:
    """Every run of frames in which a marker has a NaN coordinate, marker by marker."""
    missing = np.asarray(np.isnan(markers.positions_m).any(axis=2))
    gaps = []
    for column, name in enumerate(markers.names):
        for start, length in _runs(missing[:, column]):
            gaps.append(MarkerGap(name, start, length, length / markers.rate_hz))
    return gaps


def fill_marker_gaps(markers: MarkerData, max_gap_s: float = 0.1) -> GapFillResult:
    """Fill gaps up to `max_gap_s` by cubic-spline interpolation of the seen frames.

    Gaps at the start or the end of the trial (no frame to interpolate from on one side) and
    gaps longer than `max_gap_s` are left as NaN and reported in `unfilled`. The default of
    0.1 s follows common practice (a spline through a longer gap invents motion).

    Args:
        markers: The trial.
        max_gap_s: Longest gap to fill [s].
    """
    positions = np.array(markers.positions_m)
    missing = np.asarray(np.isnan(positions).any(axis=2))
    filled: list[MarkerGap] = []
    unfilled: list[MarkerGap] = []
    frames = np.arange(markers.n_frames)
    for column, name in enumerate(markers.names):
        seen = ~missing[:, column]
        runs = _runs(missing[:, column])
        if not runs:
            continue
        spline = CubicSpline(frames[seen], positions[seen, column, :]) if seen.sum() >= 4 else None
        for start, length in runs:
            gap = MarkerGap(name, start, length, length / markers.rate_hz)
            inside = start > 0 and start + length < markers.n_frames
            if spline is not None and inside and gap.duration_s <= max_gap_s + 1e-12:
                positions[start : start + length, column, :] = spline(
                    frames[start : start + length]
                )
                filled.append(gap)
            else:
                unfilled.append(gap)
    return GapFillResult(markers.with_positions(positions), tuple(filled), tuple(unfilled))


def require_complete(result: GapFillResult, markers: list[str] | tuple[str, ...]) -> None:
    """Raise if any of the named markers still has a gap after filling.

    Raises:
        MarkerGapError: Lists the gaps left (up to five).
    """
    left = [gap for gap in result.unfilled if gap.marker in markers]
    if left:
        listed = "; ".join(gap.describe() for gap in left[:5])
        more = f" and {len(left) - 5} more" if len(left) > 5 else ""
        raise MarkerGapError(
            f"{len(left)} marker gap(s) too long to fill: {listed}{more}",
            hint="raise the gap limit, drop these markers from the fit, or cut the trial",
        )
