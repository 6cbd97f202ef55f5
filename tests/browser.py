"""A report opened in headless Chromium: its figures counted, its console read, a screenshot."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest

REQUIRE_BROWSER_ENV = "EXOBENCH_REQUIRE_BROWSER"
ARTIFACTS_ENV = "EXOBENCH_ARTIFACT_DIR"


def find_browser() -> str:
    """Chromium's path; skips the test without one, fails it where one is required (CI)."""
    for name in ("chromium", "chromium-browser", "google-chrome"):
        found = shutil.which(name)
        if found:
            return found
    if os.environ.get(REQUIRE_BROWSER_ENV):
        pytest.fail(f"{REQUIRE_BROWSER_ENV} is set but no Chromium is installed")
    pytest.skip("no Chromium here (Debian package chromium)")


def _flags(profile: Path) -> list[str]:
    # The closed network refuses Chromium's background connections: they are switched off.
    return [
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        f"--user-data-dir={profile}",
        "--enable-logging=stderr",
        "--v=0",
        "--virtual-time-budget=5000",
    ]


def open_report(report: Path, scratch: Path, screenshot: str | None = None) -> int:
    """Open ``report`` in the browser and check that every figure loaded and nothing failed.

    Args:
        report: The HTML file (its load script marks ``data-figures`` and
            ``data-figures-loaded`` on ``<body>``).
        scratch: A folder for the browser's profile and the screenshot.
        screenshot: A file name: take a 1200-pixel-wide screenshot, check it is not blank, and
            copy it to ``EXOBENCH_ARTIFACT_DIR`` where that is set.

    Returns:
        How many figures the page has.
    """
    browser = find_browser()
    flags = _flags(scratch / "profile")
    dom = subprocess.run(
        [browser, *flags, "--dump-dom", report.as_uri()],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert dom.returncode == 0, dom.stderr[-2000:]
    figures = re.search(r'data-figures="(\d+)"', dom.stdout)
    loaded = re.search(r'data-figures-loaded="(\d+)"', dom.stdout)
    assert figures and loaded, "the report's load script did not run"
    assert loaded.group(1) == figures.group(1), "a figure did not load"
    console = [line for line in dom.stderr.splitlines() if ":CONSOLE" in line]
    assert not [line for line in console if "rror" in line or "Uncaught" in line], console
    if screenshot is not None:
        shot = scratch / screenshot
        subprocess.run(
            [browser, *flags, "--window-size=1200,2400", f"--screenshot={shot}", report.as_uri()],
            capture_output=True,
            timeout=120,
            check=True,
        )
        assert shot.is_file() and shot.stat().st_size > 20000
        if os.environ.get(ARTIFACTS_ENV):
            target = Path(os.environ[ARTIFACTS_ENV])
            target.mkdir(parents=True, exist_ok=True)
            shutil.copy(shot, target / screenshot)
    return int(figures.group(1))
