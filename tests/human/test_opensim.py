"""The OpenSim backend against exobench: same model, same motion (extra `opensim`)."""

from __future__ import annotations

import os
import sys

import numpy as np
import pinocchio as pin
import pytest
import yaml

from exobench.errors import OptionalDependencyError
from exobench.human.analysis import analyze_session
from exobench.human.anthropometry import dimensions_from_height
from exobench.human.body import HumanPointMass, build_human_model, with_load_and_device
from exobench.human.opensim_model import add_point_masses, load_osim, write_osim
from exobench.human.session import HumanSessionConfig
from exobench.human.synthetic import SyntheticSubjectConfig, write_synthetic_session

REQUIRE_OPENSIM_ENV = "EXOBENCH_REQUIRE_OPENSIM"


@pytest.fixture(scope="module")
def osim():
    """The opensim module; skips without the extra (fails where it is required)."""
    try:
        import opensim
    except ImportError:
        if os.environ.get(REQUIRE_OPENSIM_ENV):
            pytest.fail(f"{REQUIRE_OPENSIM_ENV} is set but opensim is not installed")
        pytest.skip("OpenSim is not installed (pip install 'exobench[opensim]')")
    return opensim


@pytest.fixture(scope="module")
def human():
    return build_human_model(dimensions_from_height(1.75, 75.0, "male"))


def test_exported_model_places_markers_as_pinocchio(osim, human, tmp_path) -> None:
    model = load_osim(write_osim(human, tmp_path / "subject.osim"))
    state = model.initSystem()
    assert model.getNumCoordinates() == human.model.nq
    assert model.getTotalMass(state) == pytest.approx(human.total_mass_kg(), rel=1e-12)
    rng = np.random.default_rng(0)
    data = human.model.createData()
    coordinates = model.getCoordinateSet()
    for _ in range(5):
        q = human.neutral() + rng.uniform(-0.6, 0.6, human.model.nq)
        for i, name in enumerate(human.coordinate_names):
            coordinates.get(name).setValue(state, float(q[i]), False)
        model.realizePosition(state)
        pin.framesForwardKinematics(human.model, data, q)
        for marker in human.markers:
            ours = data.oMf[human.model.getFrameId(marker)].translation
            theirs = model.getMarkerSet().get(marker).getLocationInGround(state).to_numpy()
            np.testing.assert_allclose(theirs, ours, atol=1e-12)


def test_inverse_dynamics_matches_pinocchio(osim, human, tmp_path) -> None:
    # Simbody's inverse dynamics of the exported model with the load and the device welded on,
    # against Pinocchio's RNEA of the model with them merged: every generalized force.
    from exobench.human.opensim_tools import generalized_forces

    device = HumanPointMass("device", "torso", 5.0, (-0.12, 0.0, -0.2))
    loaded = with_load_and_device(human, 10.0, device)
    model = add_point_masses(
        load_osim(write_osim(human, tmp_path / "subject.osim")), list(loaded.point_masses)
    )
    rng = np.random.default_rng(1)
    frames = 6
    q = human.neutral() + rng.uniform(-0.5, 0.5, (frames, human.model.nq))
    qd = rng.normal(size=(frames, human.model.nv))
    qdd = rng.normal(size=(frames, human.model.nv))
    theirs = generalized_forces(model, human.coordinate_names, q, qd, qdd)
    data = loaded.model.createData()
    ours = np.array([pin.rnea(loaded.model, data, q[i], qd[i], qdd[i]) for i in range(frames)])
    np.testing.assert_allclose(theirs, ours, atol=1e-9 * np.abs(ours).max())


@pytest.mark.slow
def test_opensim_tools_agree_with_exobench_on_a_synthetic_lift(osim, tmp_path) -> None:
    # OpenSim's InverseKinematicsTool and InverseDynamicsTool (its own filter and splines) on
    # the same markers as exobench's IK and RNEA: the lumbar moment, the marker error and the
    # waist angle agree.
    write_synthetic_session(
        tmp_path, SyntheticSubjectConfig(loads_kg=(10.0,), styles=("stoop",), repetitions=1)
    )
    raw = yaml.safe_load((tmp_path / "session.yaml").read_text())
    ours = analyze_session(HumanSessionConfig.model_validate(raw), tmp_path)
    raw["opensim"] = {}
    theirs = analyze_session(HumanSessionConfig.model_validate(raw), tmp_path)
    assert theirs.summary.inverse_dynamics.startswith("OpenSim")
    for name, trial in ours.trials.items():
        other = theirs.trials[name]
        difference = other.tau_dyn_Nm - trial.tau_dyn_Nm
        assert np.sqrt(np.mean(difference**2)) < 0.01 * np.max(trial.tau_dyn_Nm)
        assert other.marker_rms_m == pytest.approx(trial.marker_rms_m, abs=2e-4)
        assert np.max(np.abs(other.trunk_flexion_rad - trial.trunk_flexion_rad)) < np.deg2rad(0.2)
    for channel, gain in ours.summary.gains.items():
        assert theirs.summary.gains[channel] == pytest.approx(gain, rel=0.01)


def test_missing_opensim_is_a_clear_error(human, tmp_path, monkeypatch) -> None:
    monkeypatch.setitem(sys.modules, "opensim", None)
    with pytest.raises(OptionalDependencyError, match="OpenSim is not installed"):
        load_osim(write_osim(human, tmp_path / "subject.osim"))
