"""Checks of rendered pictures: missing is a failure where rendering is required (CI)."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import pytest

REQUIRE_GL_ENV = "EXOBENCH_REQUIRE_GL"


def check_rendered(picture: Path, named: str | None, skipped: str | None) -> None:
    """The picture exists and its run names it; where it does not, say why or fail.

    Without GL a run may skip its picture, but only with a reason; with ``EXOBENCH_REQUIRE_GL``
    set a missing picture fails the test.

    Args:
        picture: Where the picture should be.
        named: The file name the run reports for it (None: not rendered).
        skipped: The reason the run gives for skipping it.
    """
    if picture.is_file():
        assert picture.stat().st_size > 1000, f"{picture} is nearly empty"
        assert named == picture.name
        return
    assert named is None, f"the run names {named} but {picture} is missing"
    if os.environ.get(REQUIRE_GL_ENV):
        pytest.fail(f"{REQUIRE_GL_ENV} is set but {picture.name} was not rendered: {skipped}")
    assert skipped, f"{picture.name} is missing and the run says no reason"


def check_snapshot(picture: Path, summary: dict[str, Any]) -> None:
    """`check_rendered` for a run whose ``summary.json`` has ``snapshot``/``snapshot_skipped``."""
    check_rendered(picture, summary.get("snapshot"), summary.get("snapshot_skipped"))
