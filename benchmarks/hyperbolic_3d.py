"""3-D hyperbolic marching benchmark: time and grid points per second for a sphere latitude band
(periodic in i, free edges in j), the whole sphere through its poles (both j edges poles) and a
tapered, swept NACA 0012 wing (periodic around the sections, symmetry plane at the root), with
the quality figures that matter for marching (folds, wall orthogonality, first-cell height).
Best of 3 runs of the Python call (conversion included).

The issue names no 3-D anchor. Side by side in the same run we time the 2-D hyperbolic marcher on
the issue's NACA 0012 350 x 100 C-grid case (meshloom's own 2-D solver, the same scheme one index
direction down), and quote the anchor generator's 2-D figure (350 x 100 points in 0.8-1.3 s, about
35,000 points/s); it is not installable here, so it is quoted, not re-measured. The machine is
shared with other builds, so times are noisy."""
from __future__ import annotations

import numpy as np

from meshloom.airfoil.airfoil_grid import airfoil_grid
from meshloom.airfoil.section import naca
from meshloom.examples import hyperbolic as hx
from meshloom.structured import hyperbolic_3d, layer_distances

from timing import best_of


def _quality(p: np.ndarray, first: float) -> tuple[int, float, float]:
    """Folded hexahedra (centre Jacobian <= 0), max wall-angle deviation [deg] over interior surface
    points, worst relative first-cell height error."""
    c = lambda a, b, k: p[a:p.shape[0] - 1 + a, b:p.shape[1] - 1 + b, k:p.shape[2] - 1 + k]  # noqa: E731
    dx = sum(c(1, b, k) - c(0, b, k) for b in (0, 1) for k in (0, 1))
    dy = sum(c(a, 1, k) - c(a, 0, k) for a in (0, 1) for k in (0, 1))
    dz = sum(c(a, b, 1) - c(a, b, 0) for a in (0, 1) for b in (0, 1))
    folded = int((np.einsum("...i,...i->...", np.cross(dx, dy), dz) <= 0).sum())
    s = p[:, :, 0]
    n = np.cross(s[2:, 1:-1] - s[:-2, 1:-1], s[1:-1, 2:] - s[1:-1, :-2])
    step = p[1:-1, 1:-1, 1] - s[1:-1, 1:-1]
    cos = np.einsum("...i,...i->...", n, step) / np.linalg.norm(n, axis=-1) / np.linalg.norm(step, axis=-1)
    angle = float(np.degrees(np.arccos(np.clip(cos, -1, 1))).max())
    height = float(np.abs(np.linalg.norm(step, axis=-1) / first - 1).max())
    return folded, angle, height


def run() -> list[str]:
    cases = [
        ("sphere band 128 x 65, 65 layers", lambda: hyperbolic_3d(
            hx.sphere_band_surface(128, 65), layer_distances(65, 1e-3, 2.0), periodic=(True, False))),
        ("whole sphere 128 x 65 (two poles), 65 layers", lambda: hx.sphere(128, 65, 65, 1e-3, 2.0)),
        ("wing 240 x 41, 61 layers", lambda: hx.wing(n=240, nj=41, nk=61, first_cell=1e-4, distance=2.0)),
    ]
    lines = ["| case | points | seconds | points/s | folded cells | max wall angle [deg] | first-cell error |",
             "|---|---:|---:|---:|---:|---:|---:|"]
    for label, fn in cases:
        t, g = best_of(fn)
        p = g.points
        first = np.linalg.norm(p[1, 1, 1] - p[1, 1, 0])
        folded, angle, height = _quality(p, first)
        npts = int(np.prod(p.shape[:-1]))
        lines.append(f"| {label} | {npts:,} | {t:.3f} | {npts / t:,.0f} | {folded} | {angle:.1e} | {height:.1e} |")
    foil = naca("0012")
    t2, _ = best_of(lambda: airfoil_grid(foil, "C", ni=350, nj=100, first_cell=1.04e-5, farfield=15.0,
                                         method="hyperbolic"))
    lines += ["", "| 2-D side by side: NACA 0012 C-grid 350 x 100 | seconds | points/s |", "|---|---:|---:|",
              f"| meshloom 2-D hyperbolic (measured in this run) | {t2:.4f} | {350 * 100 / t2:,.0f} |",
              "| anchor generator, hyperbolic (quoted from the issue) | 0.8-1.3 | ~35,000 |"]
    return lines


if __name__ == "__main__":
    print("\n".join(run()))
