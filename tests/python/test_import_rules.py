"""The package's layout rules, read from the source with ast (DESIGN.md, "Layers"):

- no import cycles between modules (every import counts, those inside functions too);
- imports go one way between packages: each package imports only the packages listed for it in
  ALLOWED (structured -> airfoil -> cascade; io imports only the data types; examples and
  pipeline sit above the areas, cli on top);
- no module imports another module's private names, and a private module (``_name.py``) is
  imported only from inside the package that holds it;
- a package's ``__init__`` imports its own modules only.

Each rule has a test that it can fail: the checks run on small made-up trees too.
"""
from __future__ import annotations

import ast
from pathlib import Path

import pytest

SOURCE = Path(__file__).resolve().parents[2] / "python" / "meshloom"
ROOT = "meshloom"

# Modules at the top of the package that every layer may use (and that use nothing above them).
BASE = {"meshloom._core", "meshloom._arrays", "meshloom.progress", "meshloom.files"}

# package -> the packages its modules may import (besides their own package and BASE).
AREAS = {"structured", "airfoil", "cascade", "image", "surface", "centerline", "volume", "partition"}
ALLOWED = {
    "structured": set(),
    "surface": set(),
    "image": {"surface"},
    "centerline": {"image", "surface"},
    "volume": {"surface", "centerline"},
    "partition": {"volume"},
    "airfoil": {"structured"},
    "io": {"structured", "airfoil", "surface", "image", "centerline", "volume"},
    "cascade": {"structured", "airfoil", "io"},  # io: a blade given as a coordinate file
    "plot": AREAS,
    "examples": AREAS | {"io"},
    "pipeline": AREAS | {"io", "plot", "examples"},
    "cli": AREAS | {"io", "plot", "examples", "pipeline", ""},  # "": the root package (__version__)
    "": AREAS | {"io", "cli"},  # meshloom/__init__.py and __main__.py
}
# io serializes the data types of the areas and imports nothing else of theirs.
DATA_TYPES = {"meshloom.structured.grid", "meshloom.structured.multiblock", "meshloom.airfoil.section",
              "meshloom.surface.triangle_surface", "meshloom.image.volume", "meshloom.centerline.tree"}


def module_files(source: Path, root: str = ROOT) -> dict[str, Path]:
    """Dotted module name -> file, for every .py file under ``source`` (packages by __init__.py)."""
    out = {}
    for path in sorted(source.rglob("*.py")):
        parts = [root, *path.relative_to(source).with_suffix("").parts]
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = path
    return out


def is_package(name: str, files: dict[str, Path]) -> bool:
    return files[name].name == "__init__.py"


def imports(name: str, path: Path, files: dict[str, Path], extra_modules=frozenset()):
    """(line, imported module, imported name or None) of every import of a meshloom module in the
    file, anywhere in it. ``from X import a`` gives X.a when that is a module, else X with name a."""
    known = set(files) | set(extra_modules)
    package = name if is_package(name, files) else name.rpartition(".")[0]
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.split(".")[0] == ROOT:
                    yield node.lineno, alias.name, None
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if target.split(".")[0] != ROOT:
                continue
            for alias in node.names:
                sub = f"{target}.{alias.name}"
                yield (node.lineno, sub, None) if sub in known else (node.lineno, target, alias.name)


def graph(files: dict[str, Path], extra_modules=frozenset()) -> dict[str, set[str]]:
    return {name: {m for _, m, _ in imports(name, path, files, extra_modules) if m != name}
            for name, path in files.items()}


def cycles(edges: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components with more than one module (Tarjan), each sorted."""
    index, low, stack, on_stack, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in edges.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                out.append(sorted(component))

    for v in sorted(edges):
        if v not in index:
            visit(v)
    return out


def package_of(module: str, files: dict[str, Path]) -> str:
    """The package one level below the root that holds ``module`` ('structured' for
    meshloom.structured.tfi), '' for the root and its own modules (meshloom.progress, meshloom._core)."""
    parts = module.split(".")
    top = ".".join(parts[:2])
    return parts[1] if len(parts) > 1 and top in files and is_package(top, files) else ""


def layer_violations(files: dict[str, Path], extra_modules=frozenset()) -> list[str]:
    out = []
    for name, path in files.items():
        here = package_of(name, files)
        if name in BASE:
            for line, target, _ in imports(name, path, files, extra_modules):
                if target not in BASE and target != ROOT:
                    out.append(f"{name}:{line} imports {target}: base modules import only base modules")
            continue
        for line, target, _ in imports(name, path, files, extra_modules):
            if target in BASE:
                continue
            there = package_of(target, files)
            if there == here:
                continue
            if there not in ALLOWED.get(here, set()):
                out.append(f"{name}:{line} imports {target}: package '{here or ROOT}' may not import '{there or ROOT}'")
            elif here == "io" and there in AREAS and target not in DATA_TYPES:
                out.append(f"{name}:{line} imports {target}: io imports only the areas' data types")
    return out


def private_violations(files: dict[str, Path], extra_modules=frozenset()) -> list[str]:
    out = []
    for name, path in files.items():
        for line, target, imported in imports(name, path, files, extra_modules):
            if imported is not None and imported.startswith("_") and not imported.startswith("__"):
                out.append(f"{name}:{line} imports the private name {imported} of {target}")
            parts = target.split(".")
            for k, part in enumerate(parts):
                holder = ".".join(parts[:k])
                if part.startswith("_") and not part.startswith("__") and k > 0:
                    inside = name == holder or name.startswith(holder + ".")
                    if not inside:
                        out.append(f"{name}:{line} imports {target}, private to {holder}")
    return out


def init_violations(files: dict[str, Path], extra_modules=frozenset()) -> list[str]:
    out = []
    for name, path in files.items():
        if not is_package(name, files):
            continue
        for line, target, _ in imports(name, path, files, extra_modules):
            if not target.startswith(name + "."):
                out.append(f"{name}/__init__.py:{line} imports {target}, which is not one of its own modules")
    return out


@pytest.fixture(scope="module")
def files():
    found = module_files(SOURCE)
    assert len(found) > 50 and "meshloom.structured.tfi" in found  # the real tree, not an empty folder
    return found


EXTENSIONS = {"meshloom._core"}  # compiled: no .py file


def test_no_import_cycles(files):
    assert cycles(graph(files, EXTENSIONS)) == []


def test_packages_import_one_way(files):
    assert layer_violations(files, EXTENSIONS) == []


def test_no_private_names_across_modules(files):
    assert private_violations(files, EXTENSIONS) == []


def test_package_inits_export_their_own_modules(files):
    assert init_violations(files, EXTENSIONS) == []


def test_every_package_has_a_rule(files):
    packages = {package_of(n, files) for n in files if n not in BASE}
    assert packages <= set(ALLOWED), packages - set(ALLOWED)


def test_the_area_rooms_exist(files):
    for area in AREAS | {"io", "plot", "examples", "pipeline", "cli"}:
        assert f"{ROOT}.{area}" in files, area


# --- the checks find what they are meant to find, on small trees written for the purpose -------

def _tree(tmp_path: Path, sources: dict[str, str]) -> dict[str, Path]:
    for rel, text in sources.items():
        path = tmp_path / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return module_files(tmp_path)


def test_a_cycle_through_a_function_level_import_is_found(tmp_path):
    files = _tree(tmp_path, {
        "__init__.py": "", "structured/__init__.py": "",
        "structured/grid.py": "def quality(self):\n    from .quality import grid_quality\n",
        "structured/quality.py": "from .grid import StructuredGrid\n",
    })
    assert cycles(graph(files)) == [["meshloom.structured.grid", "meshloom.structured.quality"]]


def test_an_upward_import_is_found(tmp_path):
    files = _tree(tmp_path, {
        "__init__.py": "", "structured/__init__.py": "", "airfoil/__init__.py": "", "io/__init__.py": "",
        "structured/tfi.py": "from ..airfoil.section import naca\n",
        "airfoil/section.py": "from ..structured.tfi import tfi\n",
        "io/plot3d.py": "from ..structured.tfi import tfi\nfrom ..structured.grid import StructuredGrid\n",
        "structured/grid.py": "",
    })
    assert layer_violations(files) == [
        "meshloom.io.plot3d:1 imports meshloom.structured.tfi: io imports only the areas' data types",
        "meshloom.structured.tfi:1 imports meshloom.airfoil.section: package 'structured' may not import 'airfoil'",
    ]


def test_private_names_and_modules_are_found(tmp_path):
    files = _tree(tmp_path, {
        "__init__.py": "", "image/__init__.py": "", "io/__init__.py": "", "_arrays.py": "",
        "io/_common.py": "", "io/plot3d.py": "from ._common import atomic_write\nfrom .._arrays import real_array\n",
        "image/segment.py": "def _otsu(v):\n    return v\n",
        "image/fuzzy.py": "from .segment import _otsu\nfrom ..io._common import atomic_write\n",
    })
    assert private_violations(files) == [
        "meshloom.image.fuzzy:1 imports the private name _otsu of meshloom.image.segment",
        "meshloom.image.fuzzy:2 imports meshloom.io._common, private to meshloom.io",
    ]


def test_an_init_that_reexports_another_package_is_found(tmp_path):
    files = _tree(tmp_path, {
        "__init__.py": "", "structured/__init__.py": "from .tfi import tfi\nfrom ..airfoil.section import naca\n",
        "structured/tfi.py": "", "airfoil/__init__.py": "", "airfoil/section.py": "",
    })
    assert init_violations(files) == [
        "meshloom.structured/__init__.py:2 imports meshloom.airfoil.section, which is not one of its own modules"]
