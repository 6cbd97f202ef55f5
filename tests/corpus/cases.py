"""The corpus: broken or contradictory inputs a lab's files and users produce (issue 14).

Each case breaks one thing in a copy of a valid world (`workspace.py`) and names the command
line that reads it. Every case must end in one line `exobench: error: ...` naming the culprit,
exit code 2, no traceback, nothing written and nothing deleted. The classes follow the issue:

1. `--overwrite` and output folders;   2. metadata against the data (units, rates, angles);
3. truncated or corrupted C3D;         4. what reaches a traceback (non-finite, encodings, ...);
5. duplicates and non-finite values;   6. messages that must name the right cause;
7. what a lab's real files add (other exports, hand edits, wrong file in the right place).
"""

from __future__ import annotations

import os
import random
import shutil
from collections.abc import Callable
from dataclasses import dataclass

from tests.corpus.workspace import Workspace

Args = list[object]


@dataclass(frozen=True)
class Case:
    """One broken input.

    Attributes:
        name: Unique, for the test id.
        klass: The class of the issue it belongs to (1 to 7).
        build: Breaks the workspace and returns the command line's arguments.
        mentions: Text the error line must hold (the culprit file's or key's name, the problem).
        expect: ``error`` (the promise above), ``warning`` (the input is valid after all but
            worth a word: exit 0, each stderr line a one-line warning, one of them holding the
            mentions) or ``accepted`` (valid after all: exit 0, nothing but warnings on stderr).
    """

    name: str
    klass: int
    build: Callable[[Workspace], Args]
    mentions: tuple[str, ...] = ()
    expect: str = "error"


CASES: list[Case] = []


def case(
    name: str, klass: int, *mentions: str, expect: str = "error"
) -> Callable[[Callable[[Workspace], Args]], None]:
    """Register a case (a decorator)."""

    def register(build: Callable[[Workspace], Args]) -> None:
        assert all(c.name != name for c in CASES), name
        CASES.append(Case(name, klass, build, mentions, expect))

    return register


def analyze(ws: Workspace) -> Args:
    """`exobench human analyze` of the workspace's session."""
    return ["human", "analyze", ws.path("session.yaml"), "--out", ws.out, "--quiet"]


def retarget(ws: Workspace, name: str = "trc") -> Args:
    """`exobench retarget` of one marker file."""
    return ["retarget", ws.path(name), "--out", ws.out, "--quiet"]


def stand(ws: Workspace, *extra: object) -> Args:
    """`exobench sim stand` (short)."""
    return [
        "sim",
        "stand",
        "--duration",
        "0.2",
        "--no-snapshot",
        *extra,
        "--out",
        ws.out,
        "--quiet",
    ]


def evaluate(ws: Workspace) -> Args:
    """`exobench evaluate` of the workspace's evaluation config."""
    return ["evaluate", ws.path("evaluate.yaml"), "--out", ws.out, "--quiet"]


# --- Generic breakages of a text table, applied to every tabular input ------------------------

TABLES = ("trc", "emg", "rest", "grf")
"""The tabular inputs of the session, each read by `exobench human analyze`."""


def _table_breakages() -> dict[str, tuple[int, Callable[[Workspace, str], object]]]:
    def header_only(ws: Workspace, name: str) -> object:
        return ws.edit_rows(name, lambda rows: [])

    def drop_cell(ws: Workspace, name: str) -> object:
        def change(rows: list[str]) -> list[str]:
            separator = "," if "," in rows[40] else "\t"
            rows[40] = separator.join(rows[40].split(separator)[:-2])
            return rows

        return ws.edit_rows(name, change)

    def garbage(ws: Workspace, name: str) -> object:
        return ws.write(name, random.Random(7).randbytes(20_000))

    def directory(ws: Workspace, name: str) -> object:
        path = ws.path(name)
        path.unlink()
        return path.mkdir()

    def fifo(ws: Workspace, name: str) -> object:
        path = ws.path(name)
        path.unlink()
        return os.mkfifo(path)

    def loop(ws: Workspace, name: str) -> object:
        path = ws.path(name)
        path.unlink()
        return path.symlink_to(path.name)

    def non_utf8(ws: Workspace, name: str) -> object:
        header, rows = ws.table_rows(name)
        data = ("\n".join(header + rows[:30]) + "\n").encode()
        separator = b"," if b"," in rows[30].encode() else b"\t"
        broken = rows[30].encode().replace(separator, separator + b"\xe9", 1)
        return ws.write(name, data + broken + ("\n" + "\n".join(rows[31:]) + "\n").encode())

    def repeated_row(ws: Workspace, name: str) -> object:
        return ws.edit_rows(name, lambda rows: [*rows[:50], rows[50], *rows[50:]])

    def gap(ws: Workspace, name: str) -> object:
        return ws.edit_rows(name, lambda rows: rows[:100] + rows[160:])

    def shuffled(ws: Workspace, name: str) -> object:
        def change(rows: list[str]) -> list[str]:
            random.Random(3).shuffle(rows)
            return rows

        return ws.edit_rows(name, change)

    return {
        "empty": (4, lambda ws, n: ws.write(n, "")),
        "header-only": (4, header_only),
        "cut-mid-row": (4, lambda ws, n: ws.truncate(n, 0.6)),
        "nan-cell": (4, lambda ws, n: ws.set_cell(n, 40, -1, "nan")),
        "inf-cell": (4, lambda ws, n: ws.set_cell(n, 40, -1, "inf")),
        "minus-inf-cell": (4, lambda ws, n: ws.set_cell(n, 40, -1, "-Infinity")),
        "text-cell": (4, lambda ws, n: ws.set_cell(n, 40, -1, "n/a")),
        "comma-decimal": (7, lambda ws, n: ws.set_cell(n, 40, -1, "1,5e-3")),
        "short-row": (4, drop_cell),
        "binary-garbage": (4, garbage),
        "non-utf8-cell": (4, non_utf8),
        "time-reversed": (2, lambda ws, n: ws.edit_rows(n, lambda rows: rows[::-1])),
        "time-repeated": (2, repeated_row),
        "time-gap": (2, gap),
        "rows-shuffled": (7, shuffled),
        "is-a-folder": (6, directory),
        "is-a-fifo": (6, fifo),
        "symlink-loop": (6, loop),
        "missing": (6, lambda ws, n: ws.path(n).unlink()),
    }


def _register_tables() -> None:
    for table in TABLES:
        for breakage, (klass, breaks) in _table_breakages().items():

            def build(
                ws: Workspace, t: str = table, b: Callable[[Workspace, str], object] = breaks
            ) -> Args:
                b(ws, t)
                return analyze(ws)

            # An empty or NaN marker sample is a gap (TRC files mark unseen markers so), which
            # the analysis fills: valid after all.
            expect = "accepted" if (table, breakage) == ("trc", "nan-cell") else "error"
            CASES.append(Case(f"{table}-{breakage}", klass, build, (), expect))


_register_tables()

# The same TRC breakages read directly by the retargeting.
for _breakage in ("empty", "cut-mid-row", "nan-cell", "text-cell", "time-reversed", "is-a-folder"):

    def _retarget_build(ws: Workspace, b: str = _breakage) -> Args:
        _table_breakages()[b][1](ws, "trc")
        return retarget(ws)

    _expect = "accepted" if _breakage == "nan-cell" else "error"
    CASES.append(Case(f"retarget-trc-{_breakage}", 4, _retarget_build, (), _expect))


# --- TRC metadata against data -----------------------------------------------------------------


def _trc_header(ws: Workspace, key: str, value: str) -> None:
    lines = ws.text("trc").splitlines()
    keys = lines[1].split("\t")
    values = lines[2].split("\t")
    values[keys.index(key)] = value
    lines[2] = "\t".join(values)
    ws.write("trc", "\n".join(lines) + "\n")


for _key, _value, _klass, _mention in [
    ("Units", "m", 2, "Units"),
    ("Units", "cm", 2, "Units"),
    ("Units", "furlongs", 2, "furlongs"),
    ("Units", "kg", 2, "kg"),
    ("Units", "", 2, "Units"),
    ("DataRate", "50", 2, "DataRate"),
    ("DataRate", "0", 2, "DataRate"),
    ("DataRate", "-100", 2, "DataRate"),
    ("DataRate", "abc", 4, "DataRate"),
    ("DataRate", "nan", 4, "DataRate"),
    ("NumFrames", "250", 2, "NumFrames"),
    ("NumFrames", "-1", 2, "NumFrames"),
    ("NumMarkers", "38", 2, "markers"),
    ("NumMarkers", "0", 2, "markers"),
]:

    def _trc_meta(ws: Workspace, k: str = _key, v: str = _value) -> Args:
        _trc_header(ws, k, v)
        return analyze(ws)

    CASES.append(Case(f"trc-header-{_key}-{_value or 'blank'}", _klass, _trc_meta, (_mention,)))


@case("trc-mm-data-in-metres-header", 2, "Units")
def _(ws: Workspace) -> Args:
    _trc_header(ws, "Units", "m")
    return retarget(ws)


@case("trc-metres-data-mm-header", 2, "Units")
def _(ws: Workspace) -> Args:
    ws.scale_columns("trc", 0.001, 2)
    return analyze(ws)


@case("trc-no-pathfiletype", 7, "TRC")
def _(ws: Workspace) -> Args:
    ws.edit("trc", lambda t: t.split("\n", 1)[1])
    return analyze(ws)


@case("trc-duplicate-marker", 5, "C7")
def _(ws: Workspace) -> Args:
    ws.replace("trc", "\tT10\t", "\tC7\t")
    return analyze(ws)


@case("trc-marker-renamed", 7, "C7")
def _(ws: Workspace) -> Args:
    ws.replace("trc", "\tC7\t", "\tC7_old\t")
    return retarget(ws)


@case("trc-all-markers-zero", 2, "")
def _(ws: Workspace) -> Args:
    ws.scale_columns("trc", 0.0, 2)
    return analyze(ws)


@case("trc-frozen", 2, "")
def _(ws: Workspace) -> Args:
    ws.edit_rows(
        "trc",
        lambda rows: ["\t".join(r.split("\t")[:2] + rows[0].split("\t")[2:]) for r in rows],
    )
    return analyze(ws)


@case("trc-one-frame", 2, "")
def _(ws: Workspace) -> Args:
    _trc_header(ws, "NumFrames", "1")
    ws.edit_rows("trc", lambda rows: rows[:1])
    return analyze(ws)


@case("trc-time-in-ms", 2, "")
def _(ws: Workspace) -> Args:
    ws.edit_rows(
        "trc",
        lambda rows: [
            "\t".join(
                [r.split("\t")[0], f"{float(r.split(chr(9))[1]) * 1000:.6f}", *r.split("\t")[2:]]
            )
            for r in rows
        ],
    )
    return analyze(ws)


@case("trc-lying-on-its-side", 2, "")
def _(ws: Workspace) -> Args:
    def swap(row: str) -> str:
        cells = row.split("\t")
        for i in range(2, len(cells) - 2, 3):
            cells[i + 1], cells[i + 2] = cells[i + 2], cells[i + 1]
        return "\t".join(cells)

    ws.edit_rows("trc", lambda rows: [swap(r) for r in rows])
    return analyze(ws)


@case("trc-one-marker-flies-away", 2, "")
def _(ws: Workspace) -> Args:
    return [*analyze(ws)] if ws.set_cell("trc", 200, 5, "9.9e6") else []


# --- EMG metadata against data -----------------------------------------------------------------


@case("emg-unit-unknown", 2, "furlong")
def _(ws: Workspace) -> Args:
    ws.replace("emg", "ES_right [V]", "ES_right [furlong]")
    return analyze(ws)


@case("emg-unit-missing", 2, expect="accepted")
def _(ws: Workspace) -> Args:
    # A channel without a unit is in volts (documented; real exports such as kineticstoolkit's
    # write none), and these values are volts: valid after all.
    ws.replace("emg", "ES_right [V],ES_left [V]", "ES_right,ES_left")
    return analyze(ws)


@case("emg-volts-labelled-mV", 2, "mV")
def _(ws: Workspace) -> Args:
    ws.replace("emg", "ES_right [V],ES_left [V]", "ES_right [mV],ES_left [mV]")
    return analyze(ws)


@case("emg-microvolts-labelled-V", 2, "")
def _(ws: Workspace) -> Args:
    ws.scale_columns("emg", 1e6, 1)
    return analyze(ws)


@case("emg-channel-missing", 7, "ES_left")
def _(ws: Workspace) -> Args:
    ws.replace("emg", "ES_left [V]", "ES_L [V]")
    return analyze(ws)


@case("emg-duplicate-channel", 5, "ES_right")
def _(ws: Workspace) -> Args:
    ws.replace("emg", "ES_left [V]", "ES_right [V]")
    return analyze(ws)


@case("emg-time-column-renamed", 7, "time")
def _(ws: Workspace) -> Args:
    ws.replace("emg", "time,", "Time (s),")
    return analyze(ws)


@case("emg-dead-channel", 2, "ES_left")
def _(ws: Workspace) -> Args:
    ws.edit_rows("emg", lambda rows: [",".join([*r.split(",")[:2], "0"]) for r in rows])
    return analyze(ws)


def _clip_emg(ws: Workspace) -> None:
    """Clip the device trial's EMG at ±20 µV, as a saturated amplifier would."""

    def clip(row: str) -> str:
        cells = row.split(",")
        return ",".join(cells[:1] + [f"{max(-2e-5, min(2e-5, float(c))):.9g}" for c in cells[1:]])

    ws.edit_rows("emg", lambda rows: [clip(r) for r in rows])


@case("emg-clipped", 2, "clip")
def _(ws: Workspace) -> Args:
    _clip_emg(ws)
    return analyze(ws)


@case("emg-too-short", 2, "")
def _(ws: Workspace) -> Args:
    ws.edit_rows("emg", lambda rows: rows[:20])
    return analyze(ws)


@case("emg-shifted-in-time", 2, "")
def _(ws: Workspace) -> Args:
    ws.shift_time("emg", 100.0)
    return analyze(ws)


@case("emg-irregular-time", 2, "")
def _(ws: Workspace) -> Args:
    ws.edit_rows(
        "emg",
        lambda rows: [
            f"{float(r.split(',')[0]) * (1.5 if i % 2 else 1.0):.6f}," + r.split(",", 1)[1]
            for i, r in enumerate(rows)
        ],
    )
    return analyze(ws)


@case("rest-emg-louder-than-the-lift", 2, "")
def _(ws: Workspace) -> Args:
    ws.scale_columns("rest", 500.0, 1)
    return analyze(ws)


# --- Force plates (.mot) metadata against data -------------------------------------------------


@case("grf-nrows-more-than-held", 2, "declares 900 rows", expect="warning")
def _(ws: Workspace) -> Args:
    # Cut at a row's end: what it holds covers the motion, so it is read, with a warning.
    ws.replace("grf", "nRows=500", "nRows=900")
    return analyze(ws)


@case("grf-ncolumns-wrong", 2, "nColumns")
def _(ws: Workspace) -> Args:
    ws.replace("grf", "nColumns=10", "nColumns=7")
    return analyze(ws)


@case("grf-no-endheader", 7, "endheader")
def _(ws: Workspace) -> Args:
    ws.replace("grf", "endheader\n", "")
    return analyze(ws)


@case("grf-vertical-force-renamed", 7, "ground_force_vy")
def _(ws: Workspace) -> Args:
    ws.replace("grf", "ground_force_vy", "Fz")
    return analyze(ws)


@case("grf-shifted-in-time", 2, "")
def _(ws: Workspace) -> Args:
    ws.shift_time("grf", 100.0)
    return analyze(ws)


@case("grf-half-the-motion", 2, "")
def _(ws: Workspace) -> Args:
    ws.replace("grf", "nRows=500", "nRows=250")
    ws.edit_rows("grf", lambda rows: rows[:250])
    return analyze(ws)


@case("grf-in-kilonewtons", 2, "")
def _(ws: Workspace) -> Args:
    ws.scale_columns("grf", 0.001, 1)
    return analyze(ws)


@case("grf-no-one-on-the-plate", 2, "")
def _(ws: Workspace) -> Args:
    ws.scale_columns("grf", 0.0, 1)
    return analyze(ws)


@case("grf-sign-flipped", 2, "")
def _(ws: Workspace) -> Args:
    ws.scale_columns("grf", -1.0, 1)
    return analyze(ws)


@case("grf-in-degrees-header", 7, "")
def _(ws: Workspace) -> Args:
    ws.replace("grf", "inDegrees=no", "inDegrees=maybe")
    return analyze(ws)


# --- C3D ---------------------------------------------------------------------------------------


def _session_on_c3d(ws: Workspace) -> None:
    def change(config: dict) -> None:
        for trial in config["trials"]:
            if trial["name"] == "stoop_5kg_device":
                trial["markers"] = "stoop.c3d"

    ws.session(change)


for _fraction in (0.05, 0.25, 0.5, 0.75, 0.9, 0.99):

    def _c3d_cut(ws: Workspace, f: float = _fraction) -> Args:
        ws.truncate("c3d", f)
        return retarget(ws, "c3d")

    CASES.append(Case(f"c3d-truncated-{int(_fraction * 100)}pct", 3, _c3d_cut, ("stoop.c3d",)))


@case("c3d-truncated-in-a-session", 3, "stoop.c3d")
def _(ws: Workspace) -> Args:
    _session_on_c3d(ws)
    ws.truncate("c3d", 0.5)
    return analyze(ws)


for _where, _count in ((0.0, 2), (0.0005, 4), (0.002, 64), (0.01, 256), (0.5, 64), (0.8, 4096)):

    def _c3d_flip(ws: Workspace, w: float = _where, c: int = _count) -> Args:
        ws.flip_bytes("c3d", w, c)
        return retarget(ws, "c3d")

    # Bytes 156-159 lie in the header's reserved words, which no reader uses: the markers read
    # back unchanged, so the file is valid after all.
    _harmless = _where == 0.0005
    CASES.append(
        Case(
            f"c3d-flipped-{_count}-bytes-at-{_where}",
            3,
            _c3d_flip,
            ("verdict",) if _harmless else ("stoop.c3d",),
            "accepted" if _harmless else "error",
        )
    )


@case("c3d-flipped-in-a-session", 3, "stoop.c3d")
def _(ws: Workspace) -> Args:
    _session_on_c3d(ws)
    ws.flip_bytes("c3d", 0.5, 64)
    return analyze(ws)


@case("c3d-empty", 3, "stoop.c3d")
def _(ws: Workspace) -> Args:
    ws.write("c3d", b"")
    return retarget(ws, "c3d")


@case("c3d-random-bytes", 3, "stoop.c3d")
def _(ws: Workspace) -> Args:
    ws.write("c3d", random.Random(5).randbytes(50_000))
    return retarget(ws, "c3d")


@case("c3d-is-a-trc", 7, "stoop.c3d")
def _(ws: Workspace) -> Args:
    shutil.copy(ws.path("trc"), ws.path("c3d"))
    return retarget(ws, "c3d")


@case("trc-is-a-c3d", 7, "markers.trc")
def _(ws: Workspace) -> Args:
    shutil.copy(ws.path("c3d"), ws.path("trc"))
    return retarget(ws)


@case("c3d-in-metres-labelled-mm", 2, "stoop.c3d")
def _(ws: Workspace) -> Args:
    from exobench.io.c3d import write_c3d
    from exobench.io.trc import read_trc

    markers = read_trc(ws.path("trc"))
    write_c3d(ws.path("c3d"), markers.with_positions(markers.positions_m / 1000.0))
    return retarget(ws, "c3d")


# --- The session YAML --------------------------------------------------------------------------


def _session_case(name: str, klass: int, change: Callable[[dict], object], *mentions: str) -> None:
    def build(ws: Workspace) -> Args:
        ws.session(change)
        return analyze(ws)

    CASES.append(Case(f"session-{name}", klass, build, mentions))


def _parent(config: dict, path: str) -> tuple[dict | list, str | int]:
    """The mapping or list holding a dotted path's last key (list indices are numbers)."""
    *parents, last = path.split(".")
    node: dict | list = config
    for key in parents:
        node = node[int(key)] if isinstance(node, list) else node[key]
    return node, int(last) if isinstance(node, list) else last


def _set(path: str, value: object) -> Callable[[dict], None]:
    def change(config: dict) -> None:
        node, key = _parent(config, path)
        node[key] = value

    return change


def _drop(path: str) -> Callable[[dict], None]:
    def change(config: dict) -> None:
        node, key = _parent(config, path)
        del node[key]

    return change


for _name, _klass, _change, _mentions in [
    ("height-zero", 5, _set("subject.height_m", 0.0), ("height_m",)),
    ("height-in-cm", 2, _set("subject.height_m", 175.0), ("height_m",)),
    ("height-nan", 5, _set("subject.height_m", float("nan")), ("height_m",)),
    ("mass-negative", 5, _set("subject.mass_kg", -75.0), ("mass_kg",)),
    ("mass-inf", 5, _set("subject.mass_kg", float("inf")), ("mass_kg",)),
    ("mass-in-grams", 2, _set("subject.mass_kg", 75000.0), ("mass_kg",)),
    ("sex-unknown", 6, _set("subject.sex", "robot"), ("sex",)),
    ("subject-missing", 6, _drop("subject"), ("subject",)),
    ("height-a-string", 6, _set("subject.height_m", "tall"), ("height_m",)),
    ("channels-empty", 6, _set("emg.channels", []), ("channels",)),
    ("channel-not-in-file", 7, _set("emg.channels", ["ES_right", "RF_left"]), ("RF_left",)),
    ("channels-duplicate", 5, _set("emg.channels", ["ES_right", "ES_right"]), ("ES_right",)),
    ("powerline-nan", 5, _set("emg.settings.powerline_hz", float("nan")), ("powerline_hz",)),
    ("powerline-zero", 6, _set("emg.settings.powerline_hz", 0.0), ("powerline_hz",)),
    ("powerline-above-nyquist", 2, _set("emg.settings.powerline_hz", 5000.0), ("powerline",)),
    ("rest-missing-file", 6, _set("emg.rest", "no_rest.csv"), ("no_rest.csv",)),
    ("rest-is-the-session", 7, _set("emg.rest", "session.yaml"), ("session.yaml",)),
    ("device-mass-inf", 5, _set("device.mass_kg", float("inf")), ("mass_kg",)),
    ("device-mass-negative", 5, _set("device.mass_kg", -5.0), ("mass_kg",)),
    ("device-offset-nan", 5, _set("device.offset_m.0", float("nan")), ("offset_m",)),
    ("device-offset-short", 6, _set("device.offset_m", [0.1, 0.2]), ("offset_m",)),
    ("device-offset-in-mm", 2, _set("device.offset_m", [-150.0, 0.0, 250.0]), ("offset_m",)),
    ("device-segment-unknown", 6, _set("device.segment", "wing"), ("wing",)),
    ("trials-empty", 6, _set("trials", []), ("trials",)),
    ("trials-a-mapping", 6, _set("trials", {"a": 1}), ("trials",)),
    ("trial-duplicate-name", 5, _set("trials.1.name", "stoop_5kg_nodevice"), ("stoop_5kg",)),
    ("trial-load-negative", 5, _set("trials.0.load_kg", -5.0), ("load_kg",)),
    ("trial-load-nan", 5, _set("trials.0.load_kg", float("nan")), ("load_kg",)),
    ("trial-load-inf", 5, _set("trials.0.load_kg", float("inf")), ("load_kg",)),
    ("trial-load-a-tonne", 2, _set("trials.0.load_kg", 1000.0), ("load_kg",)),
    ("trial-device-maybe", 6, _set("trials.0.device", "maybe"), ("device",)),
    ("trial-markers-missing", 6, _set("trials.0.markers", "gone.trc"), ("gone.trc",)),
    ("trial-markers-is-emg", 7, _set("trials.0.markers", "stoop_5kg_device_emg.csv"), ("emg",)),
    ("trial-markers-unknown-suffix", 7, _set("trials.0.markers", "truth.json"), ("truth.json",)),
    ("trial-emg-is-markers", 7, _set("trials.0.emg", "stoop_5kg_device_markers.trc"), ("trc",)),
    ("trial-emg-missing", 6, _drop("trials.0.emg"), ("emg",)),
    ("trial-no-markers", 6, _drop("trials.0.markers"), ("markers",)),
    ("trial-plates-are-markers", 7, _set("trials.0.force_plates", "stoop.c3d"), ("stoop.c3d",)),
    ("trial-path-outside", 7, _set("trials.0.emg", "../../../../etc/passwd"), ("passwd",)),
    ("trial-unknown-key", 6, _set("trials.0.weight_kg", 5.0), ("weight_kg",)),
    ("top-level-typo", 6, _set("trails", []), ("trails",)),
    ("truth-missing-file", 6, _set("truth", "gone.json"), ("gone.json",)),
    ("only-device-trials", 7, lambda c: c.__setitem__("trials", c["trials"][1:]), ("device",)),
    ("gap-max-negative", 5, _set("marker_gap_max_s", -1.0), ("marker_gap_max_s",)),
    ("cutoff-above-nyquist", 2, _set("kinematics_cutoff_hz", 500.0), ("cutoff",)),
]:
    _session_case(_name, _klass, _change, *_mentions)


def _raw_session(name: str, klass: int, content: bytes | str, *mentions: str) -> None:
    def build(ws: Workspace) -> Args:
        ws.write("session.yaml", content)
        return analyze(ws)

    CASES.append(Case(f"session-{name}", klass, build, mentions))


_raw_session("empty-file", 6, "", "session.yaml")
_raw_session("a-list", 6, "- subject\n- trials\n", "session.yaml")
_raw_session("yaml-syntax-error", 6, "subject: {height_m: 1.75\ntrials: [\n", "session.yaml")
_raw_session("tab-indented", 7, "subject:\n\theight_m: 1.75\n", "session.yaml")
_raw_session("not-utf8", 4, b"subject:\n  sex: m\xe4nnlich\n", "UTF-8")
_raw_session("utf16", 7, "subject: {}\n".encode("utf-16"), "session.yaml")
_raw_session("binary", 4, random.Random(11).randbytes(4000), "session.yaml")
_raw_session(
    "alias-bomb",
    7,
    "a: &a [x, x, x, x, x, x, x, x, x]\nb: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a]\n"
    "c: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b]\nd: &d [*c, *c, *c, *c, *c, *c, *c, *c, *c]\n"
    "e: &e [*d, *d, *d, *d, *d, *d, *d, *d, *d]\nf: &f [*e, *e, *e, *e, *e, *e, *e, *e, *e]\n"
    "g: &g [*f, *f, *f, *f, *f, *f, *f, *f, *f]\nh: [*g, *g, *g, *g, *g, *g, *g, *g, *g]\n",
    "session.yaml",
)
_raw_session("python-tag", 7, "subject: !!python/object/apply:os.system [ls]\n", "session.yaml")


@case("session-duplicate-key", 5, "given twice")
def _(ws: Workspace) -> Args:
    ws.edit("session.yaml", lambda t: t.replace("subject:\n", "truth: truth.json\nsubject:\n", 1))
    return analyze(ws)


@case("session-is-a-folder", 6, "folder")
def _(ws: Workspace) -> Args:
    return ["human", "analyze", ws.inputs / "session", "--out", ws.out]


@case("session-missing", 6, "nowhere.yaml")
def _(ws: Workspace) -> Args:
    return ["human", "analyze", ws.inputs / "nowhere.yaml", "--out", ws.out]


# --- The truth ---------------------------------------------------------------------------------

for _name, _content in [
    ("empty", ""),
    ("not-json", "{gains: 1"),
    ("a-list", "[1, 2]"),
    ("lacks-gains", '{"trials": {}}'),
    ("lacks-trial", '{"gains_Nm_per_V": {}, "trials": {}}'),
    ("nan", '{"gains_Nm_per_V": NaN, "trials": {}}'),
]:

    def _truth(ws: Workspace, c: str = _content) -> Args:
        ws.write("truth", c)
        return analyze(ws)

    CASES.append(Case(f"truth-{_name}", 4, _truth, ("truth.json",)))


@case("truth-not-utf8", 4, "truth.json")
def _(ws: Workspace) -> Args:
    ws.write("truth", b'{"gains_Nm_per_V": "\xff"}')
    return analyze(ws)


@case("truth-times-garbled", 4, "truth.json")
def _(ws: Workspace) -> Args:
    import json

    truth = json.loads(ws.text("truth"))
    truth["trials"]["stoop_5kg_device"]["times_s"] = "soon"
    ws.write("truth", json.dumps(truth))
    return analyze(ws)


# --- Robot descriptions ------------------------------------------------------------------------

KNEE = 'effort="100.0" lower="0.0" upper="2.61799387799"'
URDF_BREAKAGES: list[tuple[str, int, str, str, str]] = [
    # name, class, old, new, mention
    ("mass-negative", 5, '<mass value="3.0"/>', '<mass value="-3.0"/>', "mass"),
    ("mass-zero-everywhere", 5, "", "", "mass"),
    ("mass-nan", 5, '<mass value="3.0"/>', '<mass value="nan"/>', "nan"),
    ("mass-inf", 5, '<mass value="3.0"/>', '<mass value="inf"/>', "inf"),
    ("mass-text", 4, '<mass value="3.0"/>', '<mass value="three"/>', "three"),
    ("limits-reversed", 5, KNEE, 'effort="100.0" lower="2.6" upper="0.0"', "lower"),
    ("effort-negative", 5, KNEE, 'effort="-100.0" lower="0.0" upper="2.61799387799"', "effort"),
    ("limit-nan", 5, KNEE, 'effort="100.0" lower="nan" upper="2.61799387799"', "nan"),
    ("inertia-not-pd", 5, 'ixx="', 'ixx="-', "inerti"),
    ("broken-xml", 4, "</robot>", "", "robot.urdf"),
    ("not-a-robot", 7, "<robot", "<sdf", "robot.urdf"),
    ("joint-renamed", 7, '"WAIST_P"', '"WAIST_PITCH"', "WAIST_P"),
    ("mesh-missing", 7, ".dae", ".missing.dae", "missing"),
    ("unknown-parent", 7, '<parent link="PELVIS_S"/>', '<parent link="NOWHERE"/>', "NOWHERE"),
]


def _register_urdf() -> None:
    for name, klass, old, new, mention in URDF_BREAKAGES:

        def build(ws: Workspace, o: str = old, n: str = new, nm: str = name) -> Args:
            if nm == "mass-zero-everywhere":
                ws.sub("urdf", r'<mass value="[^"]*"/>', '<mass value="0"/>', count=0)
            elif nm == "inertia-not-pd":
                ws.sub("urdf", r'ixx="[^"]*"', 'ixx="-1.0"')
            else:
                ws.replace("urdf", o, n)
            return stand(ws, "--urdf", ws.path("urdf"))

        CASES.append(Case(f"urdf-{name}", klass, build, (mention,)))


_register_urdf()


@case("urdf-empty", 4, "robot.urdf")
def _(ws: Workspace) -> Args:
    ws.write("urdf", "")
    return stand(ws, "--urdf", ws.path("urdf"))


@case("urdf-is-a-session", 7, "session.yaml")
def _(ws: Workspace) -> Args:
    return stand(ws, "--urdf", ws.path("session.yaml"))


# --- Configs of the robot's commands -----------------------------------------------------------


def _config_case(command: str, name: str, klass: int, content: str | bytes, *mentions: str) -> None:
    file = {"evaluate": "evaluate.yaml", "run": "run.yaml", "contact": "contact.yaml"}.get(
        command, f"{command}.yaml"
    )

    def build(ws: Workspace) -> Args:
        path = ws.write(file, content)
        if command == "stand":
            return stand(ws, "--config", path)
        if command == "hold":
            return ["sim", "hold", "--config", path, "--no-snapshot", "--out", ws.out, "--quiet"]
        if command == "validate":
            return ["validate", "--config", path, "--out", ws.out, "--quiet"]
        if command == "calibrate":
            return ["calibrate", "--config", path, "--out", ws.out, "--quiet"]
        if command == "contact-sweep":
            return ["contact-sweep", path, "--out", ws.out, "--quiet"]
        return [command, path, "--out", ws.out, "--quiet"]

    CASES.append(Case(f"{command}-config-{name}", klass, build, mentions))


for _command, _name, _klass, _content, _mentions in [
    ("evaluate", "unknown-key", 6, "duraton_s: 18\n", ("duraton_s",)),
    ("evaluate", "load-negative", 5, "conditions: [{name: a, load_kg: -4}]\n", ("load_kg",)),
    ("evaluate", "load-a-tonne", 2, "conditions: [{name: a, load_kg: 1000}]\n", ("load_kg",)),
    ("evaluate", "load-nan", 5, "conditions: [{name: a, load_kg: .nan}]\n", ("load_kg",)),
    ("evaluate", "conditions-empty", 6, "conditions: []\n", ("conditions",)),
    ("evaluate", "condition-no-name", 6, "conditions: [{load_kg: 4}]\n", ("name",)),
    ("evaluate", "duration-zero", 5, "duration_s: 0\n", ("duration_s",)),
    ("evaluate", "duration-a-year", 2, "duration_s: 3.2e7\n", ("duration_s",)),
    ("evaluate", "device-unknown", 6, "device: {type: jetpack}\n", ("jetpack",)),
    (
        "evaluate",
        "pressure-negative",
        5,
        "device: {type: pneumatic-lumbar, target_pressure_MPa: -1}\n",
        ("pressure",),
    ),
    (
        "evaluate",
        "pressure-in-kpa",
        2,
        "device: {type: pneumatic-lumbar, target_pressure_MPa: 300}\n",
        ("pressure",),
    ),
    ("evaluate", "step1-unknown", 6, "step1: teleport\n", ("step1",)),
    ("evaluate", "a-list", 6, "- duration_s: 18\n", ("evaluate.yaml",)),
    ("evaluate", "a-number", 6, "42\n", ("evaluate.yaml",)),
    ("evaluate", "null-device", 6, "device: null\n", ("device",)),
    ("evaluate", "not-utf8", 4, b"duration_s: 18 # \xb0C\n", ("UTF-8",)),
    ("evaluate", "duplicate-key", 5, "duration_s: 18\nduration_s: 19\n", ("given twice",)),
    ("evaluate", "string-for-number", 6, "duration_s: eighteen\n", ("duration_s",)),
    ("evaluate", "bool-for-number", 6, "duration_s: true\n", ("duration_s",)),
    (
        "run",
        "schedule-not-sorted",
        5,
        "device: {type: pneumatic-lumbar, schedule: {events: [{time_s: 5, active: true}, "
        "{time_s: 2, active: false}]}}\n",
        ("schedule",),
    ),
    (
        "run",
        "schedule-time-nan",
        5,
        "device: {type: pneumatic-lumbar, schedule: {events: [{time_s: .nan, active: true}]}}\n",
        ("time_s",),
    ),
    ("run", "controller-unknown", 6, "controller: {type: telepathy}\n", ("telepathy",)),
    ("run", "wrist-load-negative", 5, "load_kg_per_wrist: -2\n", ("load_kg_per_wrist",)),
    (
        "run",
        "gain-negative",
        5,
        "controller: {type: vector-field, speed_gain: -1}\n",
        ("speed_gain",),
    ),
    ("stand", "duration-negative", 5, "duration_s: -2\n", ("duration_s",)),
    ("stand", "duration-inf", 5, "duration_s: .inf\n", ("finite number",)),
    ("stand", "load-nan", 5, "load_kg_per_wrist: .nan\n", ("finite number",)),
    ("stand", "duplicate-key", 5, "duration_s: 2\nduration_s: 3\n", ("given twice",)),
    (
        "evaluate",
        "duplicate-conditions",
        5,
        "conditions:\n  - {name: a, load_kg: 4}\n  - {name: a, load_kg: 6}\n",
        ("condition names must be unique",),
    ),
    (
        "evaluate",
        "device-mass-inf",
        5,
        "device: {type: pneumatic-lumbar, frame: {mass_kg: .inf}}\n",
        ("finite number",),
    ),
    ("stand", "seed-float", 6, "sim: {noise: {seed: 1.5}}\n", ("seed",)),
    ("stand", "seed-negative", 5, "sim: {noise: {seed: -3}}\n", ("seed",)),
    ("stand", "seed-huge", 5, "sim: {noise: {seed: 123456789012345678901234567890}}\n", ("seed",)),
    ("hold", "posture-unknown", 6, "posture: handstand\n", ("posture",)),
    (
        "hold",
        "device-inf-stiffness",
        5,
        "device: {type: passive-elastic, stiffness_Nm_per_rad: .inf}\n",
        ("finite",),
    ),
    (
        "contact",
        "link-unknown",
        7,
        "probe: {name: p, link: TAIL, point_in_link_m: [0, 0, 0], direction: [1, 0, 0], "
        "profile: [{time_s: 0, force_N: 0}]}\n",
        ("TAIL",),
    ),
    (
        "contact",
        "direction-zero",
        5,
        "probe: {name: p, link: L_ELBOW_P_S, point_in_link_m: [0, 0, 0], direction: [0, "
        "0, 0], profile: [{time_s: 0, force_N: 0}]}\n",
        ("direction",),
    ),
    (
        "contact",
        "force-nan",
        5,
        "probe: {name: p, link: L_ELBOW_P_S, point_in_link_m: [0, 0, 0], direction: [1, "
        "0, 0], profile: [{time_s: 0, force_N: .nan}]}\n",
        ("force_N",),
    ),
    (
        "contact",
        "point-far-away",
        2,
        "probe: {name: p, link: L_ELBOW_P_S, point_in_link_m: [5, 0, 0], direction: [1, "
        "0, 0], profile: [{time_s: 0, force_N: 0}]}\n",
        ("point",),
    ),
    ("validate", "no-cases", 6, "cases: []\n", ("cases",)),
    ("validate", "duplicate-cases", 5, "cases: [{name: a}, {name: a}]\n", ("unique",)),
    (
        "validate",
        "noise-negative",
        5,
        "cases: [{name: a, joint_torque_noise_Nm: -1}]\n",
        ("noise",),
    ),
    ("validate", "friction-inf", 5, "cases: [{name: a, friction_Nm: .inf}]\n", ("finite",)),
    ("calibrate", "unknown-key", 6, "sweeep: 1\n", ("sweeep",)),
]:
    _config_case(_command, _name, _klass, _content, *_mentions)


# --- Command-line options ----------------------------------------------------------------------

for _name, _klass, _args, _mention in [
    ("seed-negative", 5, ["--seed", "-1"], "seed"),
    ("seed-text", 6, ["--seed", "abc"], "--seed"),
    ("seed-past-64-bits", 5, ["--seed", str(2**70)], "seed"),
    ("duration-nan", 5, ["--duration", "nan"], "duration"),
    ("duration-negative", 5, ["--duration", "-1"], "duration"),
    ("load-inf", 5, ["--load-kg-per-wrist", "inf"], "load"),
    ("unknown-option", 6, ["--sead", "1"], "--sead"),
]:

    def _option(ws: Workspace, a: list[str] = _args) -> Args:
        return ["sim", "stand", *a, "--no-snapshot", "--out", ws.out, "--quiet"]

    CASES.append(Case(f"option-stand-{_name}", _klass, _option, (_mention,)))

for _name, _klass, _args, _mention in [
    ("schedule-nan", 5, ["--schedule", "on=nan"], "schedule"),
    ("schedule-garbage", 6, ["--schedule", "sometimes"], "schedule"),
    ("schedule-negative-time", 5, ["--schedule", "on=-2"], "schedule"),
    ("device-unknown", 6, ["--device", "jetpack"], "jetpack"),
    ("posture-unknown", 6, ["--posture", "handstand"], "handstand"),
]:

    def _hold(ws: Workspace, a: list[str] = _args) -> Args:
        return ["sim", "hold", *a, "--no-snapshot", "--out", ws.out, "--quiet"]

    CASES.append(Case(f"option-hold-{_name}", _klass, _hold, (_mention,)))

for _name, _klass, _args, _mention in [
    ("load-negative", 5, ["--load-kg", "-5"], "load"),
    ("load-nan", 5, ["--load-kg", "nan"], "load"),
    ("person-mass-zero", 5, ["--person-mass-kg", "0"], "mass"),
    ("person-mass-inf", 5, ["--person-mass-kg", "inf"], "mass"),
    ("frame-step-zero", 5, ["--frame-step", "0"], "frame-step"),
    ("frame-step-past-the-end", 5, ["--frame-step", "100000"], "frame"),
    ("markers-map-missing", 6, ["--markers", "nowhere.yaml"], "nowhere.yaml"),
    ("up-axis-bad", 6, ["--up-axis", "w"], "--up-axis"),
]:

    def _retarget_option(ws: Workspace, a: list[str] = _args) -> Args:
        return ["retarget", ws.path("trc"), *a, "--out", ws.out, "--quiet"]

    CASES.append(Case(f"option-retarget-{_name}", _klass, _retarget_option, (_mention,)))


@case("option-retarget-trial-unknown", 6, "stoop_99kg")
def _(ws: Workspace) -> Args:
    return ["retarget", ws.path("session.yaml"), "--trial", "stoop_99kg", "--out", ws.out]


@case("option-retarget-session-without-trial", 6, "--trial")
def _(ws: Workspace) -> Args:
    return ["retarget", ws.path("session.yaml"), "--out", ws.out]


@case("option-chain-trial-unknown", 6, "stoop_99kg")
def _(ws: Workspace) -> Args:
    return ["chain", "--session", ws.path("session.yaml"), "--trial", "stoop_99kg", "--out", ws.out]


@case("option-chain-pressure-negative", 5, "pressure")
def _(ws: Workspace) -> Args:
    return ["chain", "--pressure-MPa", "-0.3", "--out", ws.out, "--quiet"]


@case("option-validate-seeds-zero", 5, "--seeds")
def _(ws: Workspace) -> Args:
    return ["validate", "--seeds", "0", "--out", ws.out]


@case("option-validate-workers-zero", 5, "--workers")
def _(ws: Workspace) -> Args:
    return ["validate", "--workers", "0", "--out", ws.out]


@case("option-sweep-count-zero", 5, "--count")
def _(ws: Workspace) -> Args:
    return ["contact-sweep", "--count", "0", "--out", ws.out]


@case("option-run-duration-inf", 5, "duration")
def _(ws: Workspace) -> Args:
    return ["run", ws.path("run.yaml"), "--duration", "inf", "--no-render", "--out", ws.out]


@case("option-robot-info-urdf-missing", 6, "gone.urdf")
def _(ws: Workspace) -> Args:
    return ["robot", "info", "--urdf", ws.inputs / "gone.urdf"]


# --- Marker maps -------------------------------------------------------------------------------

for _name, _content, _mention in [
    ("unknown-landmark", "markers: {C7: NECK_BONE}\n", "NECK_BONE"),
    ("not-a-mapping", "- C7\n", "map.yaml"),
    ("unknown-key", "markerz: {C7: C7}\n", "markerz"),
    ("duplicate-key", "markers:\n  C7: C7\n  C7: T10\n", "given twice"),
    ("unmapped-marker", "markers: {C7: C7}\n", "T10"),
]:

    def _map(ws: Workspace, c: str = _content) -> Args:
        path = ws.write("map.yaml", c)
        return ["retarget", ws.path("trc"), "--markers", path, "--out", ws.out, "--quiet"]

    CASES.append(Case(f"marker-map-{_name}", 7, _map, (_mention,)))


# --- Output folders and --overwrite ------------------------------------------------------------


@case("out-dot-overwrite", 1, "current folder")
def _(ws: Workspace) -> Args:
    return [*stand(ws)[:-3], "--out", ".", "--overwrite", "--quiet"]


@case("out-parent-overwrite", 1, "current folder")
def _(ws: Workspace) -> Args:
    return [*stand(ws)[:-3], "--out", "..", "--overwrite", "--quiet"]


@case("out-root-overwrite", 1, "/")
def _(ws: Workspace) -> Args:
    return [*stand(ws)[:-3], "--out", "/", "--overwrite", "--quiet"]


@case("out-is-the-session-folder", 1, "holds the run's input")
def _(ws: Workspace) -> Args:
    return [
        "human",
        "analyze",
        ws.path("session.yaml"),
        "--out",
        ws.inputs / "session",
        "--overwrite",
    ]


@case("out-holds-the-urdf", 1, "holds the run's input")
def _(ws: Workspace) -> Args:
    return [*stand(ws, "--urdf", ws.path("urdf"))[:-3], "--out", ws.inputs, "--overwrite"]


@case("out-not-a-run-overwrite", 1, "not one")
def _(ws: Workspace) -> Args:
    ws.write("mine/thesis.tex", "years of work")
    return [*stand(ws)[:-3], "--out", ws.inputs / "mine", "--overwrite"]


@case("out-exists-no-overwrite", 1, "exists")
def _(ws: Workspace) -> Args:
    ws.write("mine/thesis.tex", "years of work")
    return [*stand(ws)[:-3], "--out", ws.inputs / "mine"]


@case("out-is-a-file", 1, "robot.urdf")
def _(ws: Workspace) -> Args:
    return [*stand(ws)[:-3], "--out", ws.path("urdf"), "--overwrite"]


@case("out-under-a-file", 1, "robot.urdf")
def _(ws: Workspace) -> Args:
    return [*stand(ws)[:-3], "--out", ws.path("urdf") / "run"]


@case("out-name-too-long", 1, "")
def _(ws: Workspace) -> Args:
    return [*stand(ws)[:-3], "--out", ws.root / ("r" * 300)]


@case("out-fake-marker-is-a-folder", 1, "")
def _(ws: Workspace) -> Args:
    (ws.inputs / "mine" / ".exobench-run").mkdir(parents=True)
    ws.write("mine/thesis.tex", "years of work")
    return [*stand(ws)[:-3], "--out", ws.inputs / "mine", "--overwrite"]


@case("out-symlink-to-inputs", 1, "")
def _(ws: Workspace) -> Args:
    (ws.root / "link").symlink_to(ws.inputs)
    return [*stand(ws, "--urdf", ws.path("urdf"))[:-3], "--out", ws.root / "link", "--overwrite"]


@case("bench-out-folder", 1, "folder")
def _(ws: Workspace) -> Args:
    return ["bench", "--out", ws.inputs]


@case("bench-out-under-a-file", 1, "robot.urdf")
def _(ws: Workspace) -> Args:
    return ["bench", "--out", ws.path("urdf") / "b.json"]


@case("report-not-a-run", 6, "not an evaluation run")
def _(ws: Workspace) -> Args:
    return ["report", ws.inputs]


@case("report-a-file", 6, "robot.urdf")
def _(ws: Workspace) -> Args:
    return ["report", ws.path("urdf")]


@case("report-a-stand-run", 6, "evaluation")
def _(ws: Workspace) -> Args:
    run = ws.inputs / "stand"
    run.mkdir()
    (run / ".exobench-run").write_text("")
    (run / "summary.json").write_text('{"kind": "stand"}')
    return ["report", run]


@case("report-garbled-summary", 4, "summary.json")
def _(ws: Workspace) -> Args:
    run = ws.inputs / "evaluation"
    run.mkdir()
    (run / ".exobench-run").write_text("")
    (run / "summary.json").write_text("{garbled")
    (run / "config.yaml").write_text("duration_s: 18\n")
    return ["report", run]


@case("grf-nrows-fewer-than-held", 2, "nRows")
def _(ws: Workspace) -> Args:
    ws.replace("grf", "nRows=500", "nRows=300")
    return analyze(ws)


@case("trc-cut-at-a-row-end", 3, "declares 500 frames", expect="warning")
def _(ws: Workspace) -> Args:
    # A TRC cut after a whole row reads as what it holds (shared test files are cut so), with
    # a warning; the analysis of what is there is right.
    ws.edit_rows("trc", lambda rows: rows[:400])
    return analyze(ws)


@case("session-only-nodevice-trials", 7, "no trial with the device", expect="accepted")
def _(ws: Workspace) -> Args:
    # Gains from no-device trials alone are a calibration: valid, and the verdict draws no
    # conclusion on the device (assumption2_holds false, "no trial with the device").
    ws.session(lambda c: c.__setitem__("trials", c["trials"][:1]))
    return analyze(ws)


@case("stand-config-is-a-folder", 6, "is a folder")
def _(ws: Workspace) -> Args:
    return stand(ws, "--config", ws.inputs)


@case("grf-in-kilonewtons-downgraded", 2, "analysed without its force plates", expect="warning")
def _(ws: Workspace) -> Args:
    # `force_plate_mismatch: warn` turns plates that do not carry the body into a warning, and
    # the trial is analysed top-down only.
    ws.scale_columns("grf", 0.001, 1)
    ws.session(lambda c: c.__setitem__("force_plate_mismatch", "warn"))
    return analyze(ws)


@case("grf-shifted-downgraded", 2, "analysed without its force plates", expect="warning")
def _(ws: Workspace) -> Args:
    ws.shift_time("grf", 100.0)
    ws.session(lambda c: c.__setitem__("force_plate_mismatch", "warn"))
    return analyze(ws)


@case("emg-clipped-downgraded", 2, "run directory", expect="accepted")
def _(ws: Workspace) -> Args:
    # `emg.settings.bad_channels: warn` analyses clipped EMG anyway (the summary lists them).
    _clip_emg(ws)
    ws.session(lambda c: c["emg"]["settings"].__setitem__("bad_channels", "warn"))
    return analyze(ws)


def _session_on_kinematics(ws: Workspace) -> None:
    """The device trial read from its joint angles (.mot) instead of its markers."""

    def change(config: dict) -> None:
        for trial in config["trials"]:
            if trial["name"] == "stoop_5kg_device":
                del trial["markers"]
                trial["kinematics"] = "stoop_5kg_device_truth_kinematics.mot"

    ws.session(change)


@case("mot-valid-angles", 7, "run directory", expect="accepted")
def _(ws: Workspace) -> Args:
    _session_on_kinematics(ws)
    return analyze(ws)


@case("mot-degrees-marked-radians", 2, "truth_kinematics.mot", "inDegrees")
def _(ws: Workspace) -> Args:
    _session_on_kinematics(ws)
    ws.replace("mot", "inDegrees=yes", "inDegrees=no")
    return analyze(ws)


@case("mot-nan-angle", 4, "truth_kinematics.mot", "NaN")
def _(ws: Workspace) -> Args:
    _session_on_kinematics(ws)
    ws.set_cell("mot", 40, 8, "nan")
    return analyze(ws)


@case("mot-coordinate-missing", 7, "truth_kinematics.mot", "lumbar_flexion")
def _(ws: Workspace) -> Args:
    _session_on_kinematics(ws)
    ws.replace("mot", "\tlumbar_flexion\t", "\tlumbar_flex\t")
    return analyze(ws)


@case("mot-time-reversed", 2, "truth_kinematics.mot", "time")
def _(ws: Workspace) -> Args:
    _session_on_kinematics(ws)
    ws.edit_rows("mot", lambda rows: rows[::-1])
    return analyze(ws)


@case("out-on-a-pseudo-filesystem", 1, "cannot create")
def _(ws: Workspace) -> Args:
    return [*stand(ws)[:-3], "--out", "/proc/exobench-run"]


@case("trc-with-a-byte-order-mark", 7, "run directory", expect="accepted")
def _(ws: Workspace) -> Args:
    # Windows tools write a UTF-8 byte order mark first: valid after all.
    ws.write("trc", b"\xef\xbb\xbf" + ws.path("trc").read_bytes())
    return analyze(ws)


@case("emg-with-a-byte-order-mark", 7, "run directory", expect="accepted")
def _(ws: Workspace) -> Args:
    ws.write("emg", b"\xef\xbb\xbf" + ws.path("emg").read_bytes())
    return analyze(ws)


@case("trc-with-windows-line-ends", 7, "run directory", expect="accepted")
def _(ws: Workspace) -> Args:
    ws.write("trc", ws.path("trc").read_bytes().replace(b"\n", b"\r\n"))
    return analyze(ws)


@case("emg-semicolon-separated", 7, "stoop_5kg_device_emg.csv", "semicolons")
def _(ws: Workspace) -> Args:
    ws.edit("emg", lambda t: t.replace(",", ";"))
    return analyze(ws)


@case("emg-with-an-index-column", 7, "stoop_5kg_device_emg.csv", "no name")
def _(ws: Workspace) -> Args:
    lines = ws.text("emg").splitlines()
    ws.write("emg", "\n".join([f",{lines[0]}"] + [f"{i},{r}" for i, r in enumerate(lines[1:])]))
    return analyze(ws)


@case("session-trial-name-escapes-the-run", 1, "trials.0.name")
def _(ws: Workspace) -> Args:
    # Trial names name output files: one with a path in it would write outside the run.
    ws.session(lambda c: c["trials"][0].__setitem__("name", "../../escaped"))
    return analyze(ws)


@case("session-two-trials-one-recording", 5, "emg files must be unique")
def _(ws: Workspace) -> Args:
    ws.session(lambda c: c["trials"][1].__setitem__("emg", c["trials"][0]["emg"]))
    return analyze(ws)


@case("mot-radians-marked-degrees", 2, "truth_kinematics.mot", "radians")
def _(ws: Workspace) -> Args:
    _session_on_kinematics(ws)
    ws.scale_columns("mot", 3.141592653589793 / 180.0, 4)
    return analyze(ws)


@case("trc-lower-body-markers-only", 7, "stoop_5kg_device_markers.trc", "C7")
def _(ws: Workspace) -> Args:
    # A gait lab's lower-body set: the trunk's markers the lumbar moment needs are absent.
    from exobench.io.trc import read_trc, write_trc

    markers = read_trc(ws.path("trc"))
    legs = [
        n
        for n in markers.names
        if n[1:] in ("ASI", "PSI", "THI", "KNE", "TIB", "ANK", "HEE", "TOE")
    ]
    write_trc(ws.path("trc"), markers.select(legs))
    return analyze(ws)


@case("c3d-every-marker-invalid", 7, "stoop.c3d", "no marker is seen")
def _(ws: Workspace) -> Args:
    # Every sample flagged invalid (residual -1): a recording of nothing.
    import numpy as np

    from exobench.io.c3d import write_c3d
    from exobench.io.trc import read_trc

    markers = read_trc(ws.path("trc"))
    write_c3d(ws.path("c3d"), markers.with_positions(np.full_like(markers.positions_m, np.nan)))
    _session_on_c3d(ws)
    return analyze(ws)


def _bow(ws: Workspace) -> Args:
    """`exobench evaluate` of a recorded motion (the workspace's bow, `bow.csv`)."""
    return ["evaluate", ws.path("evaluate_bow.yaml"), "--out", ws.out, "--quiet"]


for _name, _klass, _breaks, _mentions in [
    ("missing", 6, lambda ws: ws.path("bow.csv").unlink(), ("bow.csv", "does not exist")),
    ("empty", 4, lambda ws: ws.write("bow.csv", ""), ("bow.csv",)),
    ("garbage", 4, lambda ws: ws.write("bow.csv", random.Random(2).randbytes(3000)), ("bow.csv",)),
    ("nan-angle", 4, lambda ws: ws.set_cell("bow.csv", 20, 5, "nan"), ("bow.csv", "finite")),
    ("inf-angle", 4, lambda ws: ws.set_cell("bow.csv", 20, 5, "inf"), ("bow.csv", "finite")),
    ("text-cell", 4, lambda ws: ws.set_cell("bow.csv", 20, 5, "n/a"), ("bow.csv",)),
    (
        "short-row",
        4,
        lambda ws: ws.edit_rows("bow.csv", lambda r: [*r[:9], r[9][:20], *r[10:]]),
        ("bow.csv",),
    ),
    (
        "time-reversed",
        2,
        lambda ws: ws.edit_rows("bow.csv", lambda r: r[::-1]),
        ("bow.csv", "increase"),
    ),
    (
        "unknown-joint",
        7,
        lambda ws: ws.replace("bow.csv", "jointAngles_WAIST_P_rad", "jointAngles_TAIL_rad"),
        ("TAIL",),
    ),
    (
        "in-degrees",
        2,
        lambda ws: ws.scale_columns("bow.csv", 57.29577951308232, 1),
        ("bow.csv", "limit"),
    ),
    ("one-sample", 2, lambda ws: ws.edit_rows("bow.csv", lambda r: r[:1]), ("bow.csv",)),
    (
        "is-a-folder",
        6,
        lambda ws: (ws.path("bow.csv").unlink(), ws.path("bow.csv").mkdir()),
        ("folder",),
    ),
]:

    def _motion(ws: Workspace, b: Callable[[Workspace], object] = _breaks) -> Args:
        b(ws)
        return _bow(ws)

    CASES.append(Case(f"motion-trajectory-{_name}", _klass, _motion, _mentions))


@case("motion-own-share-missing", 6, "share.csv")
def _(ws: Workspace) -> Args:
    ws.edit(
        "evaluate_bow.yaml",
        lambda t: t.replace("{trajectory: bow.csv}", "{trajectory: bow.csv, own_share: share.csv}"),
    )
    return _bow(ws)


@case("urdf-mesh-garbled", 4, "R_HIP_R_S.dae", "cannot read mesh")
def _(ws: Workspace) -> Args:
    # A mesh file that is not a mesh (a copy cut short, a download error page).
    ws.write("R_HIP_R_S.dae", "<html><body>404 Not Found</body></html>\n")
    old = ws.text("urdf").split('filename="', 1)[1].split('"', 1)[0]
    assert old.endswith("R_HIP_R_S.dae")
    ws.replace("urdf", old, str(ws.path("R_HIP_R_S.dae")), count=2)
    return stand(ws, "--urdf", ws.path("urdf"))


@case("trc-in-centimetres", 7, "run directory", expect="accepted")
def _(ws: Workspace) -> Args:
    # Centimetres, said so in the header: valid after all.
    ws.scale_columns("trc", 0.1, 2)
    _trc_header(ws, "Units", "cm")
    return analyze(ws)


@case(
    "grf-centre-of-pressure-missing-under-load", 2, "stoop_5kg_device_grf.mot", "centre of pressure"
)
def _(ws: Workspace) -> Args:
    ws.set_cell("grf", 40, 4, "nan")
    return analyze(ws)


@case("grf-centre-of-pressure-missing-off-the-plate", 7, "run directory", expect="accepted")
def _(ws: Workspace) -> Args:
    # No force, no centre of pressure: a plate nobody stands on, valid after all.
    def unload(rows: list[str]) -> list[str]:
        cells = rows[40].split("\t")
        cells[1:7] = ["0", "0", "0", "nan", "nan", "nan"]
        rows[40] = "\t".join(cells)
        return rows

    ws.edit_rows("grf", unload)
    return analyze(ws)
