"""Airfoil and cascade topologies benchmark: NACA 0012, 350 x 100 points per block, first cell
1.04e-5 chord, farfield 15 chords (the case of issue 3) for every airfoil topology and method
(C, O, H; hyperbolic, elliptic, layers; the blunt-trailing-edge C-grid with its base block), and
a NACA 6412 cascade (pitch 0.8, inlet 45 deg, outlet 15 deg, 161 x 49, first cell 1e-3) for the
H, O and C passage topologies. Each grid is timed (best of 3, whole call incl. the surface
redistribution) with its quality figures from the report. The anchor is the figures the issue
quotes for a widely used open-source generator's hyperbolic C-grid on this case (0.8-1.3 s, max
skew 13.3 deg, normal growth 0.131); it is not installable here, so its figures are quoted beside
ours, not re-measured. Times on a shared machine are noisy."""
from __future__ import annotations

from meshloom.airfoil import naca
from meshloom.airfoil.airfoil_grid import airfoil_grid
from meshloom.cascade.cascade_grid import cascade_grid

from timing import best_of


def run() -> list[str]:
    sharp, blunt = naca("0012"), naca("0012", sharp_te=False)
    cases = [("C", "hyperbolic", sharp), ("C", "elliptic", sharp), ("C", "layers", sharp),
             ("O", "hyperbolic", sharp), ("O", "elliptic", sharp), ("O", "layers", sharp), ("H", "hyperbolic", sharp),
             ("H", "elliptic", sharp), ("C", "hyperbolic", blunt), ("C", "layers", blunt)]
    lines = ["| NACA 0012, 350 x 100, first cell 1.04e-5, farfield 15 | blocks | seconds | folded | max skew [deg] | "
             "max skew off the edges [deg] | max normal growth | wall orthogonality [deg] | first cell [chords] |",
             "|---|---|---:|---:|---:|---:|---:|---:|---|"]
    lines.append("| anchor (quoted): hyperbolic C | 1 | 0.8-1.3 | - | 13.3 | - | 0.131 | - | - |")
    for topology, method, foil in cases:
        t, g = best_of(lambda: airfoil_grid(foil, topology, ni=350, nj=100, first_cell=1.04e-5, farfield=15.0,
                                            method=method))
        r = g.report()
        kind = {"hyperbolic": "TFI", "elliptic": "TFI + elliptic wall control"}[method] if topology == "H" else method
        label = f"{topology} {kind}{', blunt TE' if foil is blunt else ''}"
        lines.append(f"| {label} | {' + '.join('x'.join(map(str, b)) for b in r['blocks'])} | {t:.3f} | "
                     f"{r['folded_cells']} | {r['max_skew_deg']:.1f} | {r['max_skew_deg_excluding_trailing_edge']:.1f} | "
                     f"{r['max_normal_growth']:.3f} | {r['wall_orthogonality_max_deviation_deg']:.2f} | "
                     f"{r['first_cell_min']:.3e} - {r['first_cell_max']:.3e} |")
    lines += ["", "| NACA 6412 cascade, pitch 0.8, 45 -> 15 deg, 161 x 49 | blocks | seconds | folded | max skew [deg] | "
              "median skew [deg] | wall orthogonality [deg] | first cell [chords] | periodic mismatch |",
              "|---|---|---:|---:|---:|---:|---:|---|---:|"]
    for topology in ("H", "O", "C"):
        t, g = best_of(lambda: cascade_grid("6412", 0.8, inlet_angle=45, outlet_angle=15, topology=topology, ni=161,
                                            nj=49, first_cell=1e-3))
        r = g.report()
        lines.append(f"| {topology} | {' + '.join('x'.join(map(str, b)) for b in r['points'])} | {t:.3f} | "
                     f"{r['folded_cells']} | {r['max_skew_deg']:.1f} | {r['median_skew_deg']:.1f} | "
                     f"{r['wall_orthogonality_max_deviation_deg']:.2f} | {r['first_cell_min']:.3e} - "
                     f"{r['first_cell_max']:.3e} | {r['periodic_max_mismatch']:.1e} |")
    return lines


if __name__ == "__main__":
    print("\n".join(run()))
