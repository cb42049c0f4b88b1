"""Boundary names in the files of the airfoil and cascade grids: CGNS families are exactly the kinds
(wall, farfield, inflow, outflow, periodic), SU2 markers the kinds with the two periodic sides apart."""
import re

import pytest

from meshloom import _core
from meshloom.airfoil import naca
from meshloom.airfoil.airfoil_grid import airfoil_grid
from meshloom.cascade.cascade_grid import cascade_grid
from meshloom.io import read_cgns, su2_markers, write_cgns, write_su2

KINDS = {"wall", "farfield", "inflow", "outflow", "periodic"}
TYPES = {"wall": "BCWall", "farfield": "BCFarfield", "inflow": "BCInflow", "outflow": "BCOutflow",
         "periodic": "UserDefined"}


def build(case):
    if case.startswith("airfoil"):
        return airfoil_grid(naca("0012"), case[-1], ni=161, nj=31, first_cell=1e-4, farfield=8).multiblock()
    return cascade_grid("6412", 0.8, inlet_angle=45, outlet_angle=15, ni=121, nj=33, first_cell=2e-3,
                        topology=case[-1]).multiblock


@pytest.fixture(scope="module", params=["airfoil C", "airfoil H", "cascade H", "cascade O", "cascade C"])
def grid(request):
    return request.param, build(request.param)


def test_cgns_families_are_the_kinds(grid, tmp_path, cgnscheck):
    case, multi = grid
    path = tmp_path / "g.cgns"
    write_cgns(path, multi)
    records = _core.io.read_cgns(str(path))["boundaries"]
    assert len(records) == len(multi.boundaries)
    for r in records:
        assert r["family"] in KINDS and r["type"] == TYPES[r["family"]], r
    per_zone = {}
    for r in records:
        per_zone.setdefault(r["zone"], []).append(r)
    for zone in per_zone.values():
        names = [r["name"] for r in zone]
        assert len(set(names)) == len(names)
        for r in zone:
            alone = sum(s["family"] == r["family"] for s in zone) == 1
            assert r["name"] == r["family"] if alone else r["name"].startswith(r["family"] + "_"), (case, names)
    used = {p.kind for p in multi.boundaries}
    assert used >= {"wall", "farfield" if case.startswith("airfoil") else "periodic"}
    assert set(re.findall(r'checking family "([^"]+)"', cgnscheck(path))) == used
    back = read_cgns(path)
    key = lambda p: (p.block, p.face, p.kind, p.range)  # noqa: E731
    assert sorted(map(key, back.boundaries)) == sorted(map(key, multi.boundaries))
    assert len(back.connections) == len(multi.connections)  # the periodic faces keep their connections too


def test_su2_markers_are_the_kinds_with_both_periodic_sides(grid, tmp_path):
    case, multi = grid
    markers = su2_markers(multi)
    kinds = {p.kind for p in multi.boundaries}
    assert set(markers) - {"periodic_lower", "periodic_upper"} == kinds - {"periodic"}
    write_su2(tmp_path / "g.su2", multi)
    text = (tmp_path / "g.su2").read_text().split()
    counts = {text[k + 1]: int(text[k + 3]) for k, word in enumerate(text) if word == "MARKER_TAG="}
    assert list(counts) == markers
    if case.startswith("cascade"):
        assert counts["periodic_lower"] == counts["periodic_upper"] > 0  # SU2 pairs the two sides
    else:
        assert "periodic" not in kinds


def test_long_patch_names_are_cut_to_fit_cgns(tmp_path):
    # CGNS names hold 32 characters: two 29-character labels that fit on their own get the kind in
    # front and must still fit, apart.
    from dataclasses import replace

    from meshloom.io.cgns import cgns_boundary_names

    multi = build("airfoil C")
    walls = [k for k, p in enumerate(multi.boundaries) if p.kind == "wall"]
    boundaries = list(multi.boundaries)
    boundaries[walls[0]] = replace(boundaries[walls[0]], name="lower_blade_surface_section_a", range=(0, 80))
    boundaries.append(replace(boundaries[walls[0]], name="upper_blade_surface_section_b", range=(80, 160)))
    multi = replace(multi, boundaries=boundaries)
    names = cgns_boundary_names(multi)
    assert all(len(n) <= 32 for n in names) and len(set(names)) == len(names)
    write_cgns(tmp_path / "long.cgns", multi)
    records = _core.io.read_cgns(str(tmp_path / "long.cgns"))["boundaries"]
    assert {r["name"] for r in records} >= {names[walls[0]], names[-1]}
    # The BC names are cut; the labels come back whole from the PatchLabel descriptors.
    assert {p.label for p in read_cgns(tmp_path / "long.cgns").boundaries} >= \
        {"lower_blade_surface_section_a", "upper_blade_surface_section_b"}
