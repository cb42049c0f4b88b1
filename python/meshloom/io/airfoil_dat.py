"""Airfoil coordinate files (.dat) in Selig and Lednicer format.

Selig::

    NACA 0012                 name line (optional)
    1.000000  0.001260        x y from the upper-surface TE over the LE to the lower-surface TE
    ...

Lednicer::

    NACA 0012                 name line
    61.  61.                  point counts of the upper and lower surfaces
                              (blank lines between the blocks are optional)
    0.000000  0.000000        upper surface, LE -> TE
    ...
    0.000000  0.000000        lower surface, LE -> TE
    ...

The format is told from the line after the name: two integer-valued numbers of at least 2 are
Lednicer counts when the blocks after them have those lengths and both start at the leading edge,
or when the line cannot be the first point of the contour that follows (it lies off it); otherwise
(e.g. a Selig file in mm whose trailing edge is '150 20') it is the first Selig point. Fortran exponents (1.0D-03) are read.
Bad files raise ``meshloom.InputError`` naming the file and line.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .._core import InputError
from ..airfoil.section import MAX_TE_GAP, SHARP_TOLERANCE, Airfoil, airfoil_from_points
from ..files import atomic_write, read_bytes

__all__ = ["read_airfoil", "write_airfoil", "parse_airfoil_dat"]


def _numbers(line: str) -> list[float] | None:
    """The line's whitespace- or comma-separated values as floats; None if any is not a number."""
    tokens = line.replace(",", " ").split()
    try:
        return [float(t.replace("D", "E").replace("d", "e")) for t in tokens]
    except ValueError:
        return None


def _decode(data: bytes, source: str) -> str:
    bad = next((i for i, b in enumerate(data) if b < 0x20 and b not in b"\t\n\r\f\v"), None)
    if bad is not None:
        raise InputError(f"{source} is not a text file (control byte 0x{data[bad]:02x} at offset {bad})")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        return data.decode("latin-1")  # names with accents in old files; coordinates are ASCII


def parse_airfoil_dat(text: str, source: str = "airfoil file") -> tuple[str, np.ndarray, str]:
    """(name, points (n, 2) in Selig order, format "selig" | "lednicer") from a file's text."""
    lines = text.splitlines()
    rows = [(k + 1, line.strip()) for k, line in enumerate(lines)]
    content = [(no, s) for no, s in rows if s]
    if not content:
        raise InputError(f"{source} is empty")
    first_no, first = content[0]
    values = _numbers(first)
    if values is not None and len(values) == 2:
        name, body_start = "", first_no  # no name line: a point or the Lednicer counts
    else:
        name, body_start = first, first_no + 1
    body = [(no, s) for no, s in rows if no >= body_start]

    def pair(no: int, s: str) -> tuple[float, float]:
        v = _numbers(s)
        if v is None:
            raise InputError(f"{source}, line {no}: expected two numbers 'x y', got text {s[:60]!r}")
        if len(v) != 2:
            raise InputError(f"{source}, line {no}: expected two numbers 'x y', got {len(v)} values: {s[:60]!r}")
        if not all(math.isfinite(c) for c in v):
            raise InputError(f"{source}, line {no}: coordinates must be finite, got {s[:60]!r}")
        return v[0], v[1]

    data = [(no, s) for no, s in body if s]
    if not data:
        raise InputError(f"{source} has a name line ({name[:60]!r}) but no coordinates")
    counts_no, counts_line = data[0]
    counts = _numbers(counts_line)
    if counts is not None and len(counts) == 1:
        raise InputError(f"{source}, line {counts_no}: expected 'x y' (Selig) or the point counts of the upper and "
                         f"lower surface (Lednicer, e.g. '61. 61.'), got one number {counts_line!r}")
    if counts is not None and len(counts) == 2 and _looks_like_counts(counts):
        n_upper, n_lower = int(counts[0]), int(counts[1])
        coords = [(no, pair(no, s)) for no, s in data[1:]]
        xy = np.array([c for _, c in coords], dtype=float).reshape(-1, 2)
        matches = len(coords) == n_upper + n_lower
        # Two whole numbers may also be a Selig file's first point (coordinates in mm: a trailing
        # edge at '150 20'). Lednicer counts match the blocks' lengths and each block starts at the
        # leading edge; a Selig first point continues the contour from the next one.
        if not (matches and _blocks_start_at_le(xy, n_upper)) and _continues(np.array(counts), xy):
            return name, _selig(body, pair, source), "selig"
        if not matches:
            raise InputError(f"{source}, line {counts_no}: Lednicer counts say {n_upper} upper and {n_lower} lower "
                             f"points, but the file has {len(coords)} coordinate lines (and the line is not the "
                             "first point of a Selig contour: it lies off the others)")
        upper, lower = xy[:n_upper], xy[n_upper:]
        if np.array_equal(upper[0], lower[0]):
            lower = lower[1:]  # the shared leading edge, once
        return name, np.concatenate([upper[::-1], lower]), "lednicer"
    return name, _selig(body, pair, source), "selig"


def _selig(body: list[tuple[int, str]], pair, source: str) -> np.ndarray:
    """The points of a Selig body (line number, stripped text), one block with blank lines only
    around it."""
    coords = []
    seen_gap = None
    for no, s in body:
        if not s:
            if coords:
                seen_gap = no
            continue
        if seen_gap is not None:
            raise InputError(f"{source}, line {seen_gap}: blank line between coordinates; separate upper and lower "
                             "blocks are Lednicer format, which needs the point counts (e.g. '61. 61.') on the line "
                             "after the name")
        coords.append(pair(no, s))
    xy = np.array(coords, dtype=float)
    extent = np.ptp(xy, axis=0)
    if len(xy) >= 3 and extent[0] > extent[1] and xy[0, 0] - xy[:, 0].min() < 0.25 * extent[0]:
        raise InputError(f"{source}: the coordinates start near the leading edge (x = {xy[0, 0]:g}); Selig "
                         "files run from the trailing edge over the leading edge back to the trailing edge. "
                         "Is this a Lednicer file without its point counts?")
    return xy


def _looks_like_counts(values: list[float]) -> bool:
    return all(math.isfinite(v) and v >= 2 and v == int(v) for v in values)


def _blocks_start_at_le(xy: np.ndarray, n_upper: int) -> bool:
    """Whether the Lednicer blocks (the first ``n_upper`` points, then the rest) both start near
    the leading edge: within a quarter of the x-extent of the smallest x."""
    if not 0 < n_upper < len(xy):
        return False
    near = xy[:, 0].min() + 0.25 * np.ptp(xy[:, 0])
    return bool(xy[0, 0] <= near and xy[n_upper, 0] <= near)


def _continues(point: np.ndarray, xy: np.ndarray) -> bool:
    """Whether ``point`` can be the first point of a Selig contour whose other points are ``xy``:
    it lies within their bounding box grown by their largest step, and is no farther from the
    next point than that step."""
    if len(xy) < 2:
        return False
    step = float(np.max(np.linalg.norm(np.diff(xy, axis=0), axis=1)))
    inside = np.all(point >= xy.min(axis=0) - step) and np.all(point <= xy.max(axis=0) + step)
    return bool(inside and np.linalg.norm(point - xy[0]) <= step)


def read_airfoil(path, *, max_te_gap: float = MAX_TE_GAP, sharp_tolerance: float = SHARP_TOLERANCE) -> Airfoil:
    """An Airfoil from a Selig or Lednicer coordinate file, checked as by airfoil_from_points (a
    clockwise contour is reversed and says so in ``notes``). The name is the file's first line, or
    the file name when it has none."""
    source = str(path)
    name, points, _ = parse_airfoil_dat(_decode(read_bytes(path, "airfoil"), source), source)
    try:
        return airfoil_from_points(points, name or Path(path).stem, max_te_gap=max_te_gap,
                                   sharp_tolerance=sharp_tolerance)
    except InputError as exc:
        raise InputError(f"{source}: {exc}") from None


def write_airfoil(path, airfoil: Airfoil, file_format: str = "selig") -> None:
    """Write the contour of ``airfoil`` (an Airfoil) as a Selig or Lednicer file, 12 decimals. The
    base of a blunt TE is not written (the formats have none: it is the segment between the ends)."""
    if not isinstance(airfoil, Airfoil):
        raise InputError(f"write_airfoil needs an Airfoil, got {type(airfoil).__name__}")
    if file_format not in ("selig", "lednicer"):
        raise InputError(f"unknown airfoil file format {file_format!r} (selig, lednicer)")
    name = (airfoil.name or "airfoil").splitlines()[0]
    row = "{: .12f} {: .12f}\n".format
    with atomic_write(path, binary=False) as fh:
        fh.write(name + "\n")
        if file_format == "selig":
            for x, y in airfoil.points:
                fh.write(row(x, y))
            return
        upper, lower = airfoil.upper[::-1], airfoil.lower
        fh.write(f"{len(upper)}. {len(lower)}.\n\n")
        for x, y in upper:
            fh.write(row(x, y))
        fh.write("\n")
        for x, y in lower:
            fh.write(row(x, y))
