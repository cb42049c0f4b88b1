import numpy as np
import pytest

from meshloom.airfoil import naca
from meshloom.cascade.cascade_grid import cascade_grid
from meshloom.plot.grids import leading_edge_box, plot_cascade

PNG = b"\x89PNG\r\n\x1a\n"


def test_leading_edge_box_frames_the_nose_of_a_turned_blade():
    angle = np.radians(30.0)
    turn = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    blade = 2.0 * naca("0012", n=121).points @ turn.T + [5.0, -1.0]  # chord 2, LE at (5, -1)
    xmin, xmax, ymin, ymax = leading_edge_box(blade, chord=2.0, half=0.05, behind=0.03)
    assert xmax - xmin == pytest.approx(0.2) and ymax - ymin == pytest.approx(0.2)
    centre = np.array([xmin + xmax, ymin + ymax]) / 2
    np.testing.assert_allclose(centre, [5.0, -1.0] + 0.06 * np.array([np.cos(angle), np.sin(angle)]), atol=1e-3)
    inside = (blade[:, 0] > xmin) & (blade[:, 0] < xmax) & (blade[:, 1] > ymin) & (blade[:, 1] < ymax)
    assert 0 < inside.sum() < len(blade) // 2 and inside[len(blade) // 2]  # the nose, not the whole blade


def test_plot_cascade_writes_the_passages_and_the_wall_zoom(tmp_path):
    cascade = cascade_grid("6412", 0.8, stagger=30.0, ni=101, nj=25, first_cell=2e-3)
    picture, wall = plot_cascade(cascade, tmp_path / "row.png", title="row")
    assert picture == tmp_path / "row.png" and wall == tmp_path / "row-wall.png"
    for path in (picture, wall):
        assert path.read_bytes()[:8] == PNG and path.stat().st_size > 20_000
    assert picture.read_bytes() != wall.read_bytes()
    assert not list(tmp_path.glob("*.part"))
    # The zoom frames blade 1's nose with grid on both sides: passage 0 below it, passage 1 above.
    xmin, xmax, ymin, ymax = leading_edge_box(cascade.blade + np.asarray(cascade.translation), cascade.chord)
    for passage in cascade.passages(2):
        p = passage.points.reshape(-1, 2)
        inside = (p[:, 0] > xmin) & (p[:, 0] < xmax) & (p[:, 1] > ymin) & (p[:, 1] < ymax)
        assert inside.sum() > 20, passage.name
