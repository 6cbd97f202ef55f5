"""The synthetic person's stoop lifts the retargeting tests share (each written once)."""

from pathlib import Path

import pytest

from exobench.human.synthetic import SyntheticSubjectConfig, write_synthetic_session


def stoop_session(folder: Path, load_kg: float) -> Path:
    """A synthetic session with one stoop lift at ``load_kg``, with and without the device."""
    config = SyntheticSubjectConfig(loads_kg=(load_kg,), styles=("stoop",), repetitions=1)
    return write_synthetic_session(folder, config)


@pytest.fixture(scope="session")
def stoop_5kg_session(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The 5 kg stoop session's ``session.yaml``."""
    return stoop_session(tmp_path_factory.mktemp("person_5kg"), 5.0)


@pytest.fixture(scope="session")
def stoop_10kg_session(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The 10 kg stoop session's ``session.yaml``."""
    return stoop_session(tmp_path_factory.mktemp("person_10kg"), 10.0)
