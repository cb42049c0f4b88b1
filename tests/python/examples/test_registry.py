"""The registry of named examples (meshloom.examples.registry.ALL): the builders are the modules'
own, and ``meshloom example NAME`` writes what they build."""
import numpy as np

from meshloom import io
from meshloom.cli import main
from meshloom.examples import hyperbolic as hx
from meshloom.examples import successive_layers as layer_cases
from meshloom.examples.registry import ALL


def test_examples_registry_and_cli(tmp_path, corner_jacobians):
    assert ALL["sphere-band"] is hx.sphere_band and ALL["wing"] is hx.wing and ALL["sphere"] is hx.sphere
    assert ALL["ogive-body"] is hx.ogive_body
    target = tmp_path / "sphere.x"
    assert main(["example", "sphere-band", "-o", str(target)]) == 0
    (block,) = io.read_plot3d(target)
    assert block.points.shape == (65, 25, 33, 3)
    assert corner_jacobians(block.points).min() > 0


def test_lecture_cases_are_cli_examples(tmp_path):
    assert {f"layers-{name}" for name in layer_cases.CASES} <= set(ALL)
    assert main(["example", "layers-ellipse-eps0.25-undamped", "-o", str(tmp_path / "e.x")]) == 0
    grid = io.read_plot3d(tmp_path / "e.x")[0]
    assert grid.points.shape == (81, 11, 2)  # the seam line repeated, as O-grids are written
    np.testing.assert_array_equal(grid.points[0], grid.points[-1])
