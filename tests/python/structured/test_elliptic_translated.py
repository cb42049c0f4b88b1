"""elliptic(): translated periodic pairs with index offsets and wall control on j = nj - 1."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import meshloom
from meshloom.structured.elliptic import elliptic

LENGTH, HEIGHT = 2.0, 1.0


def sheared_strip(ni, nj, offset):
    """Affine grid: point i of j = 0 plus (0, HEIGHT) is point i + offset of j = nj - 1."""
    i, j = np.meshgrid(np.arange(ni), np.arange(nj), indexing="ij")
    s = j / (nj - 1)
    dx = LENGTH / (ni - 1)
    return np.stack([dx * (i - s * offset), HEIGHT * s], axis=-1)


def pair_range(ni, offset):
    return max(0, -offset), ni - 1 - max(0, offset)


def wobbled(exact, offset, amount, seed):
    """The interior and the pair's free j = 0 points (with their partners) moved."""
    rng = np.random.default_rng(seed)
    g = exact.copy()
    g[1:-1, 1:-1] += rng.uniform(-amount, amount, g[1:-1, 1:-1].shape)
    first, last = pair_range(len(g), offset)
    g[first + 1:last, 0, 0] += rng.uniform(-amount, amount, last - first - 1)
    g[first + 1 + offset:last + offset, -1, 0] = g[first + 1:last, 0, 0]
    return g


@settings(max_examples=12, deadline=None)
@given(offset=st.integers(-4, 4), seed=st.integers(0, 10_000), solver=st.sampled_from(["direct", "multigrid"]))
def test_a_sheared_strip_comes_back_through_its_periodic_lines(offset, seed, solver):
    exact = sheared_strip(25, 13, offset)
    first, last = pair_range(25, offset)
    out = elliptic(wobbled(exact, offset, 0.015, seed), wall_control=False, interior_control="none",
                   translated_pairs=[(first, last, offset)], translation=(0.0, HEIGHT), linear_solver=solver,
                   tolerance=1e-11)
    assert out.converged
    np.testing.assert_allclose(out.grid.points, exact, rtol=0, atol=1e-9)
    p = out.grid.points
    np.testing.assert_array_equal(p[first + offset:last + offset + 1, -1], p[first:last + 1, 0] + [0.0, HEIGHT])


@pytest.mark.parametrize("passes", [(5, 0), 5])
def test_an_exact_strip_stays_under_smoothed_control_through_its_pairs(passes):
    """Spacing periodic along i (P != 0, constant across): the initial control makes it exact, and
    smoothing across the passage must not change it, the copies on j = nj - 1 included."""
    ni, nj, offset = 33, 13, 4
    i, j = np.meshgrid(np.arange(ni), np.arange(nj), indexing="ij")
    dx = LENGTH / (ni - 1)
    x = dx * (i + 0.25 * np.sin(2 * np.pi * i / offset)) - j / (nj - 1) * offset * dx
    exact = np.stack([x, HEIGHT * j / (nj - 1)], axis=-1)
    out = elliptic(exact, wall_control=False, smoothing_passes=passes, translated_pairs=[(0, ni - 1 - offset, offset)],
                   translation=(0.0, HEIGHT), tolerance=1e-11)
    assert out.converged
    np.testing.assert_allclose(out.grid.points, exact, rtol=0, atol=1e-10)


def test_held_periodic_lines_keep_the_points_they_were_given():
    exact = sheared_strip(25, 13, 3)
    out = elliptic(wobbled(exact, 3, 0.015, 1), wall_control=False, interior_control="none", tolerance=1e-11)
    assert out.converged and np.abs(out.grid.points - exact).max() > 1e-3


def channel(ni=41, nj=25):
    """Between two bumped walls, lines clustered toward both."""
    x = np.linspace(0, 3, ni)[:, None]
    s = np.linspace(0, 1, nj)[None, :]
    bottom, top = 0.15 * np.exp(-8 * (x - 1.2) ** 2), 1 - 0.1 * np.exp(-8 * (x - 1.8) ** 2)
    t = 0.5 * (1 + np.tanh(3 * (2 * s - 1)) / np.tanh(3.0))
    return np.stack([np.broadcast_to(x, (ni, nj)), bottom + (top - bottom) * t], axis=-1)


def first_line(points, wall):
    """Lean (along the wall) and height (off it) of each inner wall point's first line."""
    w, f = (points[:, 0], points[:, 1]) if wall == "bottom" else (points[:, -1], points[:, -2])
    t = w[2:] - w[:-2]
    d = (f - w)[1:-1]
    tl = np.linalg.norm(t, axis=1)
    return np.einsum("ij,ij->i", t, d) / tl, np.abs(t[:, 0] * d[:, 1] - t[:, 1] * d[:, 0]) / tl


def test_both_walls_of_a_channel_get_orthogonal_lines_and_the_first_cell():
    g = channel()
    out = elliptic(g, first_cell=4e-3, wall_range=(0, 40), wall_range_top=(0, 40), sliding=("i_min", "i_max"))
    assert out.converged and out.wall_angle_max_deg < 0.05
    for wall in ("bottom", "top"):
        lean, height = first_line(out.grid.points, wall)
        assert np.abs(lean).max() < 1e-5
        np.testing.assert_allclose(height, 4e-3, rtol=1e-3)
    lean, height = first_line(g, "top")
    assert np.degrees(np.arctan2(np.abs(lean), height)).max() > 5  # the top wall was not orthogonal before


@pytest.mark.parametrize("kwargs, message", [
    (dict(translated_pairs=[(0, 21, 3)], translation=(0.1, HEIGHT)), "is not point"),
    (dict(translated_pairs=[(0, 10, 3), (10, 21, 3)], translation=(0.0, HEIGHT)), "in another pair"),
    (dict(translated_pairs=[(0, 23, 3)], translation=(0.0, HEIGHT)), "run past the ends"),
    (dict(translated_pairs=[(0, 21)], translation=(0.0, HEIGHT)), "triples"),
    (dict(translated_pairs=[(-1, 21, 3)], translation=(0.0, HEIGHT)), "triples"),
    (dict(translated_pairs=[(0, 21, 3)], translation=(np.nan, HEIGHT)), "translation must be two finite"),
    (dict(translated_pairs=[(0, 21, 3)], translation=(0.0, HEIGHT), wall_control=True), "need wall_range"),
    (dict(translated_pairs=[(0, 21, 3)], translation=(0.0, HEIGHT), wake_points=3), "without a wake"),
    (dict(wall_range=(0, 10), wall_range_top=(4, 5), wall_control=True), r"wall_range_top: need i0 \+ 2 <= i1"),
    (dict(wall_range_top=(0, 24)), "wall control, which is off"),
    (dict(wall_range_top=(0, 1.5), wall_control=True, wall_range=(0, 24)), "two non-negative integers"),
    (dict(translated_pairs=[(0, 21, 3)], translation=(0.0, HEIGHT), wall_control=True, wall_range=(0, 24)),
     "wall_range \\(0, 24\\) overlaps a translated pair at point 1"),
    (dict(translated_pairs=[(0, 10, 3)], translation=(0.0, HEIGHT), wall_control=True, wall_range=(12, 24),
          wall_range_top=(0, 24)), "wall_range_top \\(0, 24\\) overlaps a translated pair at point 4"),
    (dict(translation=(0.0, HEIGHT)), "give the pairs too"),
    (dict(translated_pairs=None), "list of \\(first, last, offset\\) triples"),
    (dict(translated_pairs=[(0, 21, "3")]), "triples"),
    (dict(translated_pairs=[(0, 2 ** 63, 3)]), "triples"),
])
def test_bad_pairs_and_top_walls_are_input_errors(kwargs, message):
    options = dict(wall_control=False, interior_control="none")
    options.update(kwargs)
    with pytest.raises(meshloom.InputError, match=message):
        elliptic(sheared_strip(25, 13, 3), **options)
