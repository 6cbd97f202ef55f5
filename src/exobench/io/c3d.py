"""C3D files through ezc3d: markers, analog channels and force plates, converted to SI units."""

from __future__ import annotations

import unicodedata
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from exobench.errors import DataFileError
from exobench.io.analog_data import AnalogData, unit_to_si
from exobench.io.force_plate import ForcePlateData
from exobench.io.input_file import require_input_file
from exobench.io.marker_data import MarkerData
from exobench.io.plausibility import (
    check_finite_or_missing,
    check_marker_extent,
    check_marker_speed,
)

# POINT groups that hold model outputs (joint angles, forces, ...) rather than positions.
_MODEL_OUTPUT_GROUPS = ("ANGLES", "FORCES", "MOMENTS", "POWERS")


@dataclass(frozen=True)
class C3dRecording:
    """What a C3D file holds, in SI units.

    Attributes:
        path: The file read.
        markers: The marker trajectories (model outputs excluded).
        analogs: The analog channels (EMG in volts, force-plate channels, ...).
        force_plates: The force plates, with forces, moments and centres of pressure.
        model_outputs: Points that are model outputs (angles, forces, moments, powers), by
            name, as (frames x 3) arrays in the file's units (`model_output_units`).
        model_output_units: The unit of each model output.
    """

    path: Path
    markers: MarkerData
    analogs: AnalogData
    force_plates: tuple[ForcePlateData, ...]
    model_outputs: dict[str, NDArray[np.float64]] = field(default_factory=dict)
    model_output_units: dict[str, str] = field(default_factory=dict)


def _text(value: Any) -> str:
    """A C3D string parameter as clean text (C3D strings are Latin-1 at best)."""
    text = str(value)
    return text.encode("utf-8", "surrogateescape").decode("latin-1").strip()


def _labels(group: dict[str, Any], count: int, stem: str) -> list[str]:
    """All labels of a group (LABELS, LABELS2, ...), completed with generic names."""
    labels: list[str] = []
    for key in ["LABELS", *[f"LABELS{i}" for i in range(2, 10)]]:
        if key in group:
            labels.extend(_text(v) for v in group[key]["value"])
    labels = labels[:count]
    labels += [f"{stem}{i + 1}" for i in range(len(labels), count)]
    # Names must be unique to address channels; repeat names get a suffix.
    seen: dict[str, int] = {}
    unique: list[str] = []
    for label in labels:
        label = label or f"{stem}{len(unique) + 1}"
        if label in seen:
            seen[label] += 1
            label = f"{label}_{seen[label]}"
        else:
            seen[label] = 0
        unique.append(label)
    return unique


def _garbled(label: str) -> bool:
    """Whether a label holds what no software writes.

    That is control characters, or the Latin-1 symbols (U+0080 to U+00BF) that inverted ASCII
    bytes become.
    """
    return any(unicodedata.category(c).startswith("C") or "\x80" <= c <= "\xbf" for c in label)


def check_labels(path: Path, labels: list[str], what: str) -> None:
    """Labels that are text, not bytes of a damaged parameter section.

    Raises:
        DataFileError: Naming the first garbled label.
    """
    bad = next((label for label in labels if _garbled(label)), None)
    if bad is not None:
        raise DataFileError(
            f"{path}: the {what} label {bad!r} is garbled (the parameter section is damaged)",
            hint="copy or export the recording again",
        )


def _parameter(group: dict[str, Any], key: str, default: Any) -> Any:
    return group[key]["value"] if key in group else default


def check_c3d_size(path: Path) -> None:
    """The file holds as many frames as its own header declares (before ezc3d reads it).

    ezc3d reads a cut file up to where it ends and adjusts the header it returns to match, so the
    declaration is read from the file's first block: the first and last frame (words 4–5), the
    points and analog samples per frame (words 2–3), the scale factor whose sign gives the
    storage (word 7–8: negative for 4-byte floats, else 2-byte integers) and the first data block
    (word 9), in the byte order the parameter section names (84 Intel, 86 MIPS; 85, DEC, is left
    to ezc3d).

    Raises:
        DataFileError: If the file ends before its last declared frame.
    """
    import struct

    data = path.read_bytes()
    if len(data) < 512 or data[1] != 0x50:
        return  # not C3D: ezc3d says so
    parameters = (data[0] - 1) * 512
    if parameters + 4 > len(data):
        raise DataFileError(f"{path} ends before its parameter section", hint="the file is cut")
    order = {84: "<", 86: ">"}.get(data[parameters + 3])
    if order is None:
        return
    points, analogs, first, last = struct.unpack(f"{order}4H", data[2:10])
    scale = struct.unpack(f"{order}f", data[12:16])[0]
    start = struct.unpack(f"{order}H", data[16:18])[0]
    frames = last - first + 1
    if frames <= 0 or start == 0 or not np.isfinite(scale):
        return
    width = 4 if scale < 0 else 2
    needed = (start - 1) * 512 + frames * (4 * points + analogs) * width
    if len(data) < needed:
        present = max((len(data) - (start - 1) * 512) // max((4 * points + analogs) * width, 1), 0)
        raise DataFileError(
            f"{path} holds about {present} of the {frames} frames its header declares "
            f"({len(data)} of {needed} bytes)",
            hint="the file is truncated; copy or export it again",
        )


def read_c3d(path: Path | str) -> C3dRecording:
    """Read a C3D file.

    Marker positions are converted from POINT:UNITS to metres, and points whose residual is
    negative (the C3D mark of an invalid sample) become NaN. Analog channels are converted from
    ANALOG:UNITS to SI (mV to V, N·mm to N·m, ...). Force plates are read through ezc3d's
    platform extraction (calibration matrix, corners and origin applied).

    Args:
        path: The C3D file.

    Raises:
        DataFileError: The file is missing, truncated or not a C3D file.
    """
    import ezc3d

    path = Path(path)
    require_input_file(path, "C3D file")
    check_c3d_size(path)
    try:
        c3d = ezc3d.c3d(str(path), extract_forceplat_data=True)
    except Exception as exc:  # ezc3d raises bare RuntimeError/IOError on broken files
        raise DataFileError(
            f"cannot read {path} as C3D ({' '.join(str(exc).split()) or type(exc).__name__})",
            hint="the file is truncated or not a C3D file; export it again",
        ) from exc
    parameters = c3d["parameters"]
    data = c3d["data"]
    header = c3d["header"]
    point_group = parameters["POINT"]

    point_rate = float(header["points"]["frame_rate"])
    points = np.asarray(data["points"], dtype=float)
    n_points, n_frames = points.shape[1], points.shape[2]
    labels = _labels(point_group, n_points, "point")
    check_labels(path, labels, "point")
    declared = int(header["points"]["last_frame"]) - int(header["points"]["first_frame"]) + 1
    if n_frames < declared:
        raise DataFileError(
            f"{path} holds {n_frames} of the {declared} frames its header declares",
            hint="the file is truncated; copy or export it again",
        )
    point_unit = _text(_parameter(point_group, "UNITS", ["mm"])[0])
    scale, si_unit = unit_to_si(point_unit)
    if n_points and si_unit != "m":
        raise DataFileError(
            f"{path}: POINT:UNITS '{point_unit}' is not a length unit",
            hint="the parameter section is garbled, or the file is not a marker recording",
        )
    if n_points and not point_rate > 0:
        raise DataFileError(
            f"{path}: the point rate is {point_rate} Hz", hint="the header is garbled"
        )
    positions = np.transpose(points[:3], (2, 1, 0)) * scale
    residuals = data.get("meta_points", {}).get("residuals")
    if residuals is not None and np.size(residuals):
        invalid = np.asarray(residuals)[0].T < 0
        positions[invalid] = np.nan

    model_names: set[str] = set()
    for group_name in _MODEL_OUTPUT_GROUPS:
        model_names.update(_text(v) for v in _parameter(point_group, group_name, []))
    unit_keys = {
        "ANGLES": "ANGLE_UNITS",
        "FORCES": "FORCE_UNITS",
        "MOMENTS": "MOMENT_UNITS",
        "POWERS": "POWER_UNITS",
    }
    output_units: dict[str, str] = {}
    for group_name, unit_key in unit_keys.items():
        unit = _text(_parameter(point_group, unit_key, [""])[0])
        for name in _parameter(point_group, group_name, []):
            output_units[_text(name)] = unit
    marker_columns = [i for i, name in enumerate(labels) if name not in model_names]
    check_finite_or_missing(
        path,
        positions[:, marker_columns, :],
        "the marker data",
        [f"{labels[i]} {a}" for i in marker_columns for a in "xyz"],
    )
    check_marker_extent(path, positions[:, marker_columns, :], point_unit)
    if point_rate > 0:
        check_marker_speed(
            path,
            tuple(labels[i] for i in marker_columns),
            positions[:, marker_columns, :],
            point_rate,
        )
    first_frame = int(header["points"]["first_frame"])
    first_time = first_frame / point_rate if point_rate > 0 else 0.0
    markers = MarkerData(
        tuple(labels[i] for i in marker_columns),
        positions[:, marker_columns, :],
        point_rate if point_rate > 0 else 1.0,
        first_time,
    )
    model_outputs = {
        labels[i]: np.transpose(points[:3, i, :])
        for i in range(n_points)
        if labels[i] in model_names
    }

    analog_group = parameters["ANALOG"]
    analog_values = np.asarray(data["analogs"], dtype=float)
    n_channels = analog_values.shape[1] if analog_values.ndim == 3 else 0
    analog_rate = float(header["analogs"]["frame_rate"]) or point_rate or 1.0
    channel_names = _labels(analog_group, n_channels, "analog")
    raw_units = [_text(u) for u in _parameter(analog_group, "UNITS", [])]
    raw_units += [""] * (n_channels - len(raw_units))
    conversions = [unit_to_si(unit) for unit in raw_units[:n_channels]]
    factors = np.array([factor for factor, _ in conversions])
    units = tuple(unit for _, unit in conversions)
    values = analog_values[0].T * factors[None, :] if n_channels else np.zeros((0, 0))
    analogs = AnalogData(tuple(channel_names), values, analog_rate, units, first_time)

    plates = []
    for platform in data.get("platform", []):
        length = unit_to_si(_text(platform["unit_position"]))[0]
        moment = unit_to_si(_text(platform["unit_moment"]))[0]
        plates.append(
            ForcePlateData(
                force_N=np.asarray(platform["force"], dtype=float).T,
                moment_Nm=np.asarray(platform["moment"], dtype=float).T * moment,
                center_of_pressure_m=np.asarray(platform["center_of_pressure"], dtype=float).T
                * length,
                free_moment_Nm=np.asarray(platform["Tz"], dtype=float).T * moment,
                corners_m=np.asarray(platform["corners"], dtype=float).T * length,
                rate_hz=analog_rate,
            )
        )
    return C3dRecording(path, markers, analogs, tuple(plates), model_outputs, output_units)


def write_c3d(path: Path | str, markers: MarkerData, analogs: AnalogData | None = None) -> None:
    """Write markers (in millimetres, as most software expects) and analog channels to C3D.

    Args:
        path: The file to write.
        markers: Marker trajectories [m]; NaN samples are written as invalid (residual −1).
        analogs: Analog channels; their rate must be an integer multiple of the marker rate.

    Raises:
        DataFileError: The analog rate is not a multiple of the marker rate, or the sample counts
            do not match.
    """
    import ezc3d

    c3d = ezc3d.c3d()
    c3d["parameters"]["POINT"]["RATE"]["value"] = [markers.rate_hz]
    c3d["parameters"]["POINT"]["LABELS"]["value"] = list(markers.names)
    c3d["parameters"]["POINT"]["UNITS"]["value"] = ["mm"]
    points = np.ones((4, len(markers.names), markers.n_frames))
    points[:3] = np.transpose(markers.positions_m * 1000.0, (2, 1, 0))
    residuals = np.zeros((1, len(markers.names), markers.n_frames))
    residuals[0][np.isnan(points[0])] = -1.0
    c3d["data"]["points"] = points
    c3d["data"]["meta_points"] = {"residuals": residuals}
    if analogs is not None and analogs.names:
        ratio = analogs.rate_hz / markers.rate_hz
        if abs(ratio - round(ratio)) > 1e-9 or analogs.n_samples != round(ratio) * markers.n_frames:
            raise DataFileError(
                f"analog rate {analogs.rate_hz} Hz and {analogs.n_samples} samples do not fit "
                f"{markers.n_frames} frames at {markers.rate_hz} Hz",
                hint="a C3D needs an integer number of analog samples per frame",
            )
        c3d["parameters"]["ANALOG"]["RATE"]["value"] = [analogs.rate_hz]
        c3d["parameters"]["ANALOG"]["LABELS"]["value"] = list(analogs.names)
        c3d["parameters"]["ANALOG"]["UNITS"]["value"] = list(analogs.units)
        c3d["data"]["analogs"] = analogs.values.T[None, :, :]
    c3d.write(str(path))
