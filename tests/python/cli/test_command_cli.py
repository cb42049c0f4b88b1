"""The meshloom command as a whole (cli/command.py): its help, python -m meshloom, errors as
messages and exit codes."""

import subprocess
import sys

import pytest

from meshloom import io
from meshloom.cli import main


def test_help_lists_the_commands():
    out = subprocess.run([sys.executable, "-m", "meshloom.cli", "--help"], capture_output=True, text=True, check=True)
    for command in ("build", "quality", "plot", "example", "demo"):
        assert command in out.stdout
    out = subprocess.run([sys.executable, "-m", "meshloom.cli", "plot", "--help"], capture_output=True, text=True,
                         check=True)
    assert "--metric" in out.stdout and "coordinate units" in out.stdout


def test_python_dash_m_meshloom_runs_the_command(tmp_path):
    run = [sys.executable, "-m", "meshloom"]
    version = subprocess.run([*run, "--version"], capture_output=True, text=True)
    assert version.returncode == 0 and version.stdout.startswith("meshloom ")
    helped = subprocess.run([*run, "cascade", "--help"], capture_output=True, text=True)
    assert helped.returncode == 0 and "usage: meshloom cascade" in helped.stdout and "--y-plus" in helped.stdout
    out = tmp_path / "e.x"
    built = subprocess.run([*run, "example", "triangle", "-o", str(out)], capture_output=True, text=True)
    assert built.returncode == 0 and io.read_plot3d(out)[0].num_points > 0
    failed = subprocess.run([*run, "airfoil", "--naca", "00x2", "-o", str(tmp_path / "g.x")], capture_output=True,
                            text=True)
    assert failed.returncode == 2 and "meshloom airfoil: error:" in failed.stderr and "NACA" in failed.stderr
    refused = subprocess.run([*run, "airfoil", "--topology", "Q"], capture_output=True, text=True)
    assert refused.returncode == 2 and "invalid choice" in refused.stderr  # argparse's exit code passes too


@pytest.mark.parametrize("command", [["airfoil", "--naca", "0012", "--ni", "81", "--nj", "21"],
                                     ["cascade", "--naca", "0012", "--pitch", "1", "--stagger", "20", "--ni", "61",
                                      "--nj", "17"]])
@pytest.mark.parametrize("where", ["output", "plot"])
def test_an_unwritable_output_is_an_error_message_not_a_traceback(tmp_path, capsys, command, where):
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder\n")
    out, png = tmp_path / "g.x", tmp_path / "g.png"
    if where == "output":
        out = blocker / "g.x"
    else:
        png = blocker / "g.png"
    assert main([*command, "-o", str(out), "--plot", str(png)]) == 2
    err = capsys.readouterr().err
    assert f"meshloom {command[0]}: error:" in err and "a-file" in err and "Traceback" not in err

