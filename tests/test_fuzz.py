"""Fuzzing the readers and the ``ladar`` command with hypothesis.

The seeds are files the package writes itself: two short simulated CARMEN logs (``ladar
simulate``: eight ``FLASER`` scans of an LMS-200, eight ``ROBOTLASER1`` scans of the default
360 deg scanner), their true poses (``write_tum``), relations made from them, scene JSON
(``write_scene`` of the built-ins) and a trajectory CSV (``write_trajectory_csv``). Each example
mutates a seed (a token replaced by a drawn value, deleted or duplicated, a line truncated,
deleted, duplicated, swapped or inserted, a prefix put before a line, bytes flipped or inserted,
the file cut short, compressed as ``.bz2`` or ``.gz`` and that cut short or flipped) and feeds
it to a reader or to the command, in-process.

The only outcomes allowed:

* readers: a result, or :class:`~ladar_core.io.FileFormatError` naming the file (and line) in
  one line of at most 300 characters; a plain ``ValueError`` only for a bad argument. Anything
  else (``IndexError``, ``TypeError``, ``OverflowError``, ``RecursionError``, ``MemoryError``, a
  ``RuntimeWarning``, which is made an error here) fails the test.
* the command: exit status 0, or 2 with exactly one stderr line ``ladar <command>: error: ...``
  (the last one; before it only ``ladar: ...`` notes, or argparse's usage) and nothing on
  stdout. Status 3 (an internal error) fails the test, showing the message.

Invariants: lenient CARMEN reading accounts for every laser line (first token ``FLASER`` or
``ROBOTLASER1``, a byte-order mark opening the file removed) exactly once, as a scan or as a
skipped line; strict reading succeeds exactly when lenient reading skips nothing, with the same
scans; poses and time stamps are finite; ``ladar odometry`` writes one TUM row per scan that
lenient reading gives, its stamps non-decreasing, the first scan at the identity; ``ladar
simulate`` writes a log that strict reading accepts, with one true pose per scan.

Bounded and reproducible: ``derandomize=True``, no example database, a few hundred examples in
about a minute. The counts of examples and outcomes are in ``FUZZ_OUTCOMES`` and printed at the
end of the session by ``pytest_terminal_summary`` in ``conftest.py``.
"""

from __future__ import annotations

import atexit
import bz2
import contextlib
import copy
import dataclasses
import gzip
import io
import json
import math
import re
import shutil
import tempfile
import time
import warnings
from collections import Counter
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ladar_core import cli
from ladar_core.frames import relative
from ladar_core.io import (
    FileFormatError,
    read_carmen,
    read_scene,
    read_trajectory_csv,
    read_tum,
    write_scene,
    write_trajectory_csv,
    write_tum,
)
from ladar_core.io.relations import read_relations
from ladar_core.sim.scene import Scene2D, builtin_scene
from ladar_core.sim.scene3d import Scene3D, extrude
from ladar_core.sim.trajectory import Trajectory2D

FUZZ_OUTCOMES: Counter = Counter()
"""``(test, kind)`` -> count: ``"examples"`` run, and the outcomes by kind."""
FUZZ_SECONDS: Counter = Counter()
"""test -> seconds it took (wall clock)."""
FUZZ_CPU_SECONDS: Counter = Counter()
"""test -> CPU seconds of this process it took (the machine may be busy with others)."""
FUZZ_MESSAGES: Counter = Counter()
"""``(test, message with numbers and quoted tokens blanked)`` -> count, for the report."""

MESSAGE_LIMIT = 300
LASER_KINDS = ("FLASER", "ROBOTLASER1")
BOM = "\ufeff"


def _fuzz(examples: int):
    return settings(
        max_examples=examples,
        deadline=None,
        derandomize=True,
        database=None,
        print_blob=False,
        suppress_health_check=[
            HealthCheck.function_scoped_fixture,
            HealthCheck.too_slow,
            HealthCheck.data_too_large,
        ],
    )


def _tally(test: str, kind: str) -> None:
    FUZZ_OUTCOMES[test, kind] += 1


def _note_message(test: str, message: str) -> None:
    text = re.sub(r"/tmp/\S+?(?=[:\s]|$)", "FILE", message)
    text = re.sub(r"'[^']*'|\"[^\"]*\"", "'…'", text)
    text = re.sub(r"[-+]?\d[\d.e+-]*", "N", text)
    FUZZ_MESSAGES[test, text[:110]] += 1


@pytest.fixture(autouse=True)
def _timed(request):
    started, cpu = time.perf_counter(), time.process_time()
    yield
    FUZZ_SECONDS[request.node.name] += time.perf_counter() - started
    FUZZ_CPU_SECONDS[request.node.name] += time.process_time() - cpu


@contextlib.contextmanager
def _warnings_as_errors():
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        yield


# Seeds -----------------------------------------------------------------------------------------


@dataclasses.dataclass(frozen=True)
class Seeds:
    flaser: str  # CARMEN, 8 FLASER lines (LMS-200, 181 beams)
    robotlaser: str  # CARMEN, 8 ROBOTLASER1 lines (LD-OEM 1000, 720 beams)
    truth: str  # TUM, the true poses of the FLASER run
    estimate: str  # TUM, those poses with centimetre noise
    relations: str  # t1 t2 dx dy dz roll pitch yaw, from the true poses
    scenes: dict  # name -> JSON document (dict)
    csv: str  # t,x,y,yaw, 5 poses over 2 s


def _run_cli(argv) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err), _warnings_as_errors():
        try:
            status = cli.main([str(a) for a in argv])
        except SystemExit as exc:  # argparse
            status = ("argparse", exc.code)
    return status, out.getvalue(), err.getvalue()


_SEEDS: list[Seeds] = []


def _seeds() -> Seeds:
    if _SEEDS:
        return _SEEDS[0]
    folder = Path(tempfile.mkdtemp(prefix="fzseed"))
    atexit.register(shutil.rmtree, folder, True)
    t = np.arange(0.0, 0.85, 0.1)
    path = Trajectory2D(t, np.column_stack([3.5 + 0.3 * t, 6.0 + 0.1 * t, 0.5 + 0.2 * t]))
    write_trajectory_csv(folder / "path.csv", path)
    runs = {
        "flaser": ["--sensor", "lms-200", "--rate", "10", "--truth", folder / "truth.tum"],
        "robotlaser": [],
    }
    for name, extra in runs.items():
        argv = ["simulate", "--scene", "ant", "--trajectory", folder / "path.csv", "--seed", "1"]
        status, _, err = _run_cli([*argv, *extra, "-o", folder / f"{name}.clf"])
        assert status == 0, err
    truth = read_tum(folder / "truth.tum")
    poses = truth.poses_2d()
    noisy = poses + np.random.default_rng(2).normal(0, [0.01, 0.01, 0.003], poses.shape)
    write_tum(folder / "estimate.tum", truth.times, noisy)
    rows = []
    for step in (1, 2):
        for i in range(len(truth) - step):
            dx, dy, dyaw = relative(poses[i], poses[i + step])
            rows.append(
                f"{truth.times[i]:.6f} {truth.times[i + step]:.6f} {dx:.6f} {dy:.6f} "
                f"0.000000 0.000000 0.000000 {dyaw:.6f}"
            )
    scenes = {}
    for name, scene in {
        "room100": builtin_scene("room100"),
        "ant": builtin_scene("ant"),
        "room100-3d": extrude(builtin_scene("room100")),
    }.items():
        write_scene(folder / f"{name}.json", scene)
        scenes[name] = json.loads((folder / f"{name}.json").read_text())
    t = np.linspace(0.0, 2.0, 5)
    short = Trajectory2D(t, np.column_stack([3.5 + 0.2 * t, 6.0 + 0.05 * t, 0.5 + 0.1 * t]))
    write_trajectory_csv(folder / "short.csv", short)
    _SEEDS.append(
        Seeds(
            flaser=(folder / "flaser.clf").read_text(),
            robotlaser=(folder / "robotlaser.clf").read_text(),
            truth=(folder / "truth.tum").read_text(),
            estimate=(folder / "estimate.tum").read_text(),
            relations="".join(f"{row}\n" for row in rows),
            scenes=scenes,
            csv=(folder / "short.csv").read_text(),
        )
    )
    return _SEEDS[0]


def test_seeds_are_what_they_should_be():
    seeds = _seeds()
    assert [line.split()[0] for line in seeds.flaser.splitlines()].count("FLASER") == 8
    assert [line.split()[0] for line in seeds.robotlaser.splitlines()].count("ROBOTLASER1") == 8
    assert "PARAM ladar_scan_period" in seeds.flaser and "PARAM ladar_max_range" in seeds.flaser
    assert len(seeds.truth.splitlines()) == 8 and len(seeds.relations.splitlines()) == 13
    assert len(seeds.csv.splitlines()) == 6


# Mutations -------------------------------------------------------------------------------------

_SPECIAL = [
    "nan", "-nan", "NaN", "inf", "-inf", "+inf", "Infinity", "infinity", "0", "-0", "0.0", "+0",
    "1", "2", "3", "-1", "-2", "0.5", "-0.5", "1e-320", "5e-324", "-5e-324", "1e150", "-1e150",
    "1e149", "1e300", "1e308", "-1e308", "1.7976931348623157e308", "1e309", "1e400", "-1e400",
    "99999999999999999999", "18446744073709551616", "1000000000000000000", "9" * 40, "0x10",
    "1_000", "1e", "e1", ".", "-", "+", "--1", "1.2.3", "1,5", "\u0663", "\uff11", "True", "None",
    "null", "", "#", "#x", "FLASER", "ROBOTLASER1", "ODOM", "PARAM", "\x00", "\x01", "\x7f",
    BOM, "\u00a0", "\u2028", "\x1c", "\x0c", "\u00e9", "181", "180", "720", "361",
    "6.283185307179586", "3.141592653589793", "1e6", "1e9", "1e15",
]  # fmt: skip
"""Values that break parsers: non-finite, signed zero, subnormal, huge, overflowing, not
numbers but nearly, Unicode digits, message names, control characters, field counts."""

_TEXT = st.text(st.characters(blacklist_categories=("Cs",)), max_size=6)
_HUGE = st.builds(
    lambda c, k: c * k, st.sampled_from(["9", "a", "1.", "-", "\u00e9"]), st.integers(500, 200_000)
)


def _values(*, moderate: bool = False):
    """Drawn tokens. ``moderate``: no magnitudes between 100 and 1e6 (a trajectory of that many
    seconds is simulated, slowly; longer ones are refused), for the simulate command."""
    if moderate:
        numbers = st.one_of(
            st.floats(-100, 100).map(lambda v: f"{v:.6f}"), st.integers(-100, 100).map(str)
        )
    else:
        numbers = st.one_of(
            st.floats(allow_nan=True, allow_infinity=True).map(repr),
            st.floats(-1000, 1000).map(lambda v: f"{v:.6f}"),
            st.integers(-(10**6), 10**6).map(str),
            st.integers(-(2**80), 2**80).map(str),
        )
    return st.one_of(st.sampled_from(_SPECIAL), numbers, _TEXT, _HUGE)


VALUES = _values()
MODERATE = _values(moderate=True)

_WHERE = st.one_of(
    st.tuples(st.just("start"), st.integers(0, 12)),
    st.tuples(st.just("end"), st.integers(1, 16)),
    st.tuples(st.just("any"), st.integers(0, 2**20)),
)
"""A position in a sequence: near its start, near its end, or anywhere."""


def _pick(where, n: int) -> int:
    kind, k = where
    if kind == "start":
        return min(k, n - 1)
    if kind == "end":
        return max(n - k, 0)
    return k % n


def _shorten(value, limit: int = 60):
    """``value`` for a report: long strings and bytes cut to ``limit``, their length said."""
    if isinstance(value, str | bytes) and len(value) > limit:
        return f"{value[:limit]!r}...[{len(value)}]"
    if isinstance(value, tuple | list):
        return type(value)(_shorten(v, limit) for v in value)
    return value


@dataclasses.dataclass(frozen=True)
class Mutant:
    """A mutated file: its bytes, its compression suffix and the mutations that made it."""

    data: bytes = dataclasses.field(repr=False)
    suffix: str
    ops: tuple

    def __repr__(self) -> str:
        return f"Mutant(suffix={self.suffix!r}, ops={_shorten(self.ops)!r}, {len(self.data)} B)"

    def _repr_pretty_(self, printer, cycle) -> None:  # what hypothesis prints
        printer.text(repr(self))

    def write(self, folder: Path, stem: str) -> Path:
        path = folder / f"{stem}{self.suffix}"
        path.write_bytes(self.data)
        return path


_PREFIXES = [BOM, "\x00", " ", "\t", "\x0b", "\x1c", "\x85", "\u00e9", "#", "\x7f"]
_RAW_BYTES = [b"\xff", b"\xc3", b"\xef\xbb\xbf", b"\x00", b"\r", b"\n", b"\xe2\x80\xa8"]


def _line_ops(values, lines):
    return st.one_of(
        st.tuples(st.just("replace"), _WHERE, _WHERE, values),
        st.tuples(st.just("replace"), _WHERE, _WHERE, values),
        st.tuples(st.just("fill"), _WHERE, _WHERE, st.integers(1, 800), values),
        st.tuples(st.just("delete_token"), _WHERE, _WHERE),
        st.tuples(st.just("duplicate_token"), _WHERE, _WHERE),
        st.tuples(st.just("insert_token"), _WHERE, _WHERE, values),
        st.tuples(st.just("truncate_line"), _WHERE, st.integers(0, 2**16)),
        st.tuples(st.just("delete_line"), _WHERE),
        st.tuples(st.just("duplicate_line"), _WHERE),
        st.tuples(st.just("swap_lines"), _WHERE, _WHERE),
        st.tuples(st.just("insert_line"), _WHERE, lines),
        st.tuples(
            st.just("prefix_line"),
            _WHERE,
            st.sampled_from(
                [BOM, "\x00", " ", "\t", "\x0b", "\x1c", "\x85", "\u00e9", "#", "\x7f"]
            ),
        ),
    )


_BYTE_OP = st.one_of(
    st.tuples(st.just("flip"), _WHERE, st.integers(1, 255)),
    st.tuples(
        st.just("insert_bytes"),
        _WHERE,
        st.sampled_from(
            [b"\xff", b"\xc3", b"\xef\xbb\xbf", b"\x00", b"\r", b"\n", b"\xe2\x80\xa8"]
        ),
    ),
    st.tuples(st.just("truncate"), _WHERE),
    st.tuples(st.just("bom")),
)
_COMPRESSED_OP = st.one_of(
    st.tuples(st.just("truncate"), _WHERE), st.tuples(st.just("flip"), _WHERE, st.integers(1, 255))
)


def _apply_line_op(lines: list[str], op, split, join) -> None:
    kind = op[0]
    if kind == "insert_line":
        lines.insert(_pick(op[1], len(lines) + 1), op[2])
        return
    if not lines:
        return
    i = _pick(op[1], len(lines))
    if kind in ("replace", "fill", "delete_token", "duplicate_token", "insert_token"):
        tokens = split(lines[i])
        if kind == "insert_token":
            tokens.insert(_pick(op[2], len(tokens) + 1), op[3])
        elif not tokens:
            return
        else:
            j = _pick(op[2], len(tokens))
            if kind == "replace":
                tokens[j] = op[3]
            elif kind == "fill":  # a run of tokens (all readings, say) made one value
                tokens[j : j + op[3]] = [op[4]] * len(tokens[j : j + op[3]])
            elif kind == "delete_token":
                del tokens[j]
            else:
                tokens.insert(j, tokens[j])
        lines[i] = join(tokens)
    elif kind == "truncate_line":
        lines[i] = lines[i][: op[2] % (len(lines[i]) + 1)]
    elif kind == "delete_line":
        del lines[i]
    elif kind == "duplicate_line":
        lines.insert(i, lines[i])
    elif kind == "swap_lines":
        k = _pick(op[2], len(lines))
        lines[i], lines[k] = lines[k], lines[i]
    elif kind == "prefix_line":
        lines[i] = op[2] + lines[i]


def _apply_byte_op(data: bytes, op) -> bytes:
    kind = op[0]
    if kind == "bom":
        return b"\xef\xbb\xbf" + data
    if kind == "insert_bytes":
        i = _pick(op[1], len(data) + 1)
        return data[:i] + op[2] + data[i:]
    if not data:
        return data
    i = _pick(op[1], len(data))
    if kind == "flip":
        return data[:i] + bytes([data[i] ^ op[2]]) + data[i + 1 :]
    return data[:i]  # truncate


def _compress(data: bytes, suffix: str) -> bytes:
    if suffix == ".bz2":
        return bz2.compress(data)
    if suffix == ".gz":
        return gzip.compress(data, mtime=0)
    return data


@st.composite
def _finish(draw, text_ops: tuple, data: bytes, *, compress: bool = True) -> Mutant:
    """Byte-level mutations, then maybe compression and damage to the compressed stream."""
    byte_ops = tuple(draw(st.lists(_BYTE_OP, max_size=2)))
    for op in byte_ops:
        data = _apply_byte_op(data, op)
    suffix = draw(st.sampled_from(["", "", "", "", ".bz2", ".gz"])) if compress else ""
    compressed_ops = ()
    if suffix:
        data = _compress(data, suffix)
        compressed_ops = tuple(draw(st.lists(_COMPRESSED_OP, max_size=1)))
        for op in compressed_ops:
            data = _apply_byte_op(data, op)
    return Mutant(data, suffix, (*text_ops, *byte_ops, *(("compressed", *compressed_ops),)))


def _whitespace_split(line: str) -> list[str]:
    return line.split()


def _space_join(tokens) -> str:
    return " ".join(tokens)


def _comma_split(line: str) -> list[str]:
    return line.split(",")


def _comma_join(tokens) -> str:
    return ",".join(tokens)


@st.composite
def mutants(draw, seed_text, values, lines, *, csv: bool = False, compress: bool = True):
    """A line-oriented seed mutated: its lines and tokens, then its bytes."""
    split, join = (_comma_split, _comma_join) if csv else (_whitespace_split, _space_join)
    text = seed_text() if callable(seed_text) else seed_text
    rows = text.split("\n")
    if rows and rows[-1] == "":
        rows.pop()
    ops = tuple(draw(st.lists(_line_ops(values, lines), max_size=5)))
    for op in ops:
        _apply_line_op(rows, op, split, join)
    newline = draw(st.sampled_from(["\n", "\n", "\n", "\n", "\r\n", "\r"]))
    final = draw(st.sampled_from([True, True, True, False]))
    data = (newline.join(rows) + (newline if final and rows else "")).encode("utf-8")
    extra = () if newline == "\n" and final else (("newline", newline, final),)
    return draw(_finish((*ops, *extra), data, compress=compress))


# Lines to insert, by format ------------------------------------------------------------------

_NUMBER = st.one_of(st.floats(-50, 50).map(lambda v: f"{v:.4f}"), VALUES)
_READING = st.one_of(st.floats(0, 90).map(lambda v: f"{v:.3f}"), VALUES)
_HOST = st.sampled_from(["ladar", "h", "\u00e9", "x\x00y", ""])
_PARAM_NAMES = [
    "ladar_scan_period",
    "ladar_max_range",
    "robot_front_laser_max",
    "laser_front_laser_max_range",
    "simulator_frontlaser_maxrange",
    "robot_frontlaser_offset",
    "ladar_scan_period_x",
]


@st.composite
def _flaser_line(draw) -> str:
    k = draw(st.integers(0, 6))
    n = draw(st.one_of(st.just(str(k)), st.sampled_from([str(k + 1), str(max(k - 1, 0))]), VALUES))
    readings = draw(st.lists(_READING, min_size=k, max_size=k))
    tail = draw(st.lists(_NUMBER, min_size=7, max_size=7))
    return " ".join(["FLASER", n, *readings, *tail, draw(_HOST), draw(_NUMBER)])


@st.composite
def _robotlaser_line(draw) -> str:
    k = draw(st.integers(0, 6))
    fov = draw(st.one_of(st.sampled_from(["3.141592653589793", "6.283185307179586"]), _NUMBER))
    try:
        resolution = repr(float(fov) / max(k - 1, 1))
    except ValueError:
        resolution = "0.01"
    geometry = [
        draw(st.one_of(st.just("0"), VALUES)),  # laser type
        draw(st.one_of(st.sampled_from(["-1.5707963267948966", "0"]), _NUMBER)),  # start
        fov,
        draw(st.one_of(st.just(resolution), _NUMBER)),
        draw(st.one_of(st.just("80"), _NUMBER)),  # maximum range
        draw(st.one_of(st.just("0.01"), _NUMBER)),  # accuracy
        draw(st.one_of(st.just("0"), VALUES)),  # remission mode
    ]
    n = draw(st.one_of(st.just(str(k)), VALUES))
    readings = draw(st.lists(_READING, min_size=k, max_size=k))
    r = draw(st.integers(0, 2))
    remissions = [str(r), *draw(st.lists(_NUMBER, min_size=r, max_size=r))]
    tail = draw(st.lists(_NUMBER, min_size=12, max_size=12))
    return " ".join(
        ["ROBOTLASER1", *geometry, n, *readings, *remissions, *tail, draw(_HOST), draw(_NUMBER)]
    )


_ODOM_LINE = st.builds(
    lambda values, host, logger: " ".join(["ODOM", *values, host, logger]),
    st.lists(_NUMBER, min_size=5, max_size=9),
    _HOST,
    _NUMBER,
)
_PARAM_LINE = st.builds(
    lambda name, value, tail: " ".join(["PARAM", name, value, *tail]),
    st.sampled_from(_PARAM_NAMES),
    st.one_of(st.sampled_from(["0", "0.1", "80", "5", "1e-9"]), VALUES),
    st.sampled_from([["ladar", "0"], [], ["h"], ["ladar", "0", "x"]]),
)
_OTHER_CARMEN = st.one_of(
    st.sampled_from(
        [
            "# a comment",
            "#",
            "",
            "   ",
            "SYNC 1.0 ladar 1.0",
            "TRUEPOS 0 0 0 0 0 0 1.0 ladar 1.0",
            "RAWLASER1 0 -1.57 3.14 0.0174 80 0.01 0 2 1 1 1.0 ladar 1.0",
            "flaser 2 1 1 0 0 0 0 0 0 1.0 ladar 1.0",
            "FLASER",
            "ROBOTLASER1",
            "PARAM",
            "PARAM ladar_scan_period",
            "ODOM",
            "FLASER2 2 1 1 0 0 0 0 0 0 1.0 ladar 1.0",
            "\ufeffFLASER 2 1 1 0 0 0 0 0 0 1.0 ladar 1.0",
            "\x00FLASER 2 1 1 0 0 0 0 0 0 1.0 ladar 1.0",
            "FLA\x00SER 2 1 1 0 0 0 0 0 0 1.0 ladar 1.0",
            "\x0bFLASER 2 1 1 0 0 0 0 0 0 1.0 ladar 1.0",
            "\u00a0ROBOTLASER1 0 0 1 1 80 0 0 2 1 1 0 0 0 0 0 0 0 0 0 0 0 0 1.0 ladar 1.0",
        ]
    ),
    st.builds(lambda kind, rest: f"{kind} {rest}", VALUES, _TEXT),
    _TEXT,
)


def _seed_laser_lines() -> list[str]:
    seeds = _seeds()
    return [
        line
        for line in (seeds.flaser + seeds.robotlaser).splitlines()
        if line.startswith(LASER_KINDS)
    ]


CARMEN_LINES = st.one_of(
    _flaser_line(),
    _robotlaser_line(),
    _ODOM_LINE,
    _PARAM_LINE,
    _OTHER_CARMEN,
    st.deferred(lambda: st.sampled_from(_seed_laser_lines())),  # a scan of the other sensor too
)


def _row(n_min: int, n_max: int):
    return st.lists(_NUMBER, min_size=n_min, max_size=n_max).map(" ".join)


_UNIT_ROW = st.builds(
    lambda t, x, y, yaw: f"{t} {x} {y} 0 0 0 {math.sin(yaw / 2):.6f} {math.cos(yaw / 2):.6f}",
    _NUMBER,
    _NUMBER,
    _NUMBER,
    st.floats(-4, 4),
)
TUM_LINES = st.one_of(
    _UNIT_ROW, _row(7, 9), st.sampled_from(["# t x y z qx qy qz qw", "#", "", "  "]), _TEXT
)
RELATION_LINES = st.one_of(
    _row(7, 9),
    st.builds(lambda t1, t2, rest: f"{t1} {t2} {rest}", _NUMBER, _NUMBER, _row(6, 6)),
    st.sampled_from(["# t1 t2 dx dy dz roll pitch yaw", "#", "", "  "]),
    _TEXT,
)
_CSV_NAMES = ["t", "time", "x", "y", "yaw", "yaw_deg", "psi", "heading", "z", " T ", "YAW", ""]
CSV_VALUES = st.one_of(
    MODERATE, st.sampled_from([*_CSV_NAMES, '"1"', '"', '"a,b"', " 1 ", "\x00", "1e6", "1e9"])
)
CSV_LINES = st.one_of(
    st.lists(st.sampled_from(_CSV_NAMES), min_size=1, max_size=6).map(",".join),
    st.lists(CSV_VALUES, min_size=3, max_size=5).map(",".join),
    st.sampled_from(["# comment", "#", "", ",,,", '"unterminated', "t;x;y;yaw", "1;2;3;4"]),
    _TEXT,
)


# What a reader sees ----------------------------------------------------------------------------


def _reader_view(mutant: Mutant) -> tuple[list[str], int, bool]:
    """The lines a text reader of the file gets (decoded as UTF-8 with replacement, universal
    newlines), how many of them are complete (ended by a newline, or the last line of a stream
    that did not fail) and whether decompression failed before the end."""
    raw, failed = mutant.data, False
    if mutant.suffix:
        opener = bz2.open if mutant.suffix == ".bz2" else gzip.open
        chunks = []
        try:
            with opener(io.BytesIO(mutant.data), "rb") as handle:
                while chunk := handle.read1(8192):  # one raw read each, as a text reader
                    chunks.append(chunk)
        except Exception:
            failed = True
        raw = b"".join(chunks)
    text = raw.decode("utf-8", "replace").replace("\r\n", "\n").replace("\r", "\n")
    lines = text.split("\n")
    complete = len(lines) - 1
    if lines[-1] == "":
        lines.pop()
    elif not failed:
        complete += 1
    return lines, complete, failed


def _first_tokens(lines: list[str], *, strip_bom: bool) -> list[list[str]]:
    out = []
    for number, text in enumerate(lines, start=1):
        if strip_bom and number == 1 and text.startswith(BOM):
            text = text[1:]
        out.append(text.split())
    return out


def _laser_lines(lines: list[str]) -> list[int]:
    """1-based numbers of the lines whose first token is a laser message name (a byte-order
    mark opening the file removed, as the reader documents)."""
    return [
        number
        for number, tokens in enumerate(_first_tokens(lines, strip_bom=True), start=1)
        if tokens and tokens[0] in LASER_KINDS
    ]


def _data_lines(lines: list[str], *, strip_bom: bool) -> list[int]:
    """1-based numbers of the non-blank lines that are not ``#`` comments."""
    return [
        number
        for number, tokens in enumerate(_first_tokens(lines, strip_bom=strip_bom), start=1)
        if tokens and not tokens[0].startswith("#")
    ]


def _check_message(exc: Exception, path: Path) -> None:
    message = str(exc)
    assert len(message.splitlines()) == 1 and "\n" not in message and "\r" not in message, (
        f"{type(exc).__name__} message of more than one line: {message!r}"
    )
    assert len(message) <= MESSAGE_LIMIT, f"message of {len(message)} characters: {message!r}"
    if isinstance(exc, FileFormatError):
        where = f"{path}:{exc.line}: " if exc.line is not None else f"{path}: "
        assert message.startswith(where), f"message does not start with {where!r}: {message!r}"


def _read(test: str, reader, path: Path, **kwargs):
    """``reader(path, **kwargs)``: the result, or the FileFormatError it raised (checked);
    anything else fails the test."""
    try:
        with _warnings_as_errors():
            result = reader(path, **kwargs)
    except FileFormatError as exc:
        _check_message(exc, path)
        _note_message(test, exc.reason)
        return exc
    except ValueError as exc:
        raise AssertionError(
            f"{reader.__name__} raised a plain ValueError, not a FileFormatError, on a file "
            f"(arguments {kwargs}): {exc}"
        ) from exc
    return result


def _check_skipped(skipped, n_lines: int) -> None:
    lines = [s.line for s in skipped]
    assert lines == sorted(lines) and len(set(lines)) == len(lines), f"skipped: {lines}"
    for entry in skipped:
        assert 1 <= entry.line <= n_lines + 1, f"skipped line {entry.line} of {n_lines}"
        reason = entry.reason
        assert reason and len(reason.splitlines()) == 1 and "\r" not in reason, repr(reason)
        assert len(reason) <= MESSAGE_LIMIT, f"reason of {len(reason)} characters: {reason!r}"


# Readers ---------------------------------------------------------------------------------------


def _carmen_seed(kind: str):
    return lambda: getattr(_seeds(), kind)


CARMEN_MUTANTS = st.one_of(
    mutants(_carmen_seed("flaser"), VALUES, CARMEN_LINES),
    mutants(_carmen_seed("robotlaser"), VALUES, CARMEN_LINES),
)


def _check_log(log, laser: list[int]) -> None:
    scans = log.scans
    assert len(scans) == len(log.line_numbers) == len(log.messages) >= 1
    assert set(log.line_numbers.tolist()) <= set(laser)
    assert np.all(np.isfinite(log.times)), "non-finite scan time stamps"
    assert np.all(np.isfinite(log.robot_poses)) and np.all(np.isfinite(log.laser_poses))
    for scan in scans:
        assert np.all(np.isfinite(scan.sensor_pose)), "non-finite laser mounting"
        assert math.isfinite(scan.scan_period) and scan.scan_period >= 0


@_fuzz(800)
@given(mutant=CARMEN_MUTANTS)
def test_fuzz_read_carmen(mutant):
    """Strict and lenient reading of mutated CARMEN logs: a log or a FileFormatError; every
    laser line accounted for once; strict succeeds exactly when lenient skips nothing."""
    test = "test_fuzz_read_carmen"
    _tally(test, "examples")
    lines, complete, failed = _reader_view(mutant)
    with tempfile.TemporaryDirectory(prefix="fz") as folder:
        path = mutant.write(Path(folder), "in.clf")
        strict = _read(test, read_carmen, path, strict=True)
        lenient = _read(test, read_carmen, path, strict=False)
    laser = _laser_lines(lines)
    if isinstance(lenient, FileFormatError):
        _tally(test, "lenient FileFormatError")
        assert lenient.line is None, f"lenient reading raised on a line: {lenient}"
        assert isinstance(strict, FileFormatError), "strict reading succeeded, lenient did not"
    else:
        skipped = lenient.skipped
        _tally(test, "lenient ok, skipped lines" if skipped else "lenient ok")
        _check_skipped(skipped, len(lines))
        _check_log(lenient, laser)
        broken = [s for s in skipped if "compressed data" in s.reason]
        if mutant.suffix and (failed or broken):
            # The reader stops where the stream breaks; it read the lines before that one.
            assert len(broken) == 1 and broken[0] == skipped[-1], skipped
            last = broken[0].line
            assert complete >= last - 1, (complete, last)
            laser = [n for n in laser if n < last]
        else:
            assert not broken, skipped
        scanned = lenient.line_numbers.tolist()
        skipped_laser = [s.line for s in skipped if s.line in set(laser)]
        assert set(scanned) <= set(laser), f"scans from lines {scanned}, laser lines {laser}"
        assert len(scanned) + len(skipped_laser) == len(laser), (
            f"{len(scanned)} scans + {len(skipped_laser)} skipped laser lines != "
            f"{len(laser)} laser lines"
        )
        assert sorted([*scanned, *skipped_laser]) == laser, (
            f"laser lines {laser}: scans {scanned}, skipped {skipped_laser}"
        )
    if isinstance(strict, FileFormatError):
        _tally(test, "strict FileFormatError")
        assert isinstance(lenient, FileFormatError) or lenient.skipped, (
            f"strict reading raised ({strict}) but lenient reading skipped nothing"
        )
    else:
        _tally(test, "strict ok")
        assert not strict.skipped
        assert not isinstance(lenient, FileFormatError) and not lenient.skipped
        assert strict.line_numbers.tolist() == lenient.line_numbers.tolist() == laser
        assert np.array_equal(strict.times, lenient.times)


_ARGUMENTS = [None, 180, 90.0, 360, 360.0001, 0, -1, math.nan, math.inf, 1e-300, 1e300, "180"]
_ARGUMENTS += ["abc", True, [], 1j]


@_fuzz(60)
@given(
    kind=st.sampled_from(["flaser", "robotlaser"]),
    fov_deg=st.sampled_from(_ARGUMENTS),
    max_range=st.sampled_from(_ARGUMENTS),
)
def test_fuzz_read_carmen_arguments(kind, fov_deg, max_range):
    """Bad ``fov_deg`` and ``max_range`` arguments: a ValueError in one line, never anything
    else; good ones are applied."""
    test = "test_fuzz_read_carmen_arguments"
    _tally(test, "examples")
    with tempfile.TemporaryDirectory(prefix="fz") as folder:
        path = Path(folder) / "in.clf"
        path.write_text(getattr(_seeds(), kind))
        try:
            with _warnings_as_errors():
                log = read_carmen(path, fov_deg=fov_deg, max_range=max_range)
        except FileFormatError as exc:
            raise AssertionError(f"a FileFormatError for arguments: {exc}") from exc
        except ValueError as exc:
            _tally(test, "ValueError")
            _check_message(exc, path)
            _note_message(test, str(exc))
            return
    _tally(test, "ok")
    for name, value, accept in (
        ("fov_deg", fov_deg, lambda v: 0 < v <= 360),
        ("max_range", max_range, lambda v: v > 0),
    ):
        if isinstance(value, int | float) and not isinstance(value, bool):
            assert accept(value), f"{name}={value!r} accepted"
    if max_range is not None:
        assert log.no_return_source == "argument"
        assert all(s.max_range == float(max_range) for s in log.scans)
    if fov_deg is not None and kind == "flaser":
        span = log.scans[0].angles[-1] - log.scans[0].angles[0]
        assert math.isclose(span, math.radians(float(fov_deg)), rel_tol=1e-9)


TUM_MUTANTS = st.one_of(
    mutants(lambda: _seeds().truth, VALUES, TUM_LINES),
    mutants(lambda: _seeds().estimate, VALUES, TUM_LINES),
)


@_fuzz(300)
@given(mutant=TUM_MUTANTS)
def test_fuzz_read_tum(mutant):
    """Mutated TUM files: a trajectory of finite poses and unit quaternions, one per data line,
    or a FileFormatError."""
    test = "test_fuzz_read_tum"
    _tally(test, "examples")
    lines, _, failed = _reader_view(mutant)
    with tempfile.TemporaryDirectory(prefix="fz") as folder:
        path = mutant.write(Path(folder), "in.tum")
        result = _read(test, read_tum, path)
    if isinstance(result, FileFormatError):
        _tally(test, "FileFormatError")
        return
    _tally(test, "ok")
    assert not failed, "read a compressed file that does not decompress"
    counts = {len(_data_lines(lines, strip_bom=b)) for b in (True, False)}
    assert len(result) in counts, f"{len(result)} poses from {counts} data lines"
    assert np.all(np.isfinite(result.times)) and np.all(np.isfinite(result.positions))
    assert np.allclose(np.linalg.norm(result.quaternions, axis=1), 1.0)
    assert np.all(np.isfinite(result.poses_2d()))


@_fuzz(300)
@given(mutant=mutants(lambda: _seeds().relations, VALUES, RELATION_LINES))
def test_fuzz_read_relations(mutant):
    """Mutated relations files, strict and lenient: relations of finite numbers, lenient
    reading accounting for every data line once, strict succeeding exactly when lenient skips
    nothing; or a FileFormatError."""
    test = "test_fuzz_read_relations"
    _tally(test, "examples")
    lines, _, failed = _reader_view(mutant)
    with tempfile.TemporaryDirectory(prefix="fz") as folder:
        path = mutant.write(Path(folder), "in.relations")
        strict = _read(test, read_relations, path, strict=True)
        lenient = _read(test, read_relations, path, strict=False)
    if isinstance(lenient, FileFormatError):
        _tally(test, "lenient FileFormatError")
        assert lenient.line is None or (mutant.suffix and failed), (
            f"lenient reading raised on a line: {lenient}"
        )
        assert isinstance(strict, FileFormatError)
    else:
        skipped = lenient.skipped
        _tally(test, "lenient ok, skipped lines" if skipped else "lenient ok")
        _check_skipped(skipped, len(lines))
        for values in (lenient.t1, lenient.t2, lenient.motion):
            assert np.all(np.isfinite(values))
        counts = {len(_data_lines(lines, strip_bom=b)) for b in (True, False)}
        found = len(lenient) + len(skipped)
        if failed:
            assert found <= max(counts), f"{found} rows from at most {max(counts)} data lines"
        else:
            assert found in counts, f"{len(lenient)} + {len(skipped)} skipped from {counts}"
    if isinstance(strict, FileFormatError):
        _tally(test, "strict FileFormatError")
        assert isinstance(lenient, FileFormatError) or lenient.skipped
    else:
        _tally(test, "strict ok")
        assert not strict.skipped
        assert not isinstance(lenient, FileFormatError) and not lenient.skipped
        assert np.array_equal(strict.t1, lenient.t1) and np.array_equal(strict.t2, lenient.t2)


# Scene JSON ------------------------------------------------------------------------------------

_JSON_LEAF = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(2**70), 2**70),
    st.floats(allow_nan=True, allow_infinity=True),
    _TEXT,
    st.sampled_from(
        [
            10**400,
            -(10**400),
            1e6 + 1,
            -1e6 - 1,
            1e308,
            5e-324,
            0,
            -1,
            1,
            2,
            "ladar-scene",
            "ladar-scene-3d",
            "1",
            [0.0, 0.0],
            [1.0, 2.0, 3.0],
            [[0, 0], [0, 0]],
            [[0, 0], [1, 1]],
            {"start": [0, 0], "end": [0, 0]},
            {"start": [0, 0], "end": [1, 0], "name": 7},
            {"center": [0, 0], "radius": -1},
            {"center": [0, 0]},
            {"normal": [0, 0, 0], "offset": 0, "min": [0, 0, 0], "max": [0, 0, 0]},
            [],
            {},
        ]
    ),
)
JSON_VALUES = st.recursive(
    _JSON_LEAF,
    lambda children: st.lists(children, max_size=4) | st.dictionaries(_TEXT, children, max_size=3),
    max_leaves=6,
)
_JSON_KEYS = [
    "schema", "version", "name", "description", "units", "segments", "circles", "planes",
    "cylinders", "floor", "ceiling", "start", "end", "center", "radius", "normal", "offset",
    "min", "max", "extra",
]  # fmt: skip
_JSON_TEXT = st.sampled_from(
    [
        *("[" * 100_000, "{" * 100_000, "1" * 5000, "-" + "9" * 5000, "NaN", "-Infinity"),
        *("1e999", BOM, ",", "]", "}", '"', "\x00", "//x", "\\u0000", '"\\ud800"', "0" * 300 + "1"),
    ]
)
_JSON_OPS = st.one_of(
    st.tuples(st.just("set"), _WHERE, JSON_VALUES),
    st.tuples(st.just("set"), _WHERE, JSON_VALUES),
    st.tuples(st.just("delete"), _WHERE),
    st.tuples(st.just("duplicate"), _WHERE),
    st.tuples(st.just("add_key"), _WHERE, st.sampled_from(_JSON_KEYS), JSON_VALUES),
    st.tuples(st.just("wrap"), _WHERE),
)
_JSON_TEXT_OPS = st.one_of(
    st.tuples(st.just("insert_text"), _WHERE, _JSON_TEXT),
    st.tuples(st.just("truncate_text"), _WHERE),
)


def _json_paths(node, path=()):
    yield path
    if isinstance(node, dict):
        for key, value in node.items():
            yield from _json_paths(value, (*path, key))
    elif isinstance(node, list):
        for i, value in enumerate(node):
            yield from _json_paths(value, (*path, i))


def _apply_json_op(doc, op):
    paths = list(_json_paths(doc))
    if op[0] == "add_key":
        dicts = [p for p in paths if isinstance(_at(doc, p), dict)]
        if dicts:
            _at(doc, dicts[_pick(op[1], len(dicts))])[op[2]] = copy.deepcopy(op[3])
        return doc
    path = paths[_pick(op[1], len(paths))]
    if op[0] == "set":
        value = copy.deepcopy(op[2])
    elif op[0] == "wrap":
        value = [_at(doc, path)]
    elif not path:
        return doc if op[0] == "duplicate" else None
    else:
        parent = _at(doc, path[:-1])
        if op[0] == "delete":
            del parent[path[-1]]
        elif isinstance(parent, list):  # duplicate a list item
            parent.insert(path[-1], copy.deepcopy(parent[path[-1]]))
        return doc
    if not path:
        return value
    _at(doc, path[:-1])[path[-1]] = value
    return doc


def _at(doc, path):
    for key in path:
        doc = doc[key]
    return doc


@st.composite
def scene_mutants(draw, names=("room100", "ant", "room100-3d"), compress=True):
    name = draw(st.sampled_from(names))
    doc = copy.deepcopy(_seeds().scenes[name])
    ops = tuple(draw(st.lists(_JSON_OPS, max_size=3)))
    for op in ops:
        doc = _apply_json_op(doc, op)
    indent = draw(st.sampled_from([2, None]))
    text = json.dumps(doc, indent=indent)
    text_ops = tuple(draw(st.lists(_JSON_TEXT_OPS, max_size=1)))
    for op in text_ops:
        i = _pick(op[1], len(text) + 1)
        text = text[:i] + op[2] + text[i:] if op[0] == "insert_text" else text[:i]
    return draw(_finish((name, *ops, *text_ops), text.encode("utf-8"), compress=compress))


@_fuzz(300)
@given(mutant=scene_mutants())
def test_fuzz_read_scene(mutant):
    """Mutated scene JSON (2D and 3D): a scene, or a FileFormatError."""
    test = "test_fuzz_read_scene"
    _tally(test, "examples")
    with tempfile.TemporaryDirectory(prefix="fz") as folder:
        path = mutant.write(Path(folder), "in.json")
        result = _read(test, read_scene, path)
    if isinstance(result, FileFormatError):
        _tally(test, "FileFormatError")
        return
    _tally(test, "ok")
    assert isinstance(result, Scene2D | Scene3D), type(result)
    if isinstance(result, Scene2D):
        assert np.all(np.isfinite(result.segments)) and np.all(np.isfinite(result.circles))


CSV_MUTANTS = mutants(lambda: _seeds().csv, st.one_of(VALUES, CSV_VALUES), CSV_LINES, csv=True)


@_fuzz(300)
@given(mutant=CSV_MUTANTS)
def test_fuzz_read_trajectory_csv(mutant):
    """Mutated trajectory CSV: a trajectory of finite poses and increasing time stamps, or a
    FileFormatError."""
    test = "test_fuzz_read_trajectory_csv"
    _tally(test, "examples")
    with tempfile.TemporaryDirectory(prefix="fz") as folder:
        path = mutant.write(Path(folder), "in.csv")
        result = _read(test, read_trajectory_csv, path)
    if isinstance(result, FileFormatError):
        _tally(test, "FileFormatError")
        return
    _tally(test, "ok")
    assert len(result) >= 1
    assert np.all(np.isfinite(result.times)) and np.all(np.isfinite(result.poses))
    assert np.all(np.diff(result.times) > 0)


# The command -----------------------------------------------------------------------------------


def _visible(stderr: str) -> list[str]:
    """The stderr lines a terminal shows (a progress bar's carriage returns applied)."""
    lines = (line.split("\r")[-1].rstrip() for line in stderr.split("\n"))
    return [line for line in lines if line.strip()]


def _check_status(test: str, command: str, argv, status, stdout: str, stderr: str) -> int:
    """Exit 0, or exit 2 with exactly one error line; returns the status (0 or 2)."""
    where = f"ladar {' '.join(map(str, argv))}"
    assert "Traceback" not in stderr, f"{where}: a traceback on stderr:\n{stderr}"
    if status == 3:
        pytest.fail(f"{where}: exit 3 (internal error): {stderr.strip()[-2000:]}")
    prefix = f"ladar {command}: error:"
    argparse_exit = isinstance(status, tuple)
    if argparse_exit:
        status = status[1]
    assert status in (0, 2), f"{where}: exit status {status!r}; stderr:\n{stderr}"
    if status == 0:
        _tally(test, "exit 0")
        assert "internal error" not in stderr, stderr
        return 0
    lines = _visible(stderr)
    errors = [line for line in lines if line.startswith(prefix)]
    assert len(errors) == 1 and lines[-1] == errors[0], (
        f"{where}: exit 2 without exactly one last line starting {prefix!r}:\n{stderr}"
    )
    assert len(errors[0]) <= len(prefix) + 1 + MESSAGE_LIMIT, f"error line too long: {errors[0]}"
    assert stdout == "", f"{where}: exit 2 with output on stdout: {stdout[:300]!r}"
    if argparse_exit:
        others = [line for line in lines[:-1] if not line.startswith(("usage:", " "))]
        _tally(test, "exit 2 (argparse)")
    else:
        others = [line for line in lines[:-1] if not line.startswith("ladar: ")]
        out_of_memory = errors[0] == f"{prefix} out of memory"
        _tally(test, "exit 2 (out of memory)" if out_of_memory else "exit 2")
    assert not others, f"{where}: exit 2 with other stderr lines {others}:\n{stderr}"
    _note_message(test, errors[0][len(prefix) :].strip())
    return 2


_ODOMETRY_OPTIONS = st.fixed_dictionaries(
    {"--method": st.sampled_from(["thesis", "thesis", "thesis", None])},
    optional={
        "--rate": st.sampled_from(["5", "2", "0.5", "1e9", "1e-300", "nan", "0", "-3", "x"]),
        "--filter": st.sampled_from(["0", "1", "5", "15", "-1", "200", "x"]),
        "--scan-period": st.sampled_from(["0", "0.1", "1e6", "1e300", "-1", "inf"]),
        "--max-range": st.sampled_from(["0.5", "5", "80", "1e300", "0", "nan"]),
        "--fov-deg": st.sampled_from(["90", "180", "270", "360", "400", "1e-9"]),
        "--revisit": st.sampled_from(["always", "never"]),
        "--loops": st.sampled_from([None, None, None, True]),
    },
)


def _options(options: dict) -> list[str]:
    argv = []
    for name, value in options.items():
        if value is True:
            argv.append(name)
        elif value is not None:
            argv += [name, value]
    return argv


@_fuzz(300)
@given(mutant=CARMEN_MUTANTS, options=_ODOMETRY_OPTIONS)
def test_fuzz_cli_odometry(mutant, options):
    """``ladar odometry`` on mutated logs: exit 0 with one TUM row per scan read (stamps
    non-decreasing, poses finite, the first scan at the identity), or exit 2 in one line."""
    test = "test_fuzz_cli_odometry"
    _tally(test, "examples")
    with tempfile.TemporaryDirectory(prefix="fz") as folder:
        log = mutant.write(Path(folder), "in.clf")
        out = Path(folder) / "out.tum"
        argv = ["odometry", log, "-o", out, *_options(options)]
        status, stdout, stderr = _run_cli(argv)
        if _check_status(test, "odometry", argv, status, stdout, stderr) != 0:
            assert not out.exists(), "exit 2 but the output was written"
            return
        assert stdout == ""
        fov, limit = options.get("--fov-deg"), options.get("--max-range")
        expected = read_carmen(
            log,
            strict=False,
            fov_deg=None if fov is None else float(fov),
            max_range=None if limit is None else float(limit),
        )
        written = read_tum(out)
    times = expected.scans.times
    assert len(written) == len(times), f"{len(written)} rows for {len(times)} scans"
    assert np.all(np.diff(written.times) >= 0), "time stamps of the output decrease"
    assert np.allclose(written.times, np.sort(times), rtol=1e-12, atol=1e-6)
    assert np.all(np.isfinite(written.positions)) and np.all(np.isfinite(written.quaternions))
    first = int(np.flatnonzero(np.argsort(times, kind="stable") == 0)[0])
    assert np.allclose(written.positions[first], 0, atol=1e-6), written.positions[first]
    assert np.allclose(written.quaternions[first], [0, 0, 0, 1], atol=1e-6)


def _check_json(stdout: str) -> dict:
    def refuse(constant):
        raise AssertionError(f"{constant} in the JSON report")

    report = json.loads(stdout, parse_constant=refuse)
    assert isinstance(report, dict)
    return report


TRUTH_PAIRS = st.tuples(
    st.one_of(mutants(lambda: _seeds().estimate, VALUES, TUM_LINES), st.none()),
    st.one_of(mutants(lambda: _seeds().truth, VALUES, TUM_LINES), st.none()),
)


def _tum_file(folder: Path, stem: str, mutant, seed: str) -> Path:
    if mutant is None:
        path = folder / f"{stem}.tum"
        path.write_text(seed)
        return path
    return mutant.write(folder, f"{stem}.tum")


@_fuzz(150)
@given(pair=TRUTH_PAIRS, as_json=st.sampled_from([True, True, True, False]))
def test_fuzz_cli_evaluate_truth(pair, as_json):
    """``ladar evaluate EST --truth T``: exit 0 with a report (JSON without NaN), or exit 2."""
    test = "test_fuzz_cli_evaluate_truth"
    _tally(test, "examples")
    seeds = _seeds()
    with tempfile.TemporaryDirectory(prefix="fz") as folder:
        estimate = _tum_file(Path(folder), "est", pair[0], seeds.estimate)
        truth = _tum_file(Path(folder), "truth", pair[1], seeds.truth)
        argv = ["evaluate", estimate, "--truth", truth, *(["--json"] if as_json else [])]
        status, stdout, stderr = _run_cli(argv)
    if _check_status(test, "evaluate", argv, status, stdout, stderr) != 0:
        return
    if as_json:
        report = _check_json(stdout)
        assert isinstance(report["run"], dict)
        for key, value in report["run"].items():
            assert value is None or isinstance(value, int | float), (key, value)
    else:
        assert stdout.strip()


@_fuzz(150)
@given(
    relations=mutants(lambda: _seeds().relations, VALUES, RELATION_LINES),
    estimate=st.one_of(st.none(), st.none(), mutants(lambda: _seeds().estimate, VALUES, TUM_LINES)),
    max_dt=st.sampled_from([None, None, "0.15", "10", "1e-9", "1e300", "0", "nan"]),
    lenient=st.booleans(),
    as_json=st.sampled_from([True, True, True, False]),
)
def test_fuzz_cli_evaluate_relations(relations, estimate, max_dt, lenient, as_json):
    """``ladar evaluate EST --relations R``: exit 0 with a report whose relations are those of
    the file (evaluated or missing), or exit 2."""
    test = "test_fuzz_cli_evaluate_relations"
    _tally(test, "examples")
    with tempfile.TemporaryDirectory(prefix="fz") as folder:
        est = _tum_file(Path(folder), "est", estimate, _seeds().estimate)
        rel = relations.write(Path(folder), "in.relations")
        argv = ["evaluate", est, "--relations", rel]
        argv += [*(["--max-dt", max_dt] if max_dt else []), *(["--lenient"] if lenient else [])]
        argv += ["--json"] if as_json else []
        status, stdout, stderr = _run_cli(argv)
        if _check_status(test, "evaluate", argv, status, stdout, stderr) != 0:
            return
        read = read_relations(rel, strict=not lenient)
    if not as_json:
        assert stdout.strip()
        return
    report = _check_json(stdout)
    summary = report["all"]
    assert summary["relations"] >= 1
    assert summary["relations"] + summary["missing"] == len(read), (summary, len(read))
    for section in report.values():
        if isinstance(section, dict):
            for key, value in section.items():
                assert value is None or isinstance(value, int | float), (key, value)


@_fuzz(250)
@given(
    scene=st.one_of(st.none(), scene_mutants()),
    trajectory=st.one_of(st.none(), mutants(lambda: _seeds().csv, CSV_VALUES, CSV_LINES, csv=True)),
    sensor=st.sampled_from(["lms-200", "ld-oem-1000"]),
    mode=st.sampled_from(["2d", "2d", "2d", "3d"]),
    compressed=st.sampled_from(["", "", "", ".bz2"]),
    truth=st.booleans(),
)
def test_fuzz_cli_simulate(scene, trajectory, sensor, mode, compressed, truth):
    """``ladar simulate --scene S.json --trajectory T.csv``: exit 0 with a log strict reading
    accepts (and one true pose per scan), or exit 2."""
    test = "test_fuzz_cli_simulate"
    _tally(test, "examples")
    seeds = _seeds()
    with tempfile.TemporaryDirectory(prefix="fz") as folder:
        folder = Path(folder)
        if scene is None:
            scene_path = folder / "scene.json"
            scene_path.write_text(json.dumps(seeds.scenes["room100"]))
        else:
            scene_path = scene.write(folder, "scene.json")
        if trajectory is None:
            csv_path = folder / "path.csv"
            csv_path.write_text(seeds.csv)
        else:
            csv_path = trajectory.write(folder, "path.csv")
        out = folder / f"out.clf{compressed}"
        argv = ["simulate", "--scene", scene_path, "--trajectory", csv_path, "--sensor", sensor]
        argv += ["--rate", "2", "--mode", mode, "-o", out]
        argv += ["--truth", folder / "truth.tum"] if truth else []
        status, stdout, stderr = _run_cli(argv)
        if _check_status(test, "simulate", argv, status, stdout, stderr) != 0:
            assert not out.exists(), "exit 2 but the output was written"
            return
        assert stdout == ""
        log = read_carmen(out, strict=True)
        written = read_tum(folder / "truth.tum") if truth else None
    assert np.all(np.diff(log.times) > 0)
    assert np.all(np.isfinite(log.robot_poses)) and np.all(np.isfinite(log.laser_poses))
    if written is not None:
        assert len(written) == len(log.scans)
        assert np.allclose(written.times, log.times, rtol=1e-12, atol=1e-6)
