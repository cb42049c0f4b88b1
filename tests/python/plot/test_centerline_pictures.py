"""Pictures of centerline trees: the MIP with the centerlines coloured by radius and the translucent
surface with the centerlines and branch-point markers, with both renderers; bad input refused."""
import numpy as np
import pytest

import meshloom
from meshloom.centerline import CenterlineTree
from meshloom.examples.phantoms import make_phantom
from meshloom.image import marching_tetrahedra
from meshloom.plot import plot_centerlines_mip, render_centerlines

PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def tree_phantom():
    """A two-generation tree phantom, its exact centerline tree (the truth's runs, each daughter
    starting at its parent's last point index) and its surface."""
    ph = make_phantom("tree", shape=(64, 64, 48), spacing=(0.4, 0.4, 0.5), generations=2)
    t = ph.truth
    branches = []
    for n, (start, stop) in enumerate(t.branches):
        run = np.arange(start, stop)
        if t.parent[n] >= 0:
            run[0] = t.branches[t.parent[n]][1] - 1  # the parent's last point, shared
        branches.append(run)
    tree = CenterlineTree(t.points, t.radius, branches, t.parent)
    return ph, tree, marching_tetrahedra(ph.volume, 0.5)


def test_the_mip_picture_shows_the_centerlines_and_branch_points(tmp_path, tree_phantom):
    ph, tree, _ = tree_phantom
    assert len(tree.branch_points) >= 1
    path = plot_centerlines_mip(ph.volume, tree, tmp_path / "mip.png", axis="k")
    assert path.read_bytes()[:8] == PNG and path.stat().st_size > 20_000
    plain = meshloom.plot.plot_mip(ph.volume, tmp_path / "plain.png")
    assert path.read_bytes() != plain.read_bytes()


@pytest.mark.parametrize("backend", ["matplotlib", "auto"])
def test_the_rendering_shows_a_translucent_surface_with_the_centerlines(tmp_path, tree_phantom, backend):
    _, tree, surface = tree_phantom
    path = render_centerlines(surface, tree, tmp_path / f"render-{backend}.png", backend=backend, size=(400, 300))
    assert path.read_bytes()[:8] == PNG and path.stat().st_size > 10_000


def test_bad_input_is_refused(tmp_path, tree_phantom):
    ph, tree, surface = tree_phantom
    with pytest.raises(meshloom.InputError, match="CenterlineTree"):
        plot_centerlines_mip(ph.volume, {"points": tree.points}, tmp_path / "x.png")
    with pytest.raises(meshloom.InputError, match="png"):
        plot_centerlines_mip(ph.volume, tree, tmp_path / "x.jpg")
    with pytest.raises(meshloom.InputError, match="opacity"):
        render_centerlines(surface, tree, tmp_path / "x.png", opacity=0)
    with pytest.raises(meshloom.InputError, match="TriangleSurface"):
        render_centerlines(None, tree, tmp_path / "x.png")
    with pytest.raises(meshloom.InputError, match="axis"):
        plot_centerlines_mip(ph.volume, tree, tmp_path / "x.png", axis="z")
    # the options every 3-D picture checks alike (plot._render.render_options)
    for options, words in ((dict(backend="povray"), "backend"), (dict(size=(8, 8)), "size"),
                           (dict(max_triangles=10), "max_triangles")):
        with pytest.raises(meshloom.InputError, match=words):
            render_centerlines(surface, tree, tmp_path / "x.png", **options)


@pytest.mark.parametrize("picture", ["mip", "matplotlib", "auto"])
def test_a_sac_the_extraction_reported_is_marked(tmp_path, tree_phantom, picture):
    import matplotlib.image

    ph, tree, surface = tree_phantom
    bp = tree.points[tree.branch_points[0].point]
    marked = CenterlineTree(tree.points, tree.radius, tree.branches, tree.parent,
                            info={"sacs": {"sacs": [{"centre_mm": (bp + 1.0).tolist(), "radius_mm": 2.0}]}})

    def draw(t, name):
        if picture == "mip":
            return plot_centerlines_mip(ph.volume, t, tmp_path / name)
        return render_centerlines(surface, t, tmp_path / name, backend=picture, size=(400, 300))

    def cyan(path):  # the sac's colour, which no radius of the colour scale has
        rgb = matplotlib.image.imread(path)[..., :3]
        return int(np.count_nonzero((rgb[..., 0] < 0.4) & (rgb[..., 1] > 0.7) & (rgb[..., 2] > 0.85)))

    assert cyan(draw(marked, "sac.png")) > cyan(draw(tree, "plain.png")) + 50
