"""Reading and writing demonstrations as CSV (header ``t,x,y,z,qx,qy,qz,qw,gripper``)."""

from __future__ import annotations

import csv
import io
import math
from pathlib import Path

import numpy as np

from skilldsl.demos.trajectory import Trajectory
from skilldsl.errors import DemoError
from skilldsl.files.inputs import problem, read_regular_file
from skilldsl.files.limits import MAX_CSV_BYTES, MAX_DEMO_ROWS, MAX_DEMO_SPAN, MIN_DEMO_SPAN
from skilldsl.files.outputs import write_atomic

COLUMNS = ("t", "x", "y", "z", "qx", "qy", "qz", "qw", "gripper")
MIN_SAMPLES = 10
#: largest demonstration file read [bytes] (a million rows of nine full-precision numbers is ~200 MB)
MAX_DEMO_BYTES = MAX_CSV_BYTES
QUATERNION_NORM_TOLERANCE = 0.05
GRIPPER_SCALES = {"unit": 1.0, "xarm": 850.0}


def load_demo(path, gripper_scale: str | float = "unit") -> Trajectory:
    """Read one demonstration CSV and validate it.

    ``gripper_scale`` is ``"unit"`` (opening 0..1), ``"xarm"`` (the xArm SDK's 0..850) or the number that
    means fully open. Raises :class:`DemoError` with ``path:line`` for anything wrong in the file.
    """
    return load_demo_lines(path, gripper_scale)[0]


def load_demo_lines(path, gripper_scale: str | float = "unit") -> tuple[Trajectory, list[int]]:
    """:func:`load_demo` and the file line of every sample (for messages about a sample)."""
    path = Path(path)
    full_open = _gripper_full_scale(gripper_scale, path)
    text = _read_text(path)
    lines = text.splitlines()
    if len(lines) > MAX_DEMO_ROWS + 1:
        raise DemoError(f"{len(lines) - 1} rows; a demonstration has at most {MAX_DEMO_ROWS}", str(path))
    rows = list(csv.reader(lines))
    if not rows:
        raise DemoError("empty file: expected header " + ",".join(COLUMNS), str(path), 1)
    _check_header([c.strip() for c in rows[0]], path)
    values = _parse_rows(rows[1:], path)
    return _validated_trajectory(values, path, full_open), [line for line, _ in values]


def read_demo_bytes(path) -> bytes:
    """The content of demonstration file ``path``; DemoError for a missing, non-regular or too large file."""
    try:
        return read_regular_file(path, MAX_DEMO_BYTES)
    except OSError as error:
        raise DemoError(problem(error, "demonstration file"), str(path)) from None


def _read_text(path: Path) -> str:
    # utf-8-sig: spreadsheets save CSV with a byte-order mark, which is not part of the header's first name
    try:
        return read_demo_bytes(path).decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise DemoError(f"not UTF-8 text ({exc.reason} at byte {exc.start})", str(path)) from None


def load_demos(folder, gripper_scale: str | float = "unit") -> list[Trajectory]:
    """All ``*.csv`` demonstrations in ``folder``, sorted by file name."""
    folder = Path(folder)
    if not folder.is_dir():
        raise DemoError("demonstration folder not found", str(folder))
    files = sorted(folder.glob("*.csv"))
    if not files:
        raise DemoError("no demonstrations (*.csv) in folder", str(folder))
    return [load_demo(f, gripper_scale) for f in files]


def save_demo(trajectory: Trajectory, path) -> None:
    """Write ``trajectory`` as CSV with full float precision (round trips exactly)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    data = np.column_stack([trajectory.t, trajectory.position, trajectory.quaternion, trajectory.gripper])
    text = io.StringIO(newline="")
    writer = csv.writer(text)
    writer.writerow(COLUMNS)
    writer.writerows([[repr(float(v)) for v in row] for row in data])
    write_atomic(path, text.getvalue())


def _gripper_full_scale(gripper_scale, path: Path) -> float:
    if isinstance(gripper_scale, str):
        if gripper_scale not in GRIPPER_SCALES:
            raise DemoError(f"unknown gripper scale {gripper_scale!r} (expected one of {sorted(GRIPPER_SCALES)})")
        return GRIPPER_SCALES[gripper_scale]
    if not gripper_scale > 0:
        raise DemoError(f"gripper scale must be positive, got {gripper_scale}", str(path))
    return float(gripper_scale)


def _check_header(header: list[str], path: Path) -> None:
    missing = [c for c in COLUMNS if c not in header]
    extra = [c for c in header if c not in COLUMNS]
    problems = []
    if missing:
        problems.append("missing column(s) " + ", ".join(missing))
    if extra:
        problems.append("unexpected column(s) " + ", ".join(extra))
    if not problems and list(header) != list(COLUMNS):
        problems.append("columns out of order")
    if problems:
        raise DemoError("; ".join(problems) + "; expected header " + ",".join(COLUMNS), str(path), 1)


def _parse_rows(rows: list[list[str]], path: Path) -> np.ndarray:
    values = []
    for index, row in enumerate(rows):
        line = index + 2
        if not row or all(not cell.strip() for cell in row):
            continue
        if len(row) != len(COLUMNS):
            raise DemoError(f"expected {len(COLUMNS)} values, found {len(row)}", str(path), line)
        parsed = []
        for name, cell in zip(COLUMNS, row, strict=True):
            try:
                number = float(cell)
            except ValueError:
                raise DemoError(f"column {name}: {cell.strip()!r} is not a number", str(path), line) from None
            if not math.isfinite(number):
                raise DemoError(f"column {name}: value {cell.strip()} is not finite", str(path), line)
            parsed.append(number)
        values.append((line, parsed))
    if len(values) < MIN_SAMPLES:
        raise DemoError(f"only {len(values)} samples; a demonstration needs at least {MIN_SAMPLES}", str(path))
    return values


def _validated_trajectory(values, path: Path, full_open: float) -> Trajectory:
    lines = [line for line, _ in values]
    data = np.array([row for _, row in values])
    t = data[:, 0]
    for i in np.nonzero(np.diff(t) <= 0)[0]:
        raise DemoError(f"time {t[i + 1]} is not after the previous sample's {t[i]}", str(path), lines[i + 1])
    span = t[-1] - t[0]
    if not MIN_DEMO_SPAN <= span <= MAX_DEMO_SPAN:
        raise DemoError(f"the samples span {span:g} s; a demonstration spans {MIN_DEMO_SPAN:g} to "
                        f"{MAX_DEMO_SPAN:g} s", str(path), lines[-1])
    norms = np.linalg.norm(data[:, 4:8], axis=1)
    for i in np.nonzero(np.abs(norms - 1.0) > QUATERNION_NORM_TOLERANCE)[0]:
        raise DemoError(f"quaternion norm {norms[i]:.3f} is far from 1", str(path), lines[i])
    gripper = data[:, 8] / full_open
    for i in np.nonzero((gripper < -1e-9) | (gripper > 1 + 1e-9))[0]:
        raise DemoError(
            f"gripper {data[i, 8]} is outside [0, {full_open:g}] (gripper scale {full_open:g})", str(path), lines[i]
        )
    return Trajectory(t, data[:, 1:4], data[:, 4:8], np.clip(gripper, 0.0, 1.0))
