"""Writes the API reference at build time (mkdocs-gen-files): one page per public module of the
meshloom package, found by walking python/meshloom, so that a module added later appears without
editing the docs. Private modules (any part of the dotted name starting with "_": meshloom._core,
meshloom._arrays, io._vtk_xml, __main__) are skipped.

A module's page renders its docstring and members. A package's page renders its docstring, the
members its __init__ defines itself (and those it exports from a private module), a table of the names it exports (``__all__``) with the module
each one is defined in, and its modules; the exported names are documented once, on the page of
the module that defines them (a cross-reference to the package-level name, such as
[StructuredGrid][meshloom.structured.StructuredGrid] in the guide, leads there: mkdocstrings
follows the import). Everything is read by static analysis (griffe): the compiled module
is not needed."""
from __future__ import annotations

import os
import re
from pathlib import Path

import griffe
import mkdocs_gen_files

ROOT = Path(__file__).resolve().parents[1]
SOURCE = ROOT / "python"
PACKAGE = "meshloom"


def is_public(path: str) -> bool:
    return not any(part.startswith("_") for part in path.split("."))


def page_of(module: griffe.Module) -> Path:
    """reference/meshloom/structured/index.md for a package, reference/meshloom/structured/tfi.md
    for a module."""
    parts = module.path.split(".")
    return Path("reference", *parts, "index.md") if module.is_init_module else Path("reference", *parts).with_suffix(".md")


def link(from_page: Path, to_page: Path) -> str:
    return Path(os.path.relpath(to_page, from_page.parent)).as_posix()


def first_sentence(obj) -> str:
    """The first sentence of an object's docstring, for a table cell."""
    doc = None if resolved(obj) is None else resolved(obj).docstring
    if doc is None:
        return ""
    text = " ".join(doc.value.strip().split("\n\n", 1)[0].split())
    # The first sentence: a full stop before a capital letter, not one of an abbreviation.
    end = re.search(r"(?<!Fig)(?<!eq)(?<!eqs)(?<!e\.g)(?<!i\.e)(?<!vs)\.\s+(?=[A-Z`])", text)
    text = text if end is None else text[:end.start() + 1]
    return text.replace("|", "\\|")


def resolved(obj):
    """The object an alias points to (itself if not an alias), None where static analysis cannot
    follow it (names of the compiled module)."""
    try:
        return obj.final_target if obj.is_alias else obj
    except (griffe.AliasResolutionError, griffe.CyclicAliasError):
        return None


def kind_of(obj) -> str:
    target = resolved(obj)
    if target is None:
        return "compiled" if obj.target_path.startswith(f"{PACKAGE}._core") else "name"
    return "compiled" if "compiled" in target.labels else target.kind.value


def modules(package: griffe.Module):
    """Every public module and package under ``package``, the package first, in name order."""
    yield package
    for name in sorted(package.modules):
        module = package.modules[name]
        if not name.startswith("_") and not module.is_alias:
            yield from modules(module)


def find(root: griffe.Module, path: str):
    """The object at a dotted path, None where static analysis cannot reach it."""
    obj = root
    for part in path.split(".")[1:]:
        obj = resolved(obj)
        if obj is None or part not in obj.members:
            return None
        obj = obj.members[part]
    return obj


def exports(package: griffe.Module) -> list[tuple[str, str]]:
    """(name, dotted path of what it is) for each name the package exports. A function imported
    under the name of its own module (``from .tfi import tfi``) is the function: griffe keeps the
    module as the member, the import says what the name is."""
    if package.exports is not None:
        names = list(package.exports)
    else:  # no __all__: its public names, without what it imports from elsewhere (pathlib.Path)
        names = [name for name, member in package.members.items() if not name.startswith("_")
                 and not (member.is_alias and not member.target_path.startswith(PACKAGE + "."))]
    out = []
    for name in names:
        if name in package.imports:
            out.append((name, package.imports[name]))
        elif name in package.members:
            member = package.members[name]
            out.append((name, member.target_path if member.is_alias else member.path))
    return out


def package_page(root: griffe.Module, package: griffe.Module, page: Path) -> str:
    names = exports(package)
    # Rendered here: what the __init__ defines, and what it exports from a private module of its
    # own (which has no page).
    def here(name: str, path: str) -> bool:
        target = find(root, path)
        if target is None or resolved(target) is None or resolved(target).is_module:
            return False
        return path == f"{package.path}.{name}" or (
            path.startswith(package.path + ".") and not is_public(path.rsplit(".", 1)[0]))

    local = [name for name, path in names if here(name, path)]
    members = "[" + ", ".join(local) + "]" if local else "false"
    out = [f"# `{package.path}`\n", f"::: {package.path}\n    options:\n      members: {members}\n"]
    rows = []
    for name, path in names:
        if name in local:
            continue
        target = find(root, path)
        if target is not None and resolved(target) is not None and resolved(target).is_module:
            continue  # a module: in the table of modules below
        where = path.rsplit(".", 1)[0]
        if not is_public(path) or target is None:
            rows.append(f"| `{name}` | {'compiled' if path.startswith(PACKAGE + '._core') else ''} | `{path}` | |")
            continue
        target_page = page_of(find(root, where))
        rows.append(f"| [`{name}`][{path}] | {kind_of(target)} | [`{where}`]({link(page, target_page)}) "
                    f"| {first_sentence(target)} |")
    if rows:
        out += ["## Exported names\n",
                "Each name is documented on the page of the module that defines it.\n",
                "| name | kind | defined in | |", "|---|---|---|---|", *rows, ""]
    subs = [m for name, m in sorted(package.modules.items()) if not name.startswith("_") and not m.is_alias]
    if subs:
        out += ["## Modules\n", "| module | |", "|---|---|"]
        out += [f"| [`{m.path}`]({link(page, page_of(m))}) | {first_sentence(m)} |" for m in subs]
        out.append("")
    return "\n".join(out) + "\n"


def main() -> None:
    root = griffe.load(PACKAGE, search_paths=[str(SOURCE)], allow_inspection=False, resolve_aliases=True,
                       resolve_external=False,
                       extensions=griffe.load_extensions(str(ROOT / "docs" / "griffe_meshloom.py")))
    nav = mkdocs_gen_files.Nav()
    for module in modules(root):
        page = page_of(module)
        nav[tuple(module.path.split("."))] = page.relative_to("reference").as_posix()
        with mkdocs_gen_files.open(page, "w") as out:
            if module.is_init_module:
                out.write(package_page(root, module, page))
            else:
                out.write(f"# `{module.path}`\n\n::: {module.path}\n")
    with mkdocs_gen_files.open("reference/SUMMARY.md", "w") as summary:
        summary.writelines(nav.build_literate_nav())


main()
