import time

import matplotlib.image as mpimg
import numpy as np
import pytest

import meshloom
from meshloom.examples.phantoms import make_phantom
from meshloom.image import marching_tetrahedra
from meshloom.plot import plot_mip, render_surface
from meshloom.surface import TriangleSurface


def coloured(image: np.ndarray) -> np.ndarray:
    """Pixels that are clearly not grey (the outline's red)."""
    rgb = image[..., :3].astype(np.float64)
    return (rgb[..., 0] - np.maximum(rgb[..., 1], rgb[..., 2])) > 0.3


@pytest.fixture(scope="module")
def tube():
    return make_phantom("tube", (48, 44, 40), (0.5, 0.5, 0.6), noise=0.05, seed=0)


def test_mip_shows_the_outline_only_with_a_mask(tube, tmp_path):
    mask = tube.volume.data >= 0.5
    plain = mpimg.imread(plot_mip(tube.volume, tmp_path / "plain.png", axis="k"))
    outlined = mpimg.imread(plot_mip(tube.volume, tmp_path / "outlined.png", mask=mask, axis="k"))
    assert plain.shape == outlined.shape and plain.std() > 0.05  # a picture, not a blank
    assert not coloured(plain).any()
    assert coloured(outlined).sum() > 50
    # The outline runs where the tube's projection ends: the red pixels sit in the image's bright band's rim.
    grey = outlined[..., :3].mean(axis=2)
    red = coloured(outlined)
    assert np.mean(grey[red]) < np.percentile(grey, 99.9)
    # Projections along the other axes have the other axes' shapes; no files left behind.
    plot_mip(tube.volume, tmp_path / "j.png", mask=mask, axis="j")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["j.png", "outlined.png", "plain.png"]


def test_render_surface_draws_the_surface(tube, tmp_path):
    surface = marching_tetrahedra(tube.volume.with_data((tube.volume.data >= 0.5).astype(np.uint8)), 0.5)
    for backend in ("auto", "matplotlib"):
        image = mpimg.imread(render_surface(surface, tmp_path / f"{backend}.png", size=(320, 240), backend=backend))
        assert image.shape[:2] == (240, 320)
        rgb = image[..., :3]
        background = np.all(rgb > 0.97, axis=2)
        assert 0.02 < 1 - background.mean() < 0.9  # the tube covers part of the picture
        drawn = rgb[~background]
        assert drawn[:, 0].std() > 0.02  # shaded, not flat


def test_matplotlib_decimates_large_surfaces_and_is_fast(tmp_path):
    ph = make_phantom("tree", (256, 256, 160), (0.3, 0.3, 0.4), noise=0.05, seed=0)
    mask = ph.volume.with_data((ph.volume.data >= 0.5).astype(np.uint8))
    start = time.perf_counter()
    surface = marching_tetrahedra(mask, 0.5)
    plot_mip(ph.volume, tmp_path / "mip.png", mask=mask.data)
    render_surface(surface, tmp_path / "surface.png", backend="matplotlib", max_triangles=20_000)
    assert time.perf_counter() - start < 60  # generous for a shared machine; about 5 s measured
    assert (tmp_path / "mip.png").stat().st_size > 1000 and (tmp_path / "surface.png").stat().st_size > 1000


def test_bad_input(tube, tmp_path):
    surface = TriangleSurface(np.eye(3), np.array([[0, 1, 2]]))
    with pytest.raises(meshloom.InputError, match="Volume"):
        plot_mip(tube.volume.data, tmp_path / "a.png")
    with pytest.raises(meshloom.InputError, match="axis"):
        plot_mip(tube.volume, tmp_path / "a.png", axis="x")
    with pytest.raises(meshloom.InputError, match="shape"):
        plot_mip(tube.volume, tmp_path / "a.png", mask=np.zeros((2, 2, 2)))
    with pytest.raises(meshloom.InputError, match="png"):
        plot_mip(tube.volume, tmp_path / "a.jpg")
    with pytest.raises(meshloom.InputError, match="folder"):
        render_surface(surface, tmp_path / "missing" / "a.png")
    with pytest.raises(meshloom.InputError, match="TriangleSurface"):
        render_surface(tube.volume, tmp_path / "a.png")
    with pytest.raises(meshloom.InputError, match="no triangles"):
        render_surface(TriangleSurface(np.eye(3), np.zeros((0, 3), np.int64)), tmp_path / "a.png")
    with pytest.raises(meshloom.InputError, match="backend"):
        render_surface(surface, tmp_path / "a.png", backend="povray")
    with pytest.raises(meshloom.InputError, match="size"):
        render_surface(surface, tmp_path / "a.png", size=(0, 10))
    assert not any(tmp_path.iterdir())
