"""Plot3D multi-block grid files (.x, .xyz, .p3d, .g), 2-D and 3-D.

Layout (whitespace-separated text when formatted, Fortran sequential records when unformatted)::

    nblocks                           (left out in single-block files)
    ni nj [nk]   for every block      (one record for all blocks)
    x y [z] [iblank]   per block      (one record per block)

Each coordinate is stored with i running fastest (Fortran order); our arrays are C-ordered
``points[i, j, (k,) d]``, so a block's values are ``points.ravel(order="F")``. 2-D files have two
dimensions and x, y; 3-D files three dimensions and x, y, z.

Unformatted records are framed by 4-byte byte counts. The reader detects text vs records,
endianness (from the first record marker), precision and iblank (from the block record sizes),
2-D vs 3-D (from the dims record, or from the header lines of a text file) and a missing nblocks
line. Records split one per coordinate are read too.

A 3-D block one point thick (usually nk = 1) is returned as a surface grid without that index,
e.g. (ni, nj, 3) for nk = 1, the form ``write_plot3d`` writes surface grids in; iblank, when present, is
returned in ``grid.metadata["iblank"]`` (int32, index shape).
"""
from __future__ import annotations

import io
import itertools
import math

import numpy as np

from .._core import InputError
from ..files import atomic_write, read_bytes
from ..structured.grid import StructuredGrid
from ._blocks import as_blocks

__all__ = ["read_plot3d", "write_plot3d"]

_TEXT_BYTES = frozenset(range(0x20, 0x7F)) | frozenset(b"\t\n\r\v\f")
_MAX_RECORD = 2**31 - 1


# --------------------------------------------------------------------------------------- writing

def write_plot3d(path, grids, ascii: bool = True, double: bool = True, dim: int | None = None) -> None:
    """Write one block or several as a multi-block Plot3D grid file.

    ``grids`` is a StructuredGrid, a list of them or a MultiBlockGrid. Planar grids (ni, nj, 2)
    are written as a 2-D file unless ``dim=3`` (then z = 0, nk = 1); surface grids (ni, nj, 3) as
    3-D with nk = 1; if any block is not planar, the whole file is 3-D. ``ascii`` picks formatted
    text or unformatted little-endian records, ``double`` float64 or float32 values.
    """
    blocks = as_blocks(grids)
    if dim not in (None, 2, 3):
        raise InputError(f"dim must be 2, 3 or None, got {dim!r}")
    planar = all(not b.is_volume and b.dim == 2 for b in blocks)
    if dim is None:
        dim = 2 if planar else 3
    if dim == 2 and not planar:
        bad = next(b for b in blocks if b.is_volume or b.dim != 2)
        raise InputError(f"cannot write block '{bad.name}' ({bad!r}) as 2-D Plot3D: only planar "
                         "(ni, nj, 2) grids are 2-D; use dim=3")
    arrays = [b.points if dim == 2 else b.as_3d() for b in blocks]
    dims = np.array([a.shape[:-1] for a in arrays], dtype=np.int32)
    if not double:
        for b in blocks:
            if np.abs(b.points).max() > np.finfo(np.float32).max:
                raise InputError(f"block '{b.name}' has coordinates beyond the float32 range; use double=True")
    dtype = np.dtype("<f8" if double else "<f4")
    values = [a.astype(dtype).ravel(order="F") for a in arrays]

    if ascii:
        fmt = "%.16e" if double else "%.8e"  # enough digits to read back the same binary value
        with atomic_write(path, binary=False) as fh:
            fh.write(f"{len(blocks)}\n")
            for d in dims:
                fh.write(" ".join(str(n) for n in d) + "\n")
            for v in values:
                _write_text_values(fh, v, fmt)
    else:
        for b, v in zip(blocks, values):
            if v.nbytes > _MAX_RECORD:
                raise InputError(f"block '{b.name}' needs {v.nbytes} bytes, more than one Fortran record "
                                 "with 4-byte markers can hold")
        with atomic_write(path) as fh:
            _write_record(fh, np.array([len(blocks)], dtype="<i4"))
            _write_record(fh, dims.astype("<i4"))
            for v in values:
                _write_record(fh, v)


def _write_text_values(fh, values: np.ndarray, fmt: str, per_line: int = 4) -> None:
    full = len(values) // per_line * per_line
    if full:
        np.savetxt(fh, values[:full].reshape(-1, per_line), fmt=fmt, delimiter=" ")
    if full < len(values):
        np.savetxt(fh, values[full:].reshape(1, -1), fmt=fmt, delimiter=" ")


def _write_record(fh, array: np.ndarray) -> None:
    marker = np.array([array.nbytes], dtype="<i4").tobytes()
    fh.write(marker)
    fh.write(array.tobytes())
    fh.write(marker)


# --------------------------------------------------------------------------------------- reading

def read_plot3d(path, dim: int | None = None) -> list[StructuredGrid]:
    """Blocks of a Plot3D grid file, named "block0", "block1", ...

    Formatted or unformatted, float32 or float64, little- or big-endian, 2-D or 3-D, with or
    without the nblocks line and iblank are all detected. ``dim`` (2 or 3) forces 2-D or 3-D when a
    text file could be read either way, and is checked against the file otherwise.
    """
    if dim not in (None, 2, 3):
        raise InputError(f"dim must be 2, 3 or None, got {dim!r}")
    data = read_bytes(path, "Plot3D")
    if not data.strip():
        raise InputError(f"{path}: empty Plot3D file")
    if all(b in _TEXT_BYTES for b in data[:4]):
        blocks = _read_text(data, dim, path)
    else:
        blocks = _read_records(data, dim, path)
    grids = []
    for n, (points, iblank) in enumerate(blocks):
        thin = [a for a in range(points.ndim - 1) if points.shape[a] == 1]
        if points.ndim == 4 and len(thin) == 1:  # a 3-D block one layer thick is a surface
            points = points.squeeze(axis=thin[0])
            iblank = None if iblank is None else iblank.squeeze(axis=thin[0])
        metadata = {} if iblank is None else {"iblank": iblank}
        try:
            grids.append(StructuredGrid(points, name=f"block{n}", metadata=metadata))
        except InputError as exc:
            raise InputError(f"{path}: {exc}") from None
    return grids


def _unpack(values: np.ndarray, dims: np.ndarray, d: int, iblank: bool):
    """Split the values after the header into (points, iblank) per block."""
    out, pos = [], 0
    for shape in dims:
        shape = tuple(int(s) for s in shape)
        n = int(np.prod(shape))
        points = values[pos:pos + n * d].reshape(shape + (d,), order="F").astype(np.float64)
        pos += n * d
        blank = None
        if iblank:
            blank = values[pos:pos + n].astype(np.int32).reshape(shape, order="F")
            pos += n
        out.append((points, blank))
    return out


# Text files ------------------------------------------------------------------------------------

class _Layout(Exception):
    """A header interpretation that does not fit the file (the message says why)."""


def _read_text(data: bytes, dim, path):
    text = data.decode("latin-1")
    try:  # Fortran may write 1.0D+00
        values = np.array(text.replace("D", "E").replace("d", "e").split(), dtype=np.float64)
    except ValueError:
        for line_no, line in enumerate(text.splitlines(), 1):
            for token in line.split():
                try:
                    float(token.replace("D", "E").replace("d", "e"))
                except ValueError:
                    raise InputError(f"{path}: line {line_no}: {token[:40]!r} is not a number; "
                                     "not a Plot3D grid file") from None
        raise InputError(f"{path}: not a Plot3D grid file (text that does not parse as numbers)") from None
    counts = [len(line.split()) for line in _first_lines(text, 2)]
    multi, d = _guess_header(values, counts + [0] * (2 - len(counts)))
    candidates = [(m, k) for m in (True, False) for k in ((dim,) if dim else (3, 2))]
    guessed = [(m, k) for m, k in candidates if multi in (None, m) and d in (None, k)]
    if len(guessed) == 1:  # the header lines say how to read the file: trust them
        try:
            return _text_blocks(values, *guessed[0])
        except _Layout as exc:
            raise InputError(f"{path}: {exc}") from None
    fits, errors = [], []
    for m, k in guessed or candidates:
        try:
            fits.append((m, k, _text_blocks(values, m, k)))
        except _Layout as exc:
            errors.append(str(exc))
    if len(fits) == 1:
        return fits[0][2]
    if fits:
        ways = ", ".join(f"{k}-D {'multi' if m else 'single'}-block" for m, k, _ in fits)
        hint = "" if dim else "; pass dim=2 or dim=3"
        raise InputError(f"{path}: ambiguous Plot3D file, it reads as {ways}{hint}")
    # Prefer an error found after a well-formed header (a count mismatch) over a bad header.
    counted = [e for e in errors if e.startswith("truncated") or e.startswith("more values")]
    raise InputError(f"{path}: {(counted or errors)[0]}")


def _first_lines(text: str, n: int) -> list[str]:
    """The first ``n`` lines that are not blank."""
    return list(itertools.islice((line for line in io.StringIO(text) if line.strip()), n))


def _guess_header(values: np.ndarray, counts: list[int]):
    """(multi-block?, dim) as far as the token counts of the first two lines tell (None: unknown)."""
    c1, c2 = counts
    if c1 in (2, 3):
        return False, c1
    if c1 != 1 or c2 == 1:  # one value per line tells nothing
        return None, None
    nblocks = values[0]
    if c2 in (2, 3):  # one line per block
        return True, c2
    for d in (2, 3):
        if c2 == d * nblocks:  # all dims on one line
            return True, d
    return True, None


def _text_blocks(values: np.ndarray, multi: bool, d: int):
    pos, nblocks = 0, 1
    if multi:
        nblocks = values[0]
        if nblocks != int(nblocks) or nblocks < 1:
            raise _Layout(f"the number of blocks must be a positive integer, got {nblocks:g}")
        nblocks, pos = int(nblocks), 1
    header = values[pos:pos + nblocks * d]
    if len(header) < nblocks * d:
        raise _Layout(f"truncated header: expected {nblocks * d} block dimensions, found {len(header)}")
    if np.any(header != np.round(header)) or np.any(np.abs(header) > _MAX_RECORD):
        raise _Layout(f"block dimensions must be integers below 2**31, got "
                      f"{' '.join(f'{v:g}' for v in header[:6])}")
    dims = header.astype(np.int64).reshape(nblocks, d)
    _check_dims(dims)
    npoints = int(_points_per_block(dims).sum())
    body = values[pos + nblocks * d:]
    expected = npoints * d
    if len(body) == expected:
        return _unpack(body, dims, d, iblank=False)
    if len(body) == expected + npoints:
        return _unpack(body, dims, d, iblank=True)
    what = f"{expected} coordinate values for {nblocks} {d}-D block(s) {_dims_text(dims)}"
    if len(body) < expected:
        raise _Layout(f"truncated file: expected {what}, found {len(body)}")
    raise _Layout(f"more values than the header allows: expected {what} (or {expected + npoints} "
                  f"with iblank), found {len(body)}")


def _check_dims(dims: np.ndarray) -> None:
    for n, shape in enumerate(dims):
        if np.any(shape <= 0):
            raise _Layout(f"block {n} has non-positive dimensions {' x '.join(str(int(s)) for s in shape)}")


def _points_per_block(dims: np.ndarray) -> np.ndarray:
    """Python integers (object array): products of int32 dims can overflow int64."""
    return np.array([math.prod(int(v) for v in shape) for shape in dims] + [0], dtype=object)[:-1]


def _dims_text(dims: np.ndarray) -> str:
    text = ", ".join(" x ".join(str(int(s)) for s in shape) for shape in dims[:4])
    return f"({text}{', ...' if len(dims) > 4 else ''})"


# Unformatted (Fortran record) files ------------------------------------------------------------

def _read_records(data: bytes, dim, path):
    try:
        return _record_blocks(data, dim)
    except _Layout as exc:
        raise InputError(f"{path}: {exc}") from None


def _split_records(data: bytes):
    """Byte order, complete records and, if the file ends inside one, (declared, available) bytes."""
    if len(data) < 4:
        raise _Layout(f"truncated file: {len(data)} bytes, not even one record marker")
    little, big = int.from_bytes(data[:4], "little", signed=True), int.from_bytes(data[:4], "big", signed=True)
    # The first record holds nblocks (4 bytes) or a single block's dims (8 or 12 bytes).
    orders = [order for v, order in ((little, "<"), (big, ">")) if v in (4, 8, 12)]
    if not orders:
        raise _Layout(f"not a Plot3D grid file: the first 4 bytes are neither text nor the marker of a "
                      f"4, 8 or 12 byte header record (they read as {little} little-endian, {big} big-endian)")
    order = orders[0]
    records, pos, cut = [], 0, None
    while pos < len(data):
        if pos + 4 > len(data):
            cut = (None, 0)
            break
        size = int.from_bytes(data[pos:pos + 4], "little" if order == "<" else "big", signed=True)
        if size < 0:
            raise _Layout(f"record markers do not match: record {len(records)} at byte {pos} has a "
                          f"negative length {size}")
        end = pos + 4 + size
        if end + 4 > len(data):
            cut = (size, max(0, min(size, len(data) - pos - 4)))
            break
        tail = int.from_bytes(data[end:end + 4], "little" if order == "<" else "big", signed=True)
        if tail != size:
            raise _Layout(f"record markers do not match: record {len(records)} at byte {pos} starts "
                          f"with {size} and ends with {tail}")
        records.append(data[pos + 4:end])
        pos = end + 4
    return order, records, cut


def _record_blocks(data: bytes, dim):
    order, records, cut = _split_records(data)
    if not records:
        raise _Layout(f"truncated file: the first record declares {cut[0]} bytes, {cut[1]} present")
    first = records[0]  # 4, 8 or 12 bytes: checked by _split_records
    if len(first) == 4:  # nblocks, then the dims of every block
        nblocks = int(np.frombuffer(first, order + "i4")[0])
        if nblocks < 1:
            raise _Layout(f"the number of blocks must be positive, got {nblocks}")
        if len(records) < 2:
            raise _Layout(f"truncated file: the header promises {nblocks} block(s) but the dims record is missing")
        size = len(records[1])
        if size % (4 * nblocks) or size // (4 * nblocks) not in (2, 3):
            raise _Layout(f"the dims record has {size} bytes; {nblocks} block(s) need {8 * nblocks} (2-D) "
                          f"or {12 * nblocks} (3-D)")
        d, dims_record, body = size // (4 * nblocks), records[1], records[2:]
    else:  # a single block without the nblocks record
        nblocks, d, dims_record, body = 1, len(first) // 4, first, records[1:]
    if dim is not None and d != dim:
        raise _Layout(f"the file holds {d}-D blocks but dim={dim} was requested")
    dims = np.frombuffer(dims_record, order + "i4").astype(np.int64).reshape(nblocks, d)
    _check_dims(dims)
    npoints = _points_per_block(dims)
    p, iblank, split = _record_layout(body, cut, npoints, d, nblocks)
    expected = []
    for n in npoints:
        expected += [int(n) * p] * d + ([int(n) * 4] if iblank else []) if split else \
            [int(n) * (d * p + 4 * iblank)]
    for k, size in enumerate(expected):
        if k < len(body) and len(body[k]) != size:
            raise _Layout(f"block record {k} has {len(body[k])} bytes, expected {size} "
                          f"({'float64' if p == 8 else 'float32'}{' + iblank' if iblank else ''})")
        if k >= len(body):
            if cut is not None and k == len(body) and cut[0] not in (None, size):
                raise _Layout(f"record markers do not match: block record {k} declares {cut[0]} bytes, "
                              f"the block dims need {size}")
            found = sum(len(r) for r in body) + (cut[1] if cut else 0)
            what = f"for {nblocks} {d}-D block(s) {_dims_text(dims)}"
            if iblank:
                raise _Layout(f"truncated file: expected {sum(expected)} bytes of coordinates and iblank "
                              f"{what}, found {found}")
            if found // p >= int(npoints.sum()) * d:
                raise _Layout("truncated file: the closing record marker of the last block is missing")
            raise _Layout(f"truncated file: expected {int(npoints.sum()) * d} values {what}, found {found // p}")
    if len(body) > len(expected) or cut is not None:
        used = sum(len(r) + 8 for r in records[:len(records) - len(body) + len(expected)])
        raise _Layout(f"unexpected data after the last block: {len(data) - used} more bytes")
    values = _decode(b"".join(body), npoints, d, p, iblank, order)
    return _unpack(values, dims, d, iblank)


def _record_layout(body, cut, npoints, d: int, nblocks: int):
    """(bytes per value, iblank?, one record per coordinate?) from the first block record's size."""
    if body:
        size = len(body[0])
    elif cut is not None and cut[0] is not None:
        size = cut[0]
    else:
        raise _Layout(f"truncated file: expected {int(npoints.sum()) * d} values for {nblocks} {d}-D "
                      "block(s), found 0")
    n = int(npoints[0])
    whole = {n * d * 8: (8, False), n * d * 4: (4, False), n * (4 * d + 4): (4, True), n * (8 * d + 4): (8, True)}
    per_coordinate = {n * 8: 8, n * 4: 4}
    total = len(body) + (cut is not None)
    if size in per_coordinate and total in (nblocks * d, nblocks * (d + 1)) and \
            (size not in whole or total != nblocks):
        return per_coordinate[size], total == nblocks * (d + 1), True
    if size in whole:
        return whole[size] + (False,)
    raise _Layout(f"block record 0 has {size} bytes, which fits neither float32 nor float64 values "
                  f"for {n} points in {d}-D")


def _decode(raw: bytes, npoints, d: int, p: int, iblank: bool, order: str) -> np.ndarray:
    """All block values as float64 (iblank values converted too), in file order."""
    if not iblank:
        return np.frombuffer(raw, f"{order}f{p}").astype(np.float64)
    parts, pos = [], 0
    for n in npoints:
        n = int(n)
        parts.append(np.frombuffer(raw, f"{order}f{p}", count=n * d, offset=pos).astype(np.float64))
        pos += n * d * p
        parts.append(np.frombuffer(raw, f"{order}i4", count=n, offset=pos).astype(np.float64))
        pos += n * 4
    return np.concatenate(parts)
