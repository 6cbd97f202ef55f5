"""Settings of the EMG processing chain (METHOD.md Chapter 2, step 3)."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from exobench.io.config_file import StrictConfig


class EmgSettings(StrictConfig):
    """How raw surface EMG becomes a muscle activity.

    The defaults are the thesis's (band-pass 20–400 Hz, 100 ms integration, normalization by the
    maximum). The band-pass is a Butterworth filter of `filter_order` per edge (so a band-pass of
    twice that order) run forward and backward: zero phase, magnitude response squared. Powerline
    hum, when `powerline_hz` is set, is removed before the band-pass: by default fitted and
    subtracted (`exobench.human.powerline`), or by zero-phase IIR notches, which ring for about
    `notch_quality / (π f)` at each end of the record.
    """

    band_low_hz: float = Field(20.0, gt=0, description="band-pass lower cut-off [Hz]")
    band_high_hz: float = Field(400.0, gt=0, description="band-pass upper cut-off [Hz]")
    filter_order: int = Field(4, ge=1, le=8, description="Butterworth order per band edge")
    window_s: float = Field(0.1, gt=0, description="integration window of the IEMG [s]")
    powerline_hz: float | None = Field(
        None, gt=0, description="mains frequency whose hum to remove [Hz] (50 or 60), or none"
    )
    powerline_harmonics: int = Field(
        3, ge=1, description="how many harmonics of the hum to remove (the fundamental counts)"
    )
    powerline_removal: Literal["fit", "notch"] = Field(
        "fit",
        description="fit and subtract sinusoids (no ringing at the ends) or IIR notch filters",
    )
    powerline_block_s: float = Field(
        2.0, gt=0, description="length of the blocks the hum is fitted in (removal 'fit') [s]"
    )
    notch_quality: float = Field(30.0, gt=0, description="quality factor of each notch")
    normalization: Literal["trials_max", "mvc"] = Field(
        "trials_max", description="divide by the maximum over the trials or over an MVC trial"
    )
    remove_noise_floor: bool = Field(
        True,
        description="subtract the rest trial's level in quadrature (when the session has one)",
    )
    clip_fraction_limit: float = Field(
        0.001, ge=0, description="fraction of samples at the rail above which a channel is clipped"
    )
    bad_channels: Literal["error", "warn"] = Field(
        "error",
        description="a clipped, saturated or dead channel stops the analysis (error) or is only "
        "reported (warn)",
    )

    @model_validator(mode="after")
    def _band_in_order(self) -> EmgSettings:
        if self.band_low_hz >= self.band_high_hz:
            raise ValueError("band_low_hz must be below band_high_hz")
        return self
