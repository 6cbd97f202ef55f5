"""The valid inputs every corpus case starts from, and the edits that break them.

A case copies a small valid world into its own folder (a two-trial synthetic session with its
TRC, C3D, EMG and force-plate files, a URDF, evaluation and contact configs), breaks one thing,
and runs the command line on it.
"""

from __future__ import annotations

import re
import shutil
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import yaml

from exobench.human.synthetic import write_synthetic_session
from exobench.io.c3d import write_c3d
from exobench.io.trc import read_trc
from exobench.robot.jvrc1 import jvrc1_description

TRIALS = ("stoop_5kg_nodevice", "stoop_5kg_device")


def build_base(folder: Path) -> Path:
    """Write the valid world once: a reduced synthetic session and its companions.

    Args:
        folder: An empty folder.

    Returns:
        The folder holding `session/`, `robot.urdf` and the configs.
    """
    full = folder / "full"
    full.mkdir(parents=True)
    write_synthetic_session(full)
    session = folder / "session"
    session.mkdir()
    config = yaml.safe_load((full / "session.yaml").read_text())
    config["trials"] = [t for t in config["trials"] if t["name"] in TRIALS]
    for name in ["rest_emg.csv", "truth.json", "stoop_5kg_device_truth_kinematics.mot"] + [
        f for t in config["trials"] for k, f in t.items() if k in ("markers", "emg", "force_plates")
    ]:
        shutil.copy(full / name, session / name)
    (session / "session.yaml").write_text(yaml.safe_dump(config, sort_keys=False))
    write_c3d(session / "stoop.c3d", read_trc(session / "stoop_5kg_device_markers.trc"))
    shutil.rmtree(full)
    source = jvrc1_description().urdf
    text = source.read_text().replace("package://jvrc_description/", f"{source.parents[1]}/")
    (folder / "robot.urdf").write_text(text)
    (folder / "evaluate.yaml").write_text(
        "duration_s: 18\ndevice: {type: pneumatic-lumbar}\n"
        "conditions:\n  - {name: 4kg, load_kg: 4}\n"
    )
    _write_bow(folder / "bow.csv")
    (folder / "evaluate_bow.yaml").write_text(
        "duration_s: 4\nrender: false\nmotion: {trajectory: bow.csv}\n"
        "conditions:\n  - {name: 4kg, load_kg: 4}\n"
    )
    examples = Path(__file__).parents[2] / "examples"
    shutil.copy(examples / "contact_left_elbow.yaml", folder / "contact.yaml")
    shutil.copy(examples / "lift_vector_field.yaml", folder / "run.yaml")
    shutil.copy(examples / "validate_ci.yaml", folder / "validate.yaml")
    shutil.copy(examples / "marker_maps" / "kineticstoolkit_walk.yaml", folder / "map.yaml")
    return folder


def _write_bow(path: Path) -> None:
    """A recorded motion for the robot: from standing, bow 0.9 rad at the waist and back."""
    import numpy as np

    from exobench.motion.trajectory import JointTrajectory
    from exobench.robot.model import load_robot_model
    from exobench.robot.standing_posture import solve_standing_posture

    robot = load_robot_model()
    standing = solve_standing_posture(robot).joint_positions
    times = np.linspace(0.0, 4.0, 81)
    positions = np.repeat(standing[None], times.size, axis=0)
    positions[:, robot.joint_index("WAIST_P")] += 0.9 * np.sin(np.pi * times / 4.0) ** 2
    JointTrajectory(times, robot.joint_names, positions).save(path)


@dataclass(frozen=True)
class Workspace:
    """One case's copy of the valid world.

    Attributes:
        root: The case's folder (inputs under `inputs/`, outputs expected under `out/`).
    """

    root: Path

    @property
    def inputs(self) -> Path:
        """The copied inputs."""
        return self.root / "inputs"

    @property
    def out(self) -> Path:
        """Where a run would write."""
        return self.root / "out"

    def path(self, name: str) -> Path:
        """An input by its name: `session.yaml`, `trc`, `c3d`, `emg`, `rest`, `grf`, `mot` (the
        device trial's joint angles), `truth`, `urdf`, or any file name relative to `inputs/`."""
        session = self.inputs / "session"
        known = {
            "session.yaml": session / "session.yaml",
            "trc": session / "stoop_5kg_device_markers.trc",
            "c3d": session / "stoop.c3d",
            "emg": session / "stoop_5kg_device_emg.csv",
            "rest": session / "rest_emg.csv",
            "grf": session / "stoop_5kg_device_grf.mot",
            "mot": session / "stoop_5kg_device_truth_kinematics.mot",
            "truth": session / "truth.json",
            "urdf": self.inputs / "robot.urdf",
        }
        return known.get(name, self.inputs / name)

    def text(self, name: str) -> str:
        """An input's text."""
        return self.path(name).read_text(encoding="utf-8")

    def write(self, name: str, content: str | bytes) -> Path:
        """Replace an input's content (or create a file under `inputs/`)."""
        path = self.path(name)
        path.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(content, bytes):
            path.write_bytes(content)
        else:
            path.write_text(content, encoding="utf-8")
        return path

    def edit(self, name: str, change: Callable[[str], str]) -> Path:
        """Rewrite an input's text through `change`; the change must change something."""
        before = self.text(name)
        after = change(before)
        assert after != before, f"the edit of {name} changed nothing"
        return self.write(name, after)

    def replace(self, name: str, old: str, new: str, count: int = 1) -> Path:
        """Replace text in an input (which must hold it)."""
        assert old in self.text(name), f"{old!r} is not in {name}"
        return self.edit(name, lambda t: t.replace(old, new, count))

    def sub(self, name: str, pattern: str, new: str, count: int = 1) -> Path:
        """Replace a regular expression's matches in an input."""
        return self.edit(name, lambda t: re.sub(pattern, new, t, count=count, flags=re.M))

    def session(self, change: Callable[[dict], object]) -> Path:
        """Change the session YAML through a function of its mapping (edited in place)."""
        config = yaml.safe_load(self.text("session.yaml"))
        change(config)
        return self.write("session.yaml", yaml.safe_dump(config, sort_keys=False))

    def table_rows(self, name: str) -> tuple[list[str], list[str]]:
        """An input's header lines and data lines (the data are the lines after the last line
        that does not start with a number)."""
        lines = self.text(name).splitlines()
        start = max(
            i + 1 for i, line in enumerate(lines) if not re.match(r"\s*[-+.\d]", line or "x")
        )
        return lines[:start], lines[start:]

    def edit_rows(self, name: str, change: Callable[[list[str]], list[str]]) -> Path:
        """Rewrite an input's data lines through `change` (header kept)."""
        header, rows = self.table_rows(name)
        return self.write(name, "\n".join(header + change(rows)) + "\n")

    def set_cell(self, name: str, row: int, column: int, value: str) -> Path:
        """Replace one data cell (tab or comma separated)."""

        def change(rows: list[str]) -> list[str]:
            separator = "," if "," in rows[row] else "\t"
            cells = rows[row].split(separator)
            cells[column] = value
            rows[row] = separator.join(cells)
            return rows

        return self.edit_rows(name, change)

    def scale_columns(self, name: str, factor: float, skip: int) -> Path:
        """Multiply every data cell past the first `skip` columns by `factor`."""

        def change(rows: list[str]) -> list[str]:
            out = []
            for row in rows:
                separator = "," if "," in row else "\t"
                cells = row.split(separator)
                cells[skip:] = [
                    f"{float(c) * factor:.9g}" if c.strip() else c for c in cells[skip:]
                ]
                out.append(separator.join(cells))
            return out

        return self.edit_rows(name, change)

    def shift_time(self, name: str, offset_s: float) -> Path:
        """Move a table's time (its first column) by ``offset_s`` [s]."""

        def change(rows: list[str]) -> list[str]:
            separator = "," if "," in rows[0] else "\t"
            return [
                f"{float(r.split(separator)[0]) + offset_s:.6f}{separator}"
                + r.split(separator, 1)[1]
                for r in rows
            ]

        return self.edit_rows(name, change)

    def truncate(self, name: str, fraction: float) -> Path:
        """Cut a file's bytes to a fraction of its size (mid-line or mid-record)."""
        data = self.path(name).read_bytes()
        return self.write(name, data[: int(len(data) * fraction)])

    def flip_bytes(self, name: str, start: float, count: int) -> Path:
        """Invert `count` bytes from a fraction of the file on."""
        data = bytearray(self.path(name).read_bytes())
        first = int(len(data) * start)
        for i in range(first, min(first + count, len(data))):
            data[i] ^= 0xFF
        return self.write(name, bytes(data))
