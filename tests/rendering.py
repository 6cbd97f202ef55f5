"""Checks of rendered pictures: missing is a failure where rendering is required (CI)."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import pytest

REQUIRE_GL_ENV = "EXOBENCH_REQUIRE_GL"


def check_rendered(picture: Path, summary: dict[str, Any]) -> None:
    """The picture exists and the summary names it; where it does not, say why or fail.

    Without GL a run may skip its picture, but only with a reason in its summary; with
    ``EXOBENCH_REQUIRE_GL`` set a missing picture fails the test.
    """
    if picture.is_file():
        assert picture.stat().st_size > 1000, f"{picture} is nearly empty"
        assert summary.get("snapshot") == picture.name
        return
    reason = summary.get("snapshot_skipped")
    if os.environ.get(REQUIRE_GL_ENV):
        pytest.fail(f"{REQUIRE_GL_ENV} is set but {picture.name} was not rendered: {reason}")
    assert reason, f"{picture.name} is missing and the summary says no reason"
