"""SU2 native mesh files (.su2) of multi-block grids, written through meshio.

The blocks become one unstructured mesh (``MultiBlockGrid.merged()``: quads in 2-D, hexahedra in
3-D, points along connections shared, periodic pairs kept apart) and every boundary patch becomes
marker elements (lines in 2-D, quads in 3-D). Markers are named by kind, as a solver configuration
refers to them (``MARKER_HEATFLUX= (wall, 0.0)``, ``MARKER_FAR= (farfield)``): all wall patches
make one marker "wall", and so for farfield, inflow, outflow and symmetry. Periodic patches do
not merge by kind, since SU2 pairs two markers, one side and its image one translation away
(``MARKER_PERIODIC= (periodic_lower, periodic_upper, 0, 0, 0, 0, 0, 0, 0, pitch, 0)``):

- a named patch's marker is its label when that starts with "periodic", else "periodic_<label>"
  (patches of one label are one side, in pieces);
- an unnamed patch (label "periodic") on one side of periodic connections (with a translation)
  takes the side's name: "periodic_lower" for the side that the translation carries onto
  "periodic_upper" (the translation taken with its largest component positive, so the two ways
  of writing one connection agree); a second translation gives "periodic2_lower" /
  "periodic2_upper", and so on (a name that a label already uses for something else gets "_2");
- an unnamed patch on no periodic connection is "periodic_<face>" ("periodic_<face>_<block
  index>" where blocks share that face name): nothing says which patches are one side.

Markers come in order of first appearance.

meshio writes the points and cells. Its SU2 writer (meshio 5.3) numbers markers (``MARKER_TAG=
1``) and fails on marker elements, while SU2 configuration files name markers, so the marker
section (``NMARK``, ``MARKER_TAG= wall``, ``MARKER_ELEMS``, elements) is written here. meshio.read
prints a warning about named markers and numbers them 1, 2, ... in file order (cell data "su2:tag"), i.e. in
the order of ``su2_markers(grid)``.
"""
from __future__ import annotations

import io
import re

import numpy as np

from .._core import InputError
from ..files import atomic_write
from ..structured.multiblock import MultiBlockGrid, face_range
from ._blocks import as_blocks

__all__ = ["write_su2", "su2_markers", "patch_markers"]


def su2_markers(grid: MultiBlockGrid) -> list[str]:
    """The marker names write_su2 gives ``grid``'s boundary patches, in file order."""
    return list(dict.fromkeys(patch_markers(grid)))


def patch_markers(grid: MultiBlockGrid) -> list[str]:
    """The marker of every boundary patch of ``grid``, in patch order (see the module
    documentation). InputError for an unnamed periodic patch that overlaps both sides of periodic
    connections, or two translations, so that no one marker fits it."""
    labelled = [_labelled(p) for p in grid.boundaries]
    sides = _periodic_sides(grid)
    unconnected = [(p.block, p.face) for p, m, side in zip(grid.boundaries, labelled, sides)
                   if m is None and side is None]
    taken = {m for m in labelled if m is not None}
    renamed: dict[str, str] = {}
    out = []
    def fresh(marker: str) -> str:
        """``marker``, or with _2, _3... where a label already took it (the same name, the same marker)."""
        if marker not in renamed:
            unique, count = marker, 1
            while unique in taken:
                count += 1
                unique = f"{marker}_{count}"
            renamed[marker] = unique
            taken.add(unique)
        return renamed[marker]

    for p, marker, side in zip(grid.boundaries, labelled, sides):
        if marker is None and side is not None:
            k, upper = side
            marker = fresh(f"periodic{k + 1 if k else ''}_{'upper' if upper else 'lower'}")
        elif marker is None:
            shared = len({b for b, f in unconnected if f == p.face}) > 1
            marker = fresh(f"periodic_{p.face}_{p.block}" if shared else f"periodic_{p.face}")
        out.append(marker)
    return out


def _labelled(patch) -> str | None:
    """The marker a patch's kind or label gives it; None for an unnamed periodic patch."""
    if patch.kind != "periodic":
        return patch.kind
    if patch.label == "periodic":
        return None
    return patch.label if patch.label.startswith("periodic") else f"periodic_{patch.label}"


def _periodic_sides(grid: MultiBlockGrid) -> list[tuple[int, bool] | None]:
    """For every unnamed periodic patch, (translation number, upper side) of the periodic
    connections it overlaps (by at least a cell edge); None for other patches and where none."""
    scale = max(float(np.ptp(b.points.reshape(-1, b.dim), axis=0).max()) for b in grid.blocks)
    translations: list[np.ndarray] = []
    sides: list[tuple[int, int, str, tuple, int, bool]] = []  # block, face, range, translation number, upper
    for c in grid.connections:
        if c.translation is None:
            continue
        t = np.asarray(c.translation, dtype=np.float64)
        flip = t[np.argmax(np.abs(t))] < 0
        t = -t if flip else t
        k = next((n for n, u in enumerate(translations) if np.max(np.abs(u - t)) <= 1e-9 * max(scale, 1e-300)),
                 None)
        if k is None:
            k = len(translations)
            translations.append(t)
        ra, rb = c.ranges(grid.blocks)
        sides.append((c.block_a, c.face_a, ra, k, flip))      # A + translation = B
        sides.append((c.block_b, c.face_b, rb, k, not flip))
    out: list[tuple[int, bool] | None] = []
    for p in grid.boundaries:
        if _labelled(p) is not None:
            out.append(None)
            continue
        ranges = face_range(grid.blocks[p.block], p.face, p.range, f"boundary patch '{p.label}'")
        found = {(k, upper) for block, face, r, k, upper in sides
                 if (block, face) == (p.block, p.face)
                 and all(max(a0, b0) < min(a1, b1) for (a0, a1), (b0, b1) in zip(ranges, r))}
        if len(found) > 1:
            raise InputError(f"periodic boundary patch on face {p.face} of block '{grid.blocks[p.block].name}' "
                             "overlaps both sides of periodic connections (or two translations): split it, or "
                             "name its parts to choose their SU2 markers")
        out.append(found.pop() if found else None)
    return out


def write_su2(path, grid, boundaries=None, tol: float = 1e-9) -> None:
    """Write ``grid`` (a MultiBlockGrid, or blocks without connections) as an SU2 mesh, with
    ``boundaries`` (BoundaryPatch records) added to the grid's own as markers. Planar 2-D or
    volume grids only (SU2 has no surface meshes); InputError names the problem."""
    import meshio

    if isinstance(grid, MultiBlockGrid):
        multi = MultiBlockGrid(grid.blocks, list(grid.connections), list(grid.boundaries) + list(boundaries or []))
    else:
        multi = MultiBlockGrid(as_blocks(grid), [], list(boundaries or []))
    if not multi.blocks[0].is_volume and multi.blocks[0].dim != 2:
        raise InputError("SU2 meshes are planar 2-D or volume grids; this grid is a surface in 3-D")
    markers = patch_markers(multi)
    names = list(dict.fromkeys(markers))
    for name in names:
        if not re.fullmatch(r"[A-Za-z0-9_.+-]+", name):
            raise InputError(f"SU2 marker name {name!r} may only hold letters, digits and _ . + -")
    mesh = multi.merged(tol)
    ids = multi.merged_point_ids(tol)
    volume = multi.blocks[0].is_volume
    elements, tags = [], []
    for p, marker in zip(multi.boundaries, markers):
        block = multi.blocks[p.block]
        ranges = face_range(block, p.face, p.range, f"boundary patch '{p.label}'")
        axis, end = "ijk".index(p.face[0]), p.face.endswith("max")
        face = np.take(ids[p.block], -1 if end else 0, axis=axis)
        face = face[tuple(slice(a, b + 1) for a, b in ranges)]
        if volume:
            e = np.stack([face[:-1, :-1], face[1:, :-1], face[1:, 1:], face[:-1, 1:]], axis=-1).reshape(-1, 4)
        else:
            e = np.stack([face[:-1], face[1:]], axis=-1)
        elements.append(e)
        tags.append(names.index(marker) + 1)
    kind = "hexahedron" if volume else "quad"
    buffer = io.BytesIO()
    meshio.su2.write(buffer, meshio.Mesh(mesh.points, [(kind, mesh.cells[0].data)]))
    text = buffer.getvalue()
    # meshio's writer (5.3) fails on marker elements and numbers markers; it writes "NMARK= 0"
    # for a mesh without them, and the markers follow here, named, in SU2's own layout.
    if not text.endswith(b"NMARK= 0\n"):
        raise InputError("unexpected SU2 layout from meshio (no trailing NMARK section)")
    text = text[:-len(b"NMARK= 0\n")]
    marker = io.BytesIO()
    marker.write(f"NMARK= {len(names)}\n".encode())
    su2_type = 9 if volume else 3  # quadrilateral / line
    for n, name in enumerate(names, start=1):
        e = np.concatenate([el for el, t in zip(elements, tags) if t == n])
        marker.write(f"MARKER_TAG= {name}\nMARKER_ELEMS= {len(e)}\n".encode())
        np.savetxt(marker, np.column_stack([np.full(len(e), su2_type), e]), fmt="%d")
    with atomic_write(path) as fh:
        fh.write(text)
        fh.write(marker.getvalue())
