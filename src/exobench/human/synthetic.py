"""A synthetic subject lifting with and without a device, with everything true known.

The subject (Dumas 2007 body, default marker placements) lifts a load by squatting or stooping:
stand, bend, grasp, lift, stand, with minimum-jerk transitions and the feet flat on the floor.
Its lumbar moment `τ_dyn` comes from the same inverse dynamics the analysis uses, on the exact
motion. With the device, a known assist profile (proportional to the trunk's bend while the
device is on, `assist_fraction` of the trial's peak moment at full bend) carries part of it; the
user's own torque is the rest, never negative.

The muscles: two erector spinae with known gains `g_i` [N·m at full activity] share the own
torque, `τ_own = g_r u_r + g_l u_l`, with a right share that differs between trials and drifts
within each (a slight twist); this left–right asymmetry is what makes the two gains separable.
Raw sEMG is `a_i u_i(t) n_i(t)` with `n_i` unit-variance Gaussian noise band-limited to
30–350 Hz, plus a white noise floor and a powerline hum at 50 Hz. Markers get Gaussian noise
and gaps; the force plate gets noise.

The truth saved beside the session: the gains per volt of IEMG (what they are for the default
processing, from the filters' frequency responses), and per trial `τ_dyn`, `τ_own`, `τ_assist`.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml
from numpy.typing import NDArray
from scipy.signal import sosfreqz

from exobench.human.anthropometry import dimensions_from_height
from exobench.human.body import (
    HumanModel,
    HumanPointMass,
    build_human_model,
    with_load_and_device,
)
from exobench.human.dynamics import lumbar_moment_top_down, root_wrench_world
from exobench.human.emg import filter_sos
from exobench.human.emg_settings import EmgSettings
from exobench.human.inverse_kinematics import MarkerFit
from exobench.human.kinematics_filter import smooth_and_differentiate
from exobench.io.analog_data import AnalogData
from exobench.io.emg_csv import write_emg_csv
from exobench.io.marker_data import MarkerData
from exobench.io.opensim_table import write_opensim_table
from exobench.io.trc import write_trc

EMG_CHANNELS = ("ES_right", "ES_left")
NOISE_BAND_HZ = (30.0, 350.0)
DEVICE_MASS_KG = 5.0
DEVICE_OFFSET_M = (-0.15, 0.0, 0.25)

# Sagittal targets at full bend [deg]: pelvis tilt, hip and knee flexion, lumbar flexion,
# shoulder flexion (the arms reach down to the load).
POSTURES_DEG = {
    "stoop": {"tilt": 45.0, "thigh": -3.0, "knee": 12.0, "lumbar": 40.0, "shoulder": 70.0},
    "squat": {"tilt": 25.0, "thigh": -75.0, "knee": 105.0, "lumbar": 25.0, "shoulder": 45.0},
}


@dataclass(frozen=True)
class SyntheticSubjectConfig:
    """What the synthetic session holds.

    Attributes:
        seed: Seed of every random draw.
        height_m: Stature [m].
        mass_kg: Body mass [kg].
        loads_kg: Loads lifted.
        styles: Lifting styles.
        gains_Nm: True gains of the right and left erector spinae [N·m at full activity].
        emg_amplitude_V: RMS of each muscle's sEMG at full activity [V].
        noise_floor_V: RMS of the white noise floor (0 to Nyquist) [V]: 5 and 6 µV, i.e.
            3.1 and 3.7 µV in the 20–400 Hz band, within the 3–5 µV baseline that Konrad's
            "ABC of EMG" (2005) accepts for surface EMG.
        hum_V: Amplitude of the 50 Hz hum [V].
        emg_rate_hz: EMG sampling rate [Hz].
        marker_rate_hz: Marker rate [Hz].
        marker_noise_m: Standard deviation of marker noise [m].
        assist_fraction: Device assist at full bend / the trial's peak moment.
        duration_s: Length of a trial [s].
        repetitions: Lifts recorded per condition (style, load, device); each has its own
            left–right share and its own noise.
        right_share: The right erector's share of the own torque, trial after trial (cycled).
    """

    seed: int = 7
    height_m: float = 1.75
    mass_kg: float = 75.0
    loads_kg: tuple[float, ...] = (5.0, 10.0)
    styles: tuple[str, ...] = ("squat", "stoop")
    gains_Nm: tuple[float, float] = (160.0, 140.0)
    emg_amplitude_V: tuple[float, float] = (8e-4, 6e-4)
    noise_floor_V: tuple[float, float] = (5e-6, 6e-6)
    hum_V: float = 5e-5
    emg_rate_hz: float = 2000.0
    marker_rate_hz: float = 100.0
    marker_noise_m: float = 0.002
    assist_fraction: float = 0.9
    duration_s: float = 5.0
    repetitions: int = 1
    right_share: tuple[float, ...] = field(default=(0.80, 0.45, 0.22, 0.60, 0.70, 0.35, 0.28, 0.65))


def minimum_jerk(s: NDArray[np.float64]) -> NDArray[np.float64]:
    """The minimum-jerk blend 10s³ − 15s⁴ + 6s⁵ of s ∈ [0, 1]."""
    s = np.clip(s, 0.0, 1.0)
    return np.asarray(10 * s**3 - 15 * s**4 + 6 * s**5)


def bend_profile(times_s: NDArray[np.float64], duration_s: float) -> NDArray[np.float64]:
    """0 upright → 1 bent → 0 upright: bend, grasp, lift (fractions of the trial)."""
    t = times_s / duration_s
    down = minimum_jerk((t - 0.10) / 0.28)
    up = minimum_jerk((t - 0.48) / 0.32)
    return np.asarray(down - up)


def lift_configuration(
    human: HumanModel, style: str, bend: NDArray[np.float64]
) -> NDArray[np.float64]:
    """(frames x nq) configurations of a lift with the feet flat at the origin."""
    import pinocchio as pin

    target = POSTURES_DEG[style]
    names = human.coordinate_names
    frames = len(bend)
    q = np.tile(human.neutral(), (frames, 1))
    tilt = np.deg2rad(target["tilt"]) * bend
    thigh = np.deg2rad(target["thigh"]) * bend
    knee = np.deg2rad(target["knee"]) * bend
    hip = tilt - thigh  # thigh pitch = tilt − hip flexion
    ankle = tilt - hip + knee  # foot pitch 0: tilt − hip + knee − ankle = 0
    q[:, names.index("pelvis_tilt")] = tilt
    q[:, names.index("lumbar_flexion")] = np.deg2rad(target["lumbar"]) * bend
    q[:, names.index("neck_flexion")] = -0.3 * np.deg2rad(target["lumbar"]) * bend
    for side in ("r", "l"):
        q[:, names.index(f"hip_flexion_{side}")] = hip
        q[:, names.index(f"knee_flexion_{side}")] = knee
        q[:, names.index(f"ankle_dorsiflexion_{side}")] = ankle
        q[:, names.index(f"shoulder_flexion_{side}")] = np.deg2rad(target["shoulder"]) * bend
        q[:, names.index(f"elbow_flexion_{side}")] = np.deg2rad(15.0)
    # Place the pelvis so that the ankles stay where they are upright.
    data = human.model.createData()
    ankle_frame = human.model.getFrameId("RANK")
    pin.framesForwardKinematics(human.model, data, human.neutral())
    home = data.oMf[ankle_frame].translation.copy()
    for frame in range(frames):
        pin.framesForwardKinematics(human.model, data, q[frame])
        shift = home - data.oMf[ankle_frame].translation
        q[frame, names.index("pelvis_tx")] += shift[0]
        q[frame, names.index("pelvis_tz")] += shift[2]
    return q


def band_limited_noise(
    rng: np.random.Generator, samples: int, rate_hz: float, band_hz: tuple[float, float]
) -> NDArray[np.float64]:
    """Unit-variance Gaussian noise with a flat spectrum inside `band_hz` (FFT synthesis)."""
    frequencies = np.fft.rfftfreq(samples, 1.0 / rate_hz)
    inside = (frequencies >= band_hz[0]) & (frequencies <= band_hz[1])
    spectrum = np.zeros(frequencies.size, dtype=complex)
    spectrum[inside] = rng.normal(size=inside.sum()) + 1j * rng.normal(size=inside.sum())
    noise = np.fft.irfft(spectrum, n=samples)
    return np.asarray(noise / noise.std())


def filtered_noise_rms(
    settings: EmgSettings, rate_hz: float, band_hz: tuple[float, float]
) -> float:
    """RMS of unit band-limited noise after the zero-phase filter chain (|H|² applied twice)."""
    frequencies = np.linspace(band_hz[0], band_hz[1], 20000)
    _, response = sosfreqz(filter_sos(settings, rate_hz), worN=frequencies, fs=rate_hz)
    return float(np.sqrt(np.mean(np.abs(response) ** 4)))


def write_synthetic_session(
    out: Path,
    config: SyntheticSubjectConfig | None = None,
    progress: Callable[[str], None] | None = None,
) -> Path:
    """Write a synthetic session to `out` (which must exist and be empty).

    Returns:
        The path of `session.yaml`.
    """
    config = config or SyntheticSubjectConfig()
    rng = np.random.default_rng(config.seed)
    dimensions = dimensions_from_height(config.height_m, config.mass_kg, "male")
    human = build_human_model(dimensions)
    settings = EmgSettings(powerline_hz=50.0)
    mean_abs = np.sqrt(2.0 / np.pi)
    sigma_bp = filtered_noise_rms(settings, config.emg_rate_hz, NOISE_BAND_HZ)
    gains_per_volt = [
        g / (a * mean_abs * sigma_bp)
        for g, a in zip(config.gains_Nm, config.emg_amplitude_V, strict=True)
    ]
    frame_times = np.arange(0.0, config.duration_s, 1.0 / config.marker_rate_hz)
    emg_times = np.arange(0.0, config.duration_s, 1.0 / config.emg_rate_hz)

    def raw_emg(activity: NDArray[np.float64]) -> NDArray[np.float64]:
        columns = []
        for i in range(2):
            carrier = band_limited_noise(rng, emg_times.size, config.emg_rate_hz, NOISE_BAND_HZ)
            floor = rng.normal(size=emg_times.size) * config.noise_floor_V[i]
            phase = rng.uniform(0, 2 * np.pi)
            hum = config.hum_V * np.sin(2 * np.pi * 50.0 * emg_times + phase)
            columns.append(config.emg_amplitude_V[i] * activity[:, i] * carrier + floor + hum)
        return np.column_stack(columns)

    trials = []
    truth_trials = {}
    rest = AnalogData(
        EMG_CHANNELS, raw_emg(np.zeros((emg_times.size, 2))), config.emg_rate_hz, ("V", "V")
    )
    write_emg_csv(out / "rest_emg.csv", rest)
    index = 0
    for load in config.loads_kg:
        for style in config.styles:
            for device in (False, True):
                # The motion and its moments are the condition's; each repetition draws its own
                # EMG, marker and force-plate noise and its own left-right share.
                bend = bend_profile(frame_times, config.duration_s)
                q = lift_configuration(human, style, bend)
                kinematics = smooth_and_differentiate(frame_times, q, cutoff_hz=None)
                worn = HumanPointMass("device", "torso", DEVICE_MASS_KG, DEVICE_OFFSET_M)
                model = with_load_and_device(human, load, worn if device else None)
                tau_dyn = lumbar_moment_top_down(model, kinematics)
                if device:
                    on = minimum_jerk((bend - 0.2) / 0.3)
                    assist = config.assist_fraction * np.max(tau_dyn) * bend * on
                    own = np.maximum(tau_dyn - assist, 0.0)
                else:
                    own = np.maximum(tau_dyn, 0.0)
                assist = tau_dyn - own
                fit = MarkerFit(human, human.markers)
                exact_positions = np.array([fit.positions(pose) for pose in q])
                ground = root_wrench_world(model, kinematics)
                for repetition in range(1, config.repetitions + 1):
                    name = f"{style}_{load:g}kg_{'device' if device else 'nodevice'}" + (
                        f"_{repetition}" if config.repetitions > 1 else ""
                    )
                    if progress is not None:
                        progress(name)
                    share = config.right_share[index % len(config.right_share)]
                    drift = share + 0.12 * np.sin(
                        2 * np.pi * frame_times / config.duration_s + index
                    )
                    own_emg = np.interp(emg_times, frame_times, own)
                    drift_emg = np.interp(emg_times, frame_times, drift)
                    activity = np.column_stack(
                        [
                            drift_emg * own_emg / config.gains_Nm[0],
                            (1 - drift_emg) * own_emg / config.gains_Nm[1],
                        ]
                    )
                    emg = AnalogData(
                        EMG_CHANNELS, raw_emg(activity), config.emg_rate_hz, ("V", "V")
                    )
                    write_emg_csv(out / f"{name}_emg.csv", emg)
                    positions = exact_positions + rng.normal(
                        scale=config.marker_noise_m, size=exact_positions.shape
                    )
                    _add_gaps(rng, positions, config.marker_rate_hz)
                    write_trc(
                        out / f"{name}_markers.trc",
                        MarkerData(human.markers, positions, config.marker_rate_hz),
                    )
                    _write_ground(
                        out / f"{name}_grf.mot", frame_times, ground.force_N, ground.moment_Nm, rng
                    )
                    write_opensim_table(
                        out / f"{name}_truth_kinematics.mot",
                        "Coordinates",
                        human.coordinate_names,
                        frame_times,
                        q,
                        in_degrees=True,
                    )
                    trials.append(
                        {
                            "name": name,
                            "load_kg": float(load),
                            "device": device,
                            "markers": f"{name}_markers.trc",
                            "emg": f"{name}_emg.csv",
                            "force_plates": f"{name}_grf.mot",
                        }
                    )
                    truth_trials[name] = {
                        "times_s": frame_times.tolist(),
                        "tau_dyn_Nm": tau_dyn.tolist(),
                        "tau_own_Nm": own.tolist(),
                        "tau_assist_Nm": assist.tolist(),
                        "right_share": float(share),
                    }
                    index += 1
    truth = {
        "description": "synthetic subject: exact gains and torques (exobench human synth)",
        "gains_Nm_per_V": dict(zip(EMG_CHANNELS, gains_per_volt, strict=True)),
        "gains_Nm_full_activity": dict(zip(EMG_CHANNELS, config.gains_Nm, strict=True)),
        "processing": settings.model_dump(),
        "trials": truth_trials,
    }
    (out / "truth.json").write_text(json.dumps(truth), encoding="utf-8")
    session = {
        "subject": {"height_m": config.height_m, "mass_kg": config.mass_kg, "sex": "male"},
        "emg": {
            "channels": list(EMG_CHANNELS),
            "settings": {"powerline_hz": 50.0},
            "rest": "rest_emg.csv",
        },
        "device": {
            "mass_kg": DEVICE_MASS_KG,
            "segment": "torso",
            "offset_m": list(DEVICE_OFFSET_M),
        },
        "trials": trials,
        "truth": "truth.json",
    }
    path = out / "session.yaml"
    path.write_text(yaml.safe_dump(session, sort_keys=False), encoding="utf-8")
    return path


def _add_gaps(rng: np.random.Generator, positions: NDArray[np.float64], rate_hz: float) -> None:
    """Short gaps (fillable) in a few markers and one long gap in a hand marker."""
    frames, markers, _ = positions.shape
    for _ in range(6):
        marker = int(rng.integers(markers))
        length = int(rng.integers(2, int(0.08 * rate_hz)))
        start = int(rng.integers(10, frames - length - 10))
        positions[start : start + length, marker, :] = np.nan
    start = int(rng.integers(10, frames // 2))
    positions[start : start + int(0.3 * rate_hz), markers - 1, :] = np.nan


def _write_ground(
    path: Path,
    times_s: NDArray[np.float64],
    force_N: NDArray[np.float64],
    moment_Nm: NDArray[np.float64],
    rng: np.random.Generator,
) -> None:
    """The ground reaction as one plate's force, centre of pressure and free moment (.mot)."""
    force = force_N + rng.normal(scale=2.0, size=force_N.shape)
    cop = np.column_stack(
        [-moment_Nm[:, 1] / force_N[:, 2], moment_Nm[:, 0] / force_N[:, 2], np.zeros(len(times_s))]
    )
    free = moment_Nm - np.cross(cop, force_N)
    columns = [
        "ground_force_vx",
        "ground_force_vy",
        "ground_force_vz",
        "ground_force_px",
        "ground_force_py",
        "ground_force_pz",
        "ground_torque_x",
        "ground_torque_y",
        "ground_torque_z",
    ]
    values = np.column_stack([force, cop, free])
    write_opensim_table(path, "GroundReaction", columns, times_s, values)
