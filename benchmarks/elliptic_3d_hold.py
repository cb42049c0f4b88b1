"""3-D elliptic held walls: ``elliptic_3d(..., walls={face}, wall_control="hold", hold_layers=h)`` on
the cases of ``meshloom.examples.elliptic_3d_walls`` (a twisted spherical-shell patch, a
sheared annulus with a periodic cut, a bumped plate's ``hyperbolic_3d`` grid leaned off its wall) and
two ``hyperbolic_3d`` grids of ``meshloom.examples.hyperbolic`` (the sphere's latitude band
and the swept, tapered wing), held one layer deep (the shell and the bump also three). Per case: the
held first cells' largest angle off the wall's discrete normal (``first_cells``, the initial grid's,
since held), whether the held layers are bit-identical to the initial grid's, outer / BiCGSTAB
iterations to a relative residual of 1e-8, folded cells (a corner Jacobian of the wrong sign), and
the kinks of the solved points (off the boundary faces and beyond the held layers) before and after:
the largest and the mean turn of a grid line at a point (``line_turns``, degrees, all three index
directions).

The anchor measured side by side is the same solve without walls (interior control from the
initial grid, same tolerance). The ratio is not only what holding costs: the held layers shrink
the box of unknowns, and below 3,000 unknowns (the shell held three layers deep: 2,700) the box
is solved by one sparse LU rather than multigrid, so the linear iterations drop and the time per
iteration changes.
Times are the best of three runs on a shared 2-core machine, so noisy.

The second table mixes wall modes in one solve (``wall_control={face: mode}``) on the sheared annulus
with z clustered to its kmin plane at 0.03 (``sheared_annulus(nk=17, first_z=0.03)``, walls kmin and
kmax, both leaning ~53 degrees off their normals) and on the default annulus (walls jmin and jmax): each
wall held one layer deep or controlled at the first cell given (0: its initial heights), beside all
held and all controlled on the same grid. Per row: the largest angle off each wall's discrete normal
(``first_cells``), the controlled wall's first-cell error, whether the held layers are bit-identical,
the line turns at the points every row of that grid moves (off the boundary and one layer off each
wall), the largest equiangle skewness (``grid_quality``) and the time against the solve without walls.
"""
from __future__ import annotations

import numpy as np

from meshloom import MeshingError
from meshloom.examples import hyperbolic as hx
from meshloom.examples.elliptic_3d_walls import CASES, first_cells, line_turns, sheared_annulus, solved_points
from meshloom.structured import elliptic_3d, grid_quality

from timing import best_of

_AXIS = {"imin": 0, "jmin": 1, "kmin": 2}


def _row(name, p0, face, periodic, layers) -> str:
    axis = _AXIS[face]
    t_hold, r = best_of(lambda: elliptic_3d(p0, periodic=periodic, walls={face}, wall_control="hold",
                                            hold_layers=layers, max_iterations=400), 3)
    t_plain, _ = best_of(lambda: elliptic_3d(p0, periodic=periodic, max_iterations=400), 3)
    p = r.grid.points
    kept = np.array_equal(np.take(p, range(layers + 1), axis=axis), np.take(p0, range(layers + 1), axis=axis))
    solved = solved_points(p0.shape, face, layers, periodic)
    before, after = line_turns(p0, periodic)[solved], line_turns(p, periodic)[solved]
    points = int(np.prod(p0.shape[:3]))
    return (f"| {name} ({face}) | {points:,} | {layers} | {first_cells(p0, face, periodic)['angle_deg'].max():.1f} | "
            f"{'yes' if kept else 'no'} | {r.iterations} / {r.linear_iterations} | {r.residual:.1e} | "
            f"{grid_quality(r.grid).summary['nonpositive_corner_jacobians']} | "
            f"{before.max():.2f} -> {after.max():.2f} | {before.mean():.3f} -> {after.mean():.3f} | "
            f"{t_hold:.2f} | {t_plain:.2f} | {t_hold / t_plain:.2f} |")


def _layered_annulus():
    return sheared_annulus(nk=17, first_z=0.03)


_HOLD, _CONTROL = "hold", "hilgenstock-white"
# (grid name, grid builder, walls' modes, first cell)
_MIXED = (
    ("layered annulus", _layered_annulus, {"kmin": _HOLD, "kmax": _HOLD}, 0.0),
    ("layered annulus", _layered_annulus, {"kmin": _CONTROL, "kmax": _CONTROL}, 0.0),
    ("layered annulus", _layered_annulus, {"kmin": _HOLD, "kmax": _CONTROL}, 0.0),
    ("layered annulus", _layered_annulus, {"kmin": _HOLD, "kmax": _CONTROL}, 0.071),
    ("layered annulus", _layered_annulus, {"kmin": _CONTROL, "kmax": _HOLD}, 0.025),
    ("annulus", sheared_annulus, {"jmin": _HOLD, "jmax": _HOLD}, 0.0),
    ("annulus", sheared_annulus, {"jmin": _CONTROL, "jmax": _CONTROL}, 0.03),
    ("annulus", sheared_annulus, {"jmin": _HOLD, "jmax": _CONTROL}, 0.1),
    ("annulus", sheared_annulus, {"jmin": _CONTROL, "jmax": _HOLD}, 0.03),
)


def _mixed_row(name, p0, modes, first_cell) -> str:
    periodic = (True, False, False)

    def solve():
        return elliptic_3d(p0, periodic=periodic, walls=set(modes), wall_control=modes, first_cell=first_cell,
                           max_iterations=400)

    label = ", ".join(f"{face} {'held' if mode == _HOLD else 'controlled'}" for face, mode in modes.items())
    try:
        t, r = best_of(solve, 3)
    except MeshingError as e:
        return f"| {name} | {label} | {first_cell:g} | folds: {str(e).split(':')[0]} |" + " |" * 8
    t_plain, _ = best_of(lambda: elliptic_3d(p0, periodic=periodic, max_iterations=400), 3)
    p = r.grid.points
    angles = " / ".join(f"{first_cells(p, face, periodic)['angle_deg'].max():.2f}" for face in modes)
    kept = all(np.array_equal(np.take(p, [1, -2][face.endswith("max")], axis=_AXIS[face[:1] + "min"]),
                              np.take(p0, [1, -2][face.endswith("max")], axis=_AXIS[face[:1] + "min"]))
               for face, mode in modes.items() if mode == _HOLD)
    held = any(mode == _HOLD for mode in modes.values())
    moved = np.logical_and.reduce([solved_points(p0.shape, face, 1, periodic) for face in modes])
    before, after = line_turns(p0, periodic)[moved], line_turns(p, periodic)[moved]
    quality = grid_quality(r.grid).summary
    error = f"{100 * r.first_cell_max_error:.3f}" if any(m != _HOLD for m in modes.values()) else "-"
    return (f"| {name} | {label} | {first_cell:g} | {r.iterations} / {r.linear_iterations} | "
            f"{quality['nonpositive_corner_jacobians']} | {angles} | {error} | "
            f"{('yes' if kept else 'no') if held else '-'} | {before.max():.2f} -> {after.max():.2f} | "
            f"{before.mean():.2f} -> {after.mean():.2f} | {quality['fields']['skewness']['max']:.3f} | "
            f"{t:.2f} / {t_plain:.2f} |")


def run() -> list[str]:
    lines = ["| case (held wall) | points | layers | held wall angle [deg] | held layers bit-identical | "
             "outer / BiCGSTAB iterations | residual | folded cells | max line turn [deg] before -> after | "
             "mean line turn [deg] before -> after | hold [s] | anchor: no walls [s] | ratio |",
             "|---|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for name, (build, face, periodic, _) in CASES.items():
        for layers in (1, 3) if name != "sheared-annulus" else (1,):
            lines.append(_row(name, build(), face, periodic, layers))
    lines.append(_row("sphere-band", hx.sphere_band().points, "kmin", (True, False, False), 1))
    lines.append(_row("wing", hx.wing().points, "kmin", (True, False, False), 1))
    lines += ["", "| grid | walls | first cell | outer / BiCGSTAB iterations | folded cells | wall angles [deg] | "
              "controlled first-cell error [%] | held layer bit-identical | max line turn [deg] | "
              "mean line turn [deg] | max skewness | time / no walls [s] |",
              "|---|---|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|"]
    lines += [_mixed_row(name, build(), modes, first_cell) for name, build, modes, first_cell in _MIXED]
    return lines


if __name__ == "__main__":
    print("\n".join(run()))
