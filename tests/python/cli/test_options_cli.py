"""What the commands share (cli/options.py): the format a file name asks for, negative numbers
reaching the commands' checks, the first cell from --y-plus."""

import pytest

from meshloom import io
from meshloom.cli import main

AIRFOIL = ["airfoil", "--naca", "0012", "--topology", "O", "--ni", "81", "--nj", "21", "--first-cell", "1e-4",
           "--farfield", "5"]


CASCADE = ["cascade", "--naca", "0012", "--pitch", "1", "--stagger", "20", "--ni", "61", "--nj", "17"]


def _is_text(path) -> bool:
    return all(c in b"0123456789+-.eE \t\r\n" for c in path.read_bytes()[:2000])


@pytest.mark.parametrize("command,name,check", [
    (AIRFOIL, "g.cgns", lambda p: io.read_cgns(p).blocks[0].points.shape == (81, 21, 2)),
    (AIRFOIL, "g.CGNS", lambda p: io.read_cgns(p).blocks[0].points.shape == (81, 21, 2)),
    (AIRFOIL, "g.su2", lambda p: p.read_text().startswith("NDIME= 2")),
    (AIRFOIL, "g.vts", lambda p: io.read_grid(p)[0].points.shape == (81, 21, 2)),
    (AIRFOIL, "g.xyz", lambda p: _is_text(p) and io.read_plot3d(p)[0].points.shape == (81, 21, 2)),
    (AIRFOIL, "g.grid", lambda p: _is_text(p) and io.read_plot3d(p)[0].points.shape == (81, 21, 2)),
    (CASCADE, "row.cgns", lambda p: len(io.read_cgns(p).connections) == 2),
    (CASCADE, "row.su2", lambda p: p.read_text().startswith("NDIME= 2") and "MARKER_TAG= periodic_upper" in p.read_text()),
    (CASCADE, "row.p3d", lambda p: _is_text(p) and io.read_plot3d(p)[0].points.shape == (61, 17, 2)),
    (["example", "triangle"], "t.vtm", lambda p: len(io.read_grid(p)) == 1),
    (["example", "triangle"], "t.g", lambda p: _is_text(p) and len(io.read_plot3d(p)) == 1),
])
def test_the_file_name_sets_the_format(tmp_path, capsys, command, name, check):
    out = tmp_path / name
    assert main([*command, "-o", str(out)]) == 0
    assert check(out)


@pytest.mark.parametrize("command,name,fmt", [(AIRFOIL, "g.x", "plot3d"), (AIRFOIL, "g.p3d", "plot3d"),
                                              (CASCADE, "row.x", "plot3d"), (AIRFOIL, "g.grid", "cgns"),
                                              (["example", "triangle"], "t.xyz", "plot3d")])
def test_a_format_that_fits_the_name_is_used(tmp_path, capsys, command, name, fmt):
    out = tmp_path / name
    assert main([*command, "-o", str(out), "--format", fmt]) == 0
    if fmt == "plot3d":
        assert not _is_text(out) and io.read_plot3d(out)[0].num_points > 0  # unformatted, as asked
    else:
        assert io.read_cgns(out).blocks[0].points.shape == (81, 21, 2)  # an unknown ending: --format says


@pytest.mark.parametrize("command,name,message", [
    (CASCADE, "row.vts", "cannot write row.vts: .vts is vts, which this command does not write"),
    (["example", "triangle"], "t.cgns", "cannot write t.cgns: .cgns is cgns"),
])
def test_an_ending_the_command_cannot_write_is_refused_before_the_work(tmp_path, capsys, command, name, message):
    out = tmp_path / name
    assert main([*command, "-o", str(out)]) == 2
    captured = capsys.readouterr()
    assert message in captured.err
    assert "wrote" not in captured.out and not list(tmp_path.iterdir())  # nothing built, nothing written


@pytest.mark.parametrize("command,name,fmt,check", [
    # The issue's own command: -o grid.x --format plot3d-ascii|plot3d|cgns|su2.
    (AIRFOIL, "grid.x", "cgns", lambda p: io.read_cgns(p).blocks[0].points.shape == (81, 21, 2)),
    (AIRFOIL, "grid.x", "su2", lambda p: p.read_text().startswith("NDIME= 2")),
    (AIRFOIL, "g.cgns", "plot3d-ascii", lambda p: _is_text(p) and io.read_plot3d(p)[0].points.shape == (81, 21, 2)),
    (CASCADE, "row.cgns", "su2", lambda p: p.read_text().startswith("NDIME= 2")),
])
def test_a_format_given_is_used_with_a_note_when_the_ending_says_otherwise(tmp_path, capsys, command, name, fmt,
                                                                           check):
    out = tmp_path / name
    assert main([*command, "-o", str(out), "--format", fmt]) == 0
    assert f"note: writing {name} as {fmt}, as --format says" in capsys.readouterr().out
    assert check(out)


def test_formats_and_help_name_the_same_choices(capsys):
    from meshloom.cli.airfoil import AIRFOIL_FORMATS
    from meshloom.cli.cascade import CASCADE_FORMATS
    from meshloom.cli.command import build_parser

    parser = build_parser()
    commands = next(a for a in parser._actions if a.dest == "command").choices
    for name, formats in (("airfoil", AIRFOIL_FORMATS), ("cascade", CASCADE_FORMATS)):
        action = next(a for a in commands[name]._actions if a.dest == "format")
        assert tuple(action.choices) == formats and action.default is None  # the name decides by default
        assert ".cgns cgns" in action.help and "used as given" in action.help
    # The --format names are a contract: scripts pass them.
    assert AIRFOIL_FORMATS == ("plot3d-ascii", "plot3d", "vts", "cgns", "su2")
    assert CASCADE_FORMATS == ("plot3d-ascii", "plot3d", "cgns", "su2")


@pytest.mark.parametrize("command,message", [
    (["airfoil", "--naca", "0012", "--first-cell", "-1e-5"], "first_cell must be positive, got -1e-05"),
    (["airfoil", "--naca", "0012", "--farfield", "-1.5e1"], "farfield must be positive, got -15"),
    (["airfoil", "--naca", "0012", "--first-cell", "-inf"], "first_cell must be positive, got -inf"),
    (["cascade", "--naca", "0012", "--stagger", "0", "--pitch", "-9e-1"], "pitch must be positive, got -0.9"),
    (["cascade", "--naca", "0012", "--stagger", "0", "--pitch", "1", "--first-cell", "-2E-3"],
     "first_cell must be positive, got -0.002"),
])
def test_negative_numbers_in_exponent_form_reach_the_commands_checks(tmp_path, capsys, command, message):
    # argparse alone takes "-1e-5" for an option: "expected one argument".
    assert main([*command, "-o", str(tmp_path / "g.x")]) == 2
    err = capsys.readouterr().err
    assert message in err and "expected one argument" not in err


def test_negative_rewriting_follows_the_named_command_only():
    # phantom --seed takes one integer, segment and surface --seed three coordinates (mm, often
    # negative): the latter must reach argparse as given.
    from meshloom.cli.command import build_parser
    from meshloom.cli.options import negative_values

    parser = build_parser()
    argv = ["segment", "img.nii", "--seed", "-12.5", "30", "4", "-o", "m.nii.gz"]
    assert negative_values(parser, argv) == argv
    assert parser.parse_args(argv).seed == [[-12.5, 30.0, 4.0]]
    assert negative_values(parser, ["phantom", "--seed", "-1e3", "-o", "p.nii"])[1] == "--seed=-1e3"
    assert negative_values(parser, ["airfoil", "--first-cell", "-1e-5"])[1:] == ["--first-cell=-1e-5"]


@pytest.mark.parametrize("command", [AIRFOIL, CASCADE])
@pytest.mark.parametrize("args,message", [
    (["--y-plus", "1"], "--y-plus needs --reynolds"),
    (["--reynolds", "1e6"], "--reynolds goes with --y-plus"),
    (["--y-plus", "1", "--reynolds", "1e6", "--first-cell", "1e-4"], "give --first-cell or --y-plus"),
    (["--y-plus", "-1", "--reynolds", "1e6"], "y_plus must be positive, got -1"),
    (["--y-plus", "1", "--reynolds", "0"], "reynolds must be positive, got 0"),
])
def test_y_plus_errors(tmp_path, capsys, command, args, message):
    base = [a for a in command if a not in ("--first-cell", "1e-4")]
    assert main([*base, *args, "-o", str(tmp_path / "g.x")]) == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "g.x").exists()

