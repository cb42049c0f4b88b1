"""CGNS files of multi-block structured grids (through Debian's libcgns, in the C++ core).

One base of structured zones, one zone per block, named after the block (made unique):

- GridCoordinates: CoordinateX, CoordinateY (and CoordinateZ for surface and volume grids), i
  running fastest. Planar blocks give CellDimension 2 and PhysicalDimension 2.
- ZoneGridConnectivity: a GridConnectivity1to1 per connection from both sides (a block connected
  to itself, as across an O-grid branch cut or a C-grid wake cut, holds both records, the second
  named "<name>_rev"); a connection with a translation is periodic (GridConnectivityProperty/
  Periodic, stored by CGNS in float32, refined from the points on reading).
- ZoneBC: a BC_t per boundary patch with its point range; wall -> BCWall, farfield -> BCFarfield,
  inflow -> BCInflow, outflow -> BCOutflow, symmetry -> BCSymmetryPlane. CGNS has no periodic BC
  type: a periodic patch is UserDefined (BCTypeUserDefined); the coupling itself is the periodic
  GridConnectivity1to1, and the face keeps both, so that a solver finds a BC in family "periodic"
  there as well as the connection.
- Families are a contract with solver set-ups: every BC_t belongs to the Family_t of its kind,
  exactly "wall", "farfield", "inflow", "outflow", "periodic" or "symmetry" (the patch names are
  ours, the kinds are what a solver configuration refers to). A BC_t is named by its kind when
  it is the zone's only patch of that kind, else kind + "_" + the patch name ("periodic_lower";
  "outflow_lower" for a patch "outflow-lower"), or kind + "_" + the face where the name does not
  tell them apart (unnamed, or all of that kind in the zone named alike: an H-grid block's
  "farfield_jmax" and "farfield_imin"), with a count where that still repeats ("periodic_lower_2"
  for a second patch "periodic_lower" in the zone), cut to CGNS's 32 characters for node names:
  ``cgns_boundary_names`` gives them.
- The patch's own label (``BoundaryPatch.label``: "blade", "inlet", "periodic_upper", any length)
  is the text of a Descriptor_t "PatchLabel" under its BC_t: the BC name is cut and made unique
  per zone and the family is the kind, so neither can give the label back.

Every zone records its Ordinal so that blocks come back in order (the library lists zones by
name), and so does the record of every connection written from the side it was given for (its
position + 1; the donor side's record has none), so that connections come back in order, from
that side, with their names (an unnamed one is "conn<position + 1>" in the file and comes back so).

Reading gives a MultiBlockGrid back: each interface once; boundary patches with their kind and
label (a label equal to the kind comes back as an unnamed patch, whose label is its kind). Files
without PatchLabel descriptors (meshloom's before them, other writers') give the BC_t's name as the
label, or the family where families are patch labels (as meshloom wrote them before the families
were kinds). Boundary types other than the ones above are kept, unused, in the block's
``metadata["cgns_boundaries"]``.
"""
from __future__ import annotations

import os

import numpy as np

from .. import _core
from .._core import InputError
from ..structured.grid import StructuredGrid
from ..structured.multiblock import (FACES_2D, FACES_3D, BoundaryPatch, Connection, MultiBlockGrid, face_range,
                                     in_face_axes)
from ._blocks import as_blocks

__all__ = ["read_cgns", "write_cgns", "cgns_boundary_names", "BC_TYPES"]

BC_TYPES = {"wall": "BCWall", "farfield": "BCFarfield", "inflow": "BCInflow", "outflow": "BCOutflow",
            "symmetry": "BCSymmetryPlane", "periodic": "UserDefined"}
# CGNS types read back as one of our kinds.
_KINDS = {"BCWall": "wall", "BCWallViscous": "wall", "BCWallViscousHeatFlux": "wall",
          "BCWallViscousIsothermal": "wall", "BCWallInviscid": "wall", "BCFarfield": "farfield",
          "BCInflow": "inflow", "BCInflowSubsonic": "inflow", "BCInflowSupersonic": "inflow",
          "BCTunnelInflow": "inflow", "BCOutflow": "outflow", "BCOutflowSubsonic": "outflow",
          "BCOutflowSupersonic": "outflow", "BCTunnelOutflow": "outflow", "BCSymmetryPlane": "symmetry"}


# --------------------------------------------------------------------------------------- writing

def write_cgns(path, grid, boundaries=None) -> None:
    """Write ``grid`` (a MultiBlockGrid, a StructuredGrid or a list of them) as a CGNS file.

    ``boundaries`` (BoundaryPatch records) are added to the grid's own. The connections are checked
    first (faces must coincide); InputError names what is wrong, including the CGNS library's
    message when the file cannot be written.
    """
    if isinstance(grid, MultiBlockGrid):
        multi = MultiBlockGrid(grid.blocks, list(grid.connections), list(grid.boundaries) + list(boundaries or []))
    else:
        multi = MultiBlockGrid(as_blocks(grid), [], list(boundaries or []))
    multi.check()
    blocks = multi.blocks
    volume = blocks[0].is_volume
    cell_dim = 3 if volume else 2
    phys_dim = max(b.dim for b in blocks)
    zones = []
    for b, name in zip(blocks, _zone_names(blocks)):
        points = b.points
        if points.shape[-1] < phys_dim:  # planar blocks beside surface blocks: z = 0
            points = np.concatenate([points, np.zeros(points.shape[:-1] + (1,))], axis=-1)
        zones.append((name, np.ascontiguousarray(points, dtype=np.float64)))
    connections = [_connection_record(blocks, c, n) for n, c in enumerate(multi.connections)]
    patches = []
    for p, name in zip(multi.boundaries, cgns_boundary_names(multi)):
        begin, end = _face_box(blocks[p.block], p.face, face_range(blocks[p.block], p.face, p.range, p.label))
        patches.append(dict(name=name, zone=p.block, begin=begin, end=end, type=BC_TYPES[p.kind], family=p.kind,
                            label=p.label))
    _core.io.write_cgns(_path(path), cell_dim, phys_dim, zones, connections, patches)


def cgns_boundary_names(grid: MultiBlockGrid) -> list[str]:
    """The BC_t names write_cgns gives ``grid``'s boundary patches, in patch order (see the module
    documentation). read_cgns gives the patches' labels back, from their PatchLabel descriptors."""
    rests: dict[tuple[int, str], list[str]] = {}
    for p in grid.boundaries:
        rest = p.name  # "outflow-lower" -> "lower": "outflow_lower", not "outflow_outflow-lower"
        if rest == p.kind or (rest.startswith(p.kind) and rest[len(p.kind)] in "-_"):
            rest = rest[len(p.kind) + 1:]
        rests.setdefault((p.block, p.kind), []).append(rest)
    names, used, seen = [], set(), {key: 0 for key in rests}
    for p in grid.boundaries:
        same = rests[p.block, p.kind]
        rest = same[seen[p.block, p.kind]]
        seen[p.block, p.kind] += 1
        if len(same) == 1:
            name = p.kind
        elif rest and len(set(same)) > 1:
            # Cut to CGNS's 32 characters for node names (room for a "_N" below): the label itself
            # is kept whole in the BC's PatchLabel descriptor.
            name = f"{p.kind}_{rest}"
            if len(name) > 32:
                name = name[:29]
        else:  # the name tells the zone's patches of this kind nothing apart: their faces do
            name = f"{p.kind}_{p.face}"
        unique, count = name, 1
        while (p.block, unique) in used:  # BC names are unique per zone
            count += 1
            unique = f"{name[:28]}_{count}"
        used.add((p.block, unique))
        names.append(unique)
    return names


def _path(path) -> str:
    try:
        return os.fsdecode(os.fspath(path))
    except TypeError:
        raise InputError(f"expected a file path, got {type(path).__name__}") from None


def _zone_names(blocks: list[StructuredGrid]) -> list[str]:
    names, seen = [], set()
    for n, b in enumerate(blocks):
        name = b.name or f"block{n}"
        if name in seen:
            name = f"{name}_{n}"
        seen.add(name)
        names.append(name)
    return names


def _face_box(block: StructuredGrid, face: str, ranges) -> tuple[list[int], list[int]]:
    """(begin, end) point indices of a face range as a box in the block's index space."""
    shape = block.index_shape
    normal = "ijk".index(face[0])
    fixed = shape[normal] - 1 if face.endswith("max") else 0
    begin, end = [0] * len(shape), [0] * len(shape)
    begin[normal] = end[normal] = fixed
    for axis, (first, last) in zip(in_face_axes(face, len(shape)), ranges):
        begin[axis], end[axis] = first, last
    return begin, end


def _connection_record(blocks, c: Connection, n: int) -> dict:
    ndim = len(blocks[0].index_shape)
    ra, rb = c.ranges(blocks)
    begin, end = _face_box(blocks[c.block_a], c.face_a, ra)
    donor_begin, donor_end = _face_box(blocks[c.block_b], c.face_b, rb)
    axes_a, axes_b = in_face_axes(c.face_a, ndim), in_face_axes(c.face_b, ndim)
    if len(c.transform) != len(axes_a):
        raise InputError(f"{c.describe(blocks)}: transform needs {len(axes_a)} entries")
    normal_a, normal_b = "ijk".index(c.face_a[0]), "ijk".index(c.face_b[0])
    transform = [0] * ndim
    # Leaving one block through its face enters the other: + when one face is min, the other max.
    sign = 1 if c.face_a.endswith("max") != c.face_b.endswith("max") else -1
    transform[normal_a] = sign * (normal_b + 1)
    for axis, t in zip(axes_a, c.transform):
        m = abs(int(t)) - 1
        transform[axis] = int(np.sign(t)) * (axes_b[m] + 1)
        if t < 0:  # the donor range starts at the image of A's first point
            donor_begin[axes_b[m]], donor_end[axes_b[m]] = donor_end[axes_b[m]], donor_begin[axes_b[m]]
    return dict(name=c.name or f"conn{n + 1}", zone=c.block_a, donor=c.block_b, begin=begin, end=end,
                donor_begin=donor_begin, donor_end=donor_end, transform=transform,
                translation=None if c.translation is None else [float(v) for v in c.translation])


# --------------------------------------------------------------------------------------- reading

def read_cgns(path) -> MultiBlockGrid:
    """The first base of a CGNS file as a MultiBlockGrid: blocks (named by their zones),
    connections and boundary patches. InputError for missing, unreadable or non-CGNS files and
    for contents outside structured multi-block grids (the message names the problem)."""
    data = _core.io.read_cgns(_path(path))
    blocks = [StructuredGrid(points, name=name) for name, points in data["zones"]]
    ndim = data["cell_dim"]
    connections = []
    for rec in data["connections"]:
        face_a, ranges_a = _face_of(blocks[rec["zone"]], rec["begin"], rec["end"], path)
        face_b, ranges_b = _face_of(blocks[rec["donor"]], rec["donor_begin"], rec["donor_end"], path)
        axes_a, axes_b = in_face_axes(face_a, ndim), in_face_axes(face_b, ndim)
        transform = []
        for axis in axes_a:
            t = rec["transform"][axis]
            transform.append(int(np.sign(t)) * (axes_b.index(abs(t) - 1) + 1))
        whole = all(r is None for r in (ranges_a, ranges_b))
        translation = rec["translation"]
        if translation is not None:
            translation = tuple(translation[:blocks[0].dim])
        connections.append(Connection(rec["zone"], face_a, rec["donor"], face_b, tuple(transform), rec["name"],
                                      None if whole else _or_whole(blocks[rec["zone"]], face_a, ranges_a),
                                      None if whole else _or_whole(blocks[rec["donor"]], face_b, ranges_b),
                                      translation))
    patches = []
    for rec in data["boundaries"]:
        block = blocks[rec["zone"]]
        face, ranges = _face_of(block, rec["begin"], rec["end"], path)
        # Our files hold the label in a descriptor; older ones named the BC by patch (families by
        # kind) or both the BC and the family by patch label.
        family = rec["family"]
        label = rec["label"] or (rec["name"] if not family or family in BC_TYPES else family)
        kind = _KINDS.get(rec["type"])
        if kind is None and rec["type"] == "UserDefined" and "periodic" in (family or label).lower():
            kind = "periodic"
        if kind is None:
            block.metadata.setdefault("cgns_boundaries", []).append(
                dict(name=rec["name"], type=rec["type"], family=rec["family"], label=rec["label"], face=face,
                     range=ranges))
            continue
        patches.append(BoundaryPatch(rec["zone"], face, kind, "" if label == kind else label, ranges))
    return MultiBlockGrid(blocks, connections, patches)


def _face_of(block: StructuredGrid, begin, end, path):
    """(face name, in-face ranges or None for the whole face) of a point box on a block face."""
    shape = block.index_shape
    lo, hi = np.minimum(begin, end), np.maximum(begin, end)
    normal = int(np.flatnonzero(lo == hi)[0])  # the core checked: exactly one flat axis, on the boundary
    faces = FACES_3D if len(shape) == 3 else FACES_2D
    face = faces[2 * normal + (1 if lo[normal] == shape[normal] - 1 else 0)]
    ranges = tuple((int(lo[a]), int(hi[a])) for a in in_face_axes(face, len(shape)))
    whole = all(r == (0, shape[a] - 1) for r, a in zip(ranges, in_face_axes(face, len(shape))))
    if whole:
        return face, None
    return face, ranges[0] if len(ranges) == 1 else ranges


def _or_whole(block: StructuredGrid, face: str, ranges):
    if ranges is not None:
        return ranges
    whole = face_range(block, face, None, "")
    return whole[0] if len(whole) == 1 else whole
