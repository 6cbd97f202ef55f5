"""The layers of DESIGN.md: the import contract holds, and it catches a forbidden import."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).parents[1]
LINT = Path(sys.executable).with_name("lint-imports")


def _lint(package_parent: Path) -> subprocess.CompletedProcess[str]:
    if not LINT.is_file():
        pytest.fail(f"{LINT} is missing: install the dev extra (pip install -e '.[dev]')")
    env = {**os.environ, "PYTHONPATH": str(package_parent)}
    return subprocess.run(
        [str(LINT), "--config", str(ROOT / "pyproject.toml"), "--no-cache"],
        capture_output=True,
        text=True,
        env=env,
        cwd=package_parent,
        timeout=300,
        check=False,
    )


@pytest.fixture(scope="module")
def package_copy(tmp_path_factory):
    parent = tmp_path_factory.mktemp("src")
    shutil.copytree(
        ROOT / "src" / "exobench", parent / "exobench", ignore=shutil.ignore_patterns("__pycache__")
    )
    return parent


def test_the_package_keeps_its_layers():
    result = _lint(ROOT / "src")
    assert result.returncode == 0, result.stdout[-3000:]
    assert "0 broken" in result.stdout


@pytest.mark.parametrize(
    ("module", "line", "broken"),
    [
        ("control/posture_hold.py", "import mujoco", "exobench.control is not allowed to import"),
        ("estimation/assist_observer.py", "import exobench.devices", "not allowed to import"),
        ("sim/plant.py", "import exobench.devices.config", "exobench.sim"),
        ("robot/model.py", "import exobench.experiments.scenario", "exobench.robot"),
    ],
)
def test_a_forbidden_import_breaks_the_contract(package_copy, module, line, broken):
    path = package_copy / "exobench" / module
    original = path.read_text()
    try:
        path.write_text(original + f"\n{line}  # noqa\n")
        result = _lint(package_copy)
    finally:
        path.write_text(original)
    assert result.returncode != 0
    assert "BROKEN" in result.stdout and broken in result.stdout
