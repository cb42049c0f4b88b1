"""The documentation's examples work: every ```python block of README.md and of the pages under
docs/ runs, each page's blocks in order in one namespace (as a reader pasting them into one session
would), in a fresh temporary folder. ```sh, ```text, ```toml and other blocks are not run; the
commands the shell examples name must exist. An example too heavy to run belongs in a ```text block
or gets smaller sizes: this whole file runs in well under a minute."""
import contextlib
import io
import re
from pathlib import Path

import pytest

from meshloom.cli import main

ROOT = Path(__file__).resolve().parents[2]
README = ROOT / "README.md"
PAGES = [README, *sorted((ROOT / "docs").rglob("*.md"))]
FENCE = re.compile(r"^```(?P<lang>[\w+-]*)[^\n]*\n(?P<code>.*?)^```[ \t]*$", re.S | re.M)


def blocks(page: Path, lang: str) -> list[tuple[int, str]]:
    """(first line number, code) of each ```lang block of ``page``."""
    text = page.read_text()
    return [(text.count("\n", 0, m.start("code")) + 1, m["code"]) for m in FENCE.finditer(text) if m["lang"] == lang]


def label(page: Path) -> str:
    return page.relative_to(ROOT).as_posix()


@pytest.mark.parametrize("page", [p for p in PAGES if blocks(p, "python")], ids=label)
def test_python_examples_run(page, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    namespace = {"__name__": "__main__"}
    for line, code in blocks(page, "python"):
        # Blank lines in front so that a traceback names the line of the page.
        exec(compile("\n" * (line - 1) + code, str(page), "exec"), namespace)


def test_readme_has_an_example_per_half():
    code = "\n".join(code for _, code in blocks(README, "python"))
    assert "meshloom.airfoil" in code or "meshloom.structured" in code, "a structured-grid example"
    assert "meshloom.pipeline.vessel" in code or "meshloom.image" in code, "an image-to-surface example"


def shell_commands() -> list[tuple[str, str]]:
    """(page, command) for every ``meshloom COMMAND`` the shell examples run."""
    found = set()
    for page in PAGES:
        for _, code in blocks(page, "sh"):
            for m in re.finditer(r"(?:^|[\s;&|(])(?:\S*/)?meshloom\s+([a-z][\w-]*)", code, flags=re.M):
                found.add((label(page), m[1]))
    return sorted(found)


@pytest.mark.parametrize("page, command", shell_commands())
def test_shell_examples_name_real_commands(page, command):
    out = io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(out), pytest.raises(SystemExit) as exit_:
        main([command, "--help"])
    assert exit_.value.code == 0, f"{page}: 'meshloom {command}' is not a command\n{out.getvalue()}"
