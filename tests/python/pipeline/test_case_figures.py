"""The comparison figures of the example cases (meshloom.pipeline.case_figures): each runs its
cases and writes a PNG with content."""
from meshloom.pipeline import case_figures


def test_plot_wall_cases_writes_a_picture(tmp_path):
    path = case_figures.plot_wall_cases(tmp_path / "wall.png", layers=4)
    assert path.exists() and path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert path.stat().st_size > 20_000  # three rows of grid lines, not an empty canvas


def test_plot_hold_cases_writes_a_picture(tmp_path):
    path = case_figures.plot_hold_cases(tmp_path / "hold.png", layers=4)
    assert path.exists() and path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert path.stat().st_size > 20_000  # three rows of grid lines, not an empty canvas


def test_plot_mixed_walls_writes_a_picture(tmp_path):
    path = case_figures.plot_mixed_walls(tmp_path / "mixed.png")
    assert path.exists() and path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert path.stat().st_size > 20_000  # four panels of grid lines, not an empty canvas


def test_plot_sliding_cases_writes_a_png(tmp_path):
    out = case_figures.plot_sliding_cases(tmp_path / "sliding.png")
    assert out.exists() and out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_write_layer_pictures(tmp_path):
    paths = case_figures.write_layer_pictures(tmp_path, names=["ellipse-eps0.25", "corner-exterior"])
    assert [p.name for p in paths] == ["layers-ellipse-eps0.25.png", "layers-corner-exterior.png"]
    for p in paths:
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
