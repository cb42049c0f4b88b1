"""The documentation's examples work: every ```python block of README.md and of the pages under
docs/ runs, each page's blocks in order in one namespace (as a reader pasting them into one session
would), in a fresh temporary folder; every ```cpp block compiles against the installed library and
runs; every ``meshloom ...`` line of the ```sh blocks parses. ```text, ```toml and other blocks are
not run. An example too heavy to run belongs in a ```text block or gets smaller sizes: this whole
file runs in well under a minute."""
import contextlib
import io
import re
import shlex
import shutil
import subprocess
from pathlib import Path

import pytest

import meshloom
from meshloom.cli.command import build_parser
from meshloom.cli.options import negative_values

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


@pytest.mark.parametrize("page", [p for p in PAGES if blocks(p, "cpp")], ids=label)
def test_cpp_examples_compile_and_run(page, tmp_path):
    """Each ```cpp block is a whole program: compiled against the installed headers and library
    (as a solver team would, here without CMake), it runs and exits with 0."""
    compiler = shutil.which("g++") or shutil.which("c++")
    assert compiler, "the C++ examples need g++ (scripts/install-system-deps.sh installs it)"
    prefix = Path(meshloom.cmake_prefix())
    for n, (line, code) in enumerate(blocks(page, "cpp")):
        source, program = tmp_path / f"example{n}.cpp", tmp_path / f"example{n}"
        source.write_text(code)
        built = subprocess.run([compiler, "-std=c++17", f"-I{prefix / 'include'}", str(source), f"-L{prefix / 'lib'}",
                                "-lmeshloom", f"-Wl,-rpath,{prefix / 'lib'}", "-o", str(program)],
                               capture_output=True, text=True)
        assert built.returncode == 0, f"{label(page)}:{line}: the example does not compile\n{built.stderr}"
        ran = subprocess.run([str(program)], capture_output=True, text=True)
        assert ran.returncode == 0, f"{label(page)}:{line}: the example exits with {ran.returncode}\n{ran.stderr}"


def test_readme_has_an_example_per_half():
    code = "\n".join(code for _, code in blocks(README, "python"))
    assert "meshloom.airfoil" in code or "meshloom.structured" in code, "a structured-grid example"
    assert "meshloom.pipeline.vessel_surface" in code or "meshloom.image" in code, "an image-to-surface example"


# Placeholders the shell examples use for numbers a reader fills in (a seed point in mm, a voxel).
PLACEHOLDERS = {"X": "10", "Y": "10", "Z": "10", "I": "5", "J": "5", "K": "5"}


def shell_commands() -> list[tuple[str, str]]:
    """(page, command line) for every ``meshloom ...`` line of the shell examples (continuations
    joined, comments cut); lines with an ellipsis stand for many commands and are left out."""
    found = []
    for page in PAGES:
        for _, code in blocks(page, "sh"):
            for line in code.replace("\\\n", " ").splitlines():
                line = line.split(" #")[0].strip()
                m = re.search(r"(?:^|[\s;&|(])(?:\S*/)?meshloom\s+(.*)$", line)
                if m and "..." not in line:
                    found.append((label(page), m[1]))
    return found


@pytest.mark.parametrize("page, line", shell_commands())
def test_shell_examples_parse(page, line):
    """Each example's whole command line parses: the command exists and takes every option as
    written (a misspelled or removed option fails here)."""
    argv = [PLACEHOLDERS.get(word, word.split("|")[0]) for word in shlex.split(line)]
    parser = build_parser()
    out = io.StringIO()
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(out):
            parser.parse_args(negative_values(parser, argv))
    except SystemExit as exit_:  # --help exits 0; a refused argument exits 2
        assert exit_.code == 0, f"{page}: 'meshloom {line}' does not parse\n{out.getvalue()}"


def test_shell_examples_are_found():
    lines = shell_commands()
    assert len(lines) > 20 and any(line.startswith("surface ") for _, line in lines)


def test_a_misspelled_option_fails_to_parse():
    with pytest.raises(AssertionError, match="does not parse"):
        test_shell_examples_parse("made up", "airfoil --naca 0012 --topolgy C -o x.cgns")
