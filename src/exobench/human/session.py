"""A human session: the subject, the trials with and without the device, and their files."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal

from pydantic import Field, field_validator, model_validator

from exobench.human.body import HumanPointMass
from exobench.human.emg_settings import EmgSettings
from exobench.io.config_file import StrictConfig, load_config, require_unique


class SubjectConfig(StrictConfig):
    """The person recorded."""

    height_m: float = Field(gt=0.5, lt=2.5, description="stature [m]")
    mass_kg: float = Field(gt=10, lt=300, description="body mass [kg]")
    sex: Literal["male", "female"] = Field(description="which Dumas 2007 table to use")
    scale_from_markers: bool = Field(
        False, description="measure segment lengths on the first trial's markers"
    )


BodyOffset = Annotated[float, Field(ge=-1.0, le=1.0)]
"""A coordinate on a body segment [m]: past a metre, it is millimetres or another frame."""


class WornDeviceConfig(StrictConfig):
    """The device as inverse dynamics sees it: a point mass on the body (METHOD.md Ch. 2.2)."""

    mass_kg: float = Field(ge=0, le=50, description="the device's mass [kg]")
    segment: str = Field("torso", description="the segment carrying it")
    offset_m: tuple[BodyOffset, BodyOffset, BodyOffset] = Field(
        (-0.15, 0.0, 0.25), description="its position in the segment's frame [m], within 1 m"
    )


class EmgSessionConfig(StrictConfig):
    """Which EMG channels are the erector spinae, and how to process them."""

    channels: tuple[str, ...] = Field(min_length=1, description="EMG channel names")
    settings: EmgSettings = Field(default_factory=EmgSettings)
    rest: str | None = Field(None, description="EMG file of the subject at rest (noise floor)")
    mvc: str | None = Field(None, description="EMG file of a maximal contraction")

    @field_validator("channels")
    @classmethod
    def _unique_channels(cls, channels: tuple[str, ...]) -> tuple[str, ...]:
        require_unique(list(channels), "EMG channel names")
        return channels


class TrialConfig(StrictConfig):
    """One recorded lift."""

    name: str = Field(
        pattern=r"^[A-Za-z0-9][A-Za-z0-9 _.+-]{0,79}$",
        description="the trial's name (letters, digits, space, _ . + -): it names output files",
    )
    load_kg: float = Field(ge=0, le=100, description="mass of the load in the hands [kg]")
    device: bool = Field(description="whether the device was worn and on")
    markers: str | None = Field(None, description="TRC or C3D file of the markers")
    kinematics: str | None = Field(
        None, description="OpenSim .mot of the model's coordinates, instead of markers"
    )
    emg: str = Field(description="CSV (or C3D) file with the EMG channels")
    force_plates: str | None = Field(None, description=".mot of the ground reaction")


class OpenSimConfig(StrictConfig):
    """Inverse kinematics and dynamics by OpenSim instead of exobench (extra `opensim`).

    Without `model`, the subject's exobench model is exported (`.osim`) and used, so the
    coordinate and body names below are already right; a model of your own needs its names.
    """

    model: str | None = Field(
        None, description=".osim model (relative to the session); the exported subject if omitted"
    )
    lumbar_coordinate: str = Field(
        "lumbar_flexion", description="the L5/S1 flexion coordinate whose moment is τ_dyn"
    )
    extension_sign: Literal[-1, 1] = Field(
        -1, description="τ_dyn = sign × the coordinate's moment (−1: flexion positive, as ours)"
    )
    trunk_angle_coordinates: tuple[str, ...] = Field(
        ("pelvis_tilt", "lumbar_flexion"),
        min_length=1,
        description="coordinates whose sum is the waist angle (for the supported window)",
    )
    load_bodies: tuple[str, str] = Field(
        ("hand_r", "hand_l"), description="bodies that each hold half of the load"
    )
    load_offset_m: tuple[float, float, float] | None = Field(
        None,
        description="where the load sits in each hand body [m]; the exported model's grip, or "
        "a given model's body origin, if omitted",
    )
    ik_accuracy: float = Field(1e-5, gt=0, description="accuracy of OpenSim's IK solver")


class HumanSessionConfig(StrictConfig):
    """The whole session (`session.yaml`). Paths are relative to the file."""

    subject: SubjectConfig
    emg: EmgSessionConfig
    device: WornDeviceConfig | None = None
    trials: tuple[TrialConfig, ...] = Field(min_length=1)
    truth: str | None = Field(None, description="JSON of the synthetic subject's truth")
    opensim: OpenSimConfig | None = Field(
        None, description="run OpenSim's IK and ID instead of exobench's (extra `opensim`)"
    )
    marker_gap_max_s: float = Field(0.1, gt=0, description="longest marker gap to fill [s]")
    kinematics_cutoff_hz: float = Field(6.0, gt=0, description="low-pass of joint angles [Hz]")
    assumption2_threshold: float = Field(
        0.15, gt=0, lt=1, description="ratio mean below which the user is judged relaxed"
    )
    force_plate_mismatch: Literal["error", "warn"] = Field(
        "error",
        description="force plates that miss part of a trial's motion or do not carry the "
        "person's weight: an error, or a warning and the trial analysed without them (no "
        "bottom-up moment)",
    )

    @model_validator(mode="after")
    def _unique_trials(self) -> HumanSessionConfig:
        # Two trials of one name would write one result over the other; two trials of one
        # recording would count one lift twice.
        require_unique([t.name for t in self.trials], "trial names")
        for kind in ("markers", "kinematics", "emg", "force_plates"):
            files = [getattr(t, kind) for t in self.trials if getattr(t, kind) is not None]
            require_unique(files, f"the trials' {kind} files")
        return self


def worn_device(session: HumanSessionConfig, trial: TrialConfig) -> HumanPointMass | None:
    """The device as a point mass when the trial wears it, else None."""
    worn = session.device
    if not trial.device or worn is None:
        return None
    return HumanPointMass("device", worn.segment, worn.mass_kg, worn.offset_m)


def load_session(path: Path) -> HumanSessionConfig:
    """Read and validate `session.yaml` (raises `ConfigError` naming the bad key)."""
    return load_config(HumanSessionConfig, path)
