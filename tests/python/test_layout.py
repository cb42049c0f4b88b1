"""One room per concept, across the layers: an algorithm has the same file stem in its public C++
header (cpp/include/meshloom/<area>/), its binding (bindings/<area>/), its C++ test
(cpp/tests/<area>/) and, where Python calls it, its Python module (python/meshloom/<area>/); and the
README's "Where things are" map names files that exist. The few headers that are not algorithms
(types, options) are listed here with the reason."""
from __future__ import annotations

import re
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
HEADERS = REPO / "cpp" / "include" / "meshloom"
AREAS = sorted(p.name for p in HEADERS.iterdir() if p.is_dir())

# Headers that hold types or options, converted in bindings/convert.cpp or included by the
# algorithms that use them, rather than bound as calls of their own.
NOT_BOUND = {"structured/grid": "Points, Grid2, Grid3: the containers every binding converts (bindings/convert.cpp)",
             "structured/interior_control": "the control-function options of elliptic.hpp and elliptic_3d.hpp"}
# Headers without a C++ test of their own: types, options and validation that every algorithm's
# test exercises.
NOT_TESTED_ALONE = {"structured/grid": "validated through every structured test",
                    "structured/interior_control": "options, tested through test_elliptic*.cpp",
                    "image/voxels": "VoxelGeometry, VoxelIndex: types, tested through every image test"}
# Bindings that no Python module wraps: the Marching Tetrahedra benchmark's anchor, the voxel
# conversions the image bindings share, and the CGAL/TetGen calls the next issues build on
# (test_runtime.py calls them).
NOT_WRAPPED = {"image/contour_volume", "image/voxels", "surface/delaunay_2d", "volume/tetrahedralize_box"}


def headers() -> list[str]:
    return sorted(f"{p.parent.name}/{p.stem}" for area in AREAS for p in (HEADERS / area).glob("*.hpp"))


def bindings() -> list[str]:
    return sorted({f"{p.parent.name}/{p.stem}" for p in (REPO / "bindings").glob("*/*.[ch]pp")})


def test_the_tree_is_there():
    assert {"structured", "airfoil", "image"} <= set(AREAS) and len(headers()) > 20


@pytest.mark.parametrize("stem", headers())
def test_every_public_header_is_bound_under_its_own_name(stem):
    if stem in NOT_BOUND:
        return
    assert (REPO / "bindings" / f"{stem}.cpp").exists() or (REPO / "bindings" / f"{stem}.hpp").exists(), stem


@pytest.mark.parametrize("stem", headers())
def test_every_public_header_has_its_cpp_test(stem):
    if stem in NOT_TESTED_ALONE:
        return
    area, name = stem.split("/")
    longer = [s.split("/")[1] for s in headers() if s.startswith(f"{area}/{name}_")]  # elliptic_3d for elliptic
    tests = [p.stem[len("test_"):] for p in (REPO / "cpp" / "tests" / area).glob(f"test_{name}*.cpp")]
    own = [t for t in tests if (t == name or t.startswith(name + "_"))
           and not any(t == s or t.startswith(s + "_") for s in longer)]
    assert own, f"no cpp/tests/{area}/test_{name}.cpp (or test_{name}_<case>.cpp)"


@pytest.mark.parametrize("stem", bindings())
def test_every_binding_has_its_header_and_python_module(stem):
    if stem in ("bindings/module", "bindings/convert"):
        return
    assert (HEADERS / f"{stem}.hpp").exists(), f"bindings/{stem} binds no header of that name"
    if stem not in NOT_WRAPPED:
        module = REPO / "python" / "meshloom" / f"{stem}.py"
        assert module.exists(), f"no python/meshloom/{stem}.py for bindings/{stem}"


def test_the_exceptions_are_still_needed():
    """An exception left behind after its header gained a binding, a test or a module is noise."""
    present = set(headers())
    assert set(NOT_BOUND) <= present and set(NOT_TESTED_ALONE) <= present and NOT_WRAPPED <= present
    for stem in NOT_BOUND:
        assert not (REPO / "bindings" / f"{stem}.cpp").exists(), stem
    for stem in NOT_WRAPPED:
        assert not (REPO / "python" / "meshloom" / f"{stem}.py").exists(), stem


def where_things_are() -> str:
    text = (REPO / "README.md").read_text()
    start, end = text.index("[start:where]"), text.index("[end:where]")
    return text[start:end]


def test_the_readme_map_names_files_that_exist():
    """Every path in the README's map (a backticked name ending in .py, .hpp or /) exists, read
    from python/meshloom/ or cpp/include/meshloom/ as the map's columns say."""
    rows = [line for line in where_things_are().splitlines() if line.startswith("| ") and "---" not in line][1:]
    assert len(rows) >= 15
    checked = 0
    for row in rows:
        cells = [c.strip() for c in row.strip("|").split("|")]
        for cell, root in ((cells[2], REPO / "python" / "meshloom"), (cells[3], HEADERS)):
            for name in re.findall(r"`([\w/.]+)`", cell):
                if name.endswith((".py", ".hpp")) or name.endswith("/"):
                    path = root / name
                    # A room not built yet exists in Python only (a package with its docstring).
                    assert path.exists() or (name.endswith("/") and (REPO / "python" / "meshloom" / name).exists()), \
                        f"README map: {name} ({row[:40]}...)"
                    checked += 1
    assert checked > 30


def test_python_test_files_have_unique_names():
    # The test folders are not packages, so pytest imports each file by its bare name: two files of
    # one name in different areas stop collection on a clean checkout.
    seen: dict[str, list[str]] = {}
    for path in (REPO / "tests" / "python").rglob("test_*.py"):
        seen.setdefault(path.name, []).append(str(path.relative_to(REPO)))
    assert not {name: paths for name, paths in seen.items() if len(paths) > 1}
