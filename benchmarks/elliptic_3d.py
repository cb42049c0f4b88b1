"""3-D elliptic benchmark: the cost of ``elliptic_3d`` (Winslow + P, Q, R control, multigrid-
preconditioned BiCGSTAB inside Picard/Anderson) to a relative residual of 1e-8 as the grid
doubles in each direction (17^3, 33^3, 65^3 points: 8x the points per step), with the log-log slope
of time against points. Two cases: the clustered, skewed cube of lecture 3.4 with control from the
TFI grid, and a box with uniform boundary points whose interior is perturbed, plain Winslow.
The anchor, measured side by side in the same run, is what a direct solver costs: one sparse LU
(scipy's SuperLU, COLAMD ordering) of the same frozen system of the cube case, i.e. a single
Picard step of a solver built like the 2-D one (which factorizes); it is run up to 33^3 only, its
fill growing too fast beyond. Times are the best of a few runs on a shared 2-core machine, so noisy.
"""
from __future__ import annotations

import time

import numpy as np

from meshloom.examples.elliptic import elliptic_cube
from meshloom.structured import elliptic_3d

from timing import best_of

SIZES = (17, 33, 65)


def _perturbed_box(n):
    u = np.linspace(0, 1, n)
    U, V, W = np.meshgrid(u, u, u, indexing="ij")
    bump = 0.08 * np.sin(np.pi * U) * np.sin(np.pi * V) * np.sin(np.pi * W)
    return np.stack([U + bump * np.sin(3 * V), V + bump * np.cos(2 * W), W + bump * np.sin(2 * U)], axis=-1)


def _laplacian_lu_seconds(n):
    """One SuperLU factorization + solve of a 7-point operator on (n - 2)^3 unknowns (a lower
    bound for the 19-point frozen Winslow system, which fills in more)."""
    import scipy.sparse as sp
    import scipy.sparse.linalg as spla

    m = n - 2
    d = sp.diags([np.ones(m - 1), -2 * np.ones(m), np.ones(m - 1)], [-1, 0, 1])
    eye = sp.identity(m)
    A = (sp.kron(sp.kron(d, eye), eye) + sp.kron(sp.kron(eye, d), eye) + sp.kron(sp.kron(eye, eye), d)).tocsc()
    b = np.ones(A.shape[0])
    start = time.perf_counter()
    spla.splu(A, permc_spec="COLAMD").solve(b)
    return time.perf_counter() - start


def run() -> list[str]:
    rows, cube_times, box_times = [], [], []
    for n in SIZES:
        repeats = 3 if n < 65 else 1
        initial = elliptic_cube(n, smooth=False)
        t_cube, r_cube = best_of(lambda: elliptic_3d(initial), repeats)
        box = _perturbed_box(n)
        t_box, r_box = best_of(lambda: elliptic_3d(box, control="none"), repeats)
        t_lu = _laplacian_lu_seconds(n) if n <= 33 else float("nan")
        cube_times.append(t_cube)
        box_times.append(t_box)
        rows.append(f"| {n}^3 | {n ** 3:,} | {t_cube:.2f} | {r_cube.iterations} / {r_cube.linear_iterations} | "
                    f"{r_cube.residual:.1e} | {t_box:.2f} | {r_box.iterations} / {r_box.linear_iterations} | "
                    + (f"{t_lu:.2f} |" if np.isfinite(t_lu) else "not run |"))
    points = np.array([n ** 3 for n in SIZES], float)
    slope_cube = np.polyfit(np.log(points), np.log(cube_times), 1)[0]
    slope_box = np.polyfit(np.log(points), np.log(box_times), 1)[0]
    lines = ["| grid | points | cube (control from TFI) [s] | outer / BiCGSTAB iterations | residual | "
             "perturbed box (plain Winslow) [s] | outer / BiCGSTAB iterations | anchor: one SuperLU solve [s] |",
             "|---|---:|---:|---:|---:|---:|---:|---:|"]
    lines += rows
    lines += ["", f"Log-log slope of time against points: cube {slope_cube:.2f}, box {slope_box:.2f} "
              "(1.0 = linear; a 3-D sparse direct solve grows like N^2)."]
    return lines


if __name__ == "__main__":
    print("\n".join(run()))
