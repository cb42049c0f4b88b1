"""Blunt-trailing-edge cascade benchmark: a NACA 6412 row (pitch 0.8 chords, inlet 45 deg, outlet
15 deg, 161 x 49 points, first cell 1e-3 chords) with the standard blunt trailing edge (base 0.0025
chords) and the same section closed (sharp), for the H, O and C passage topologies. The anchor is
the sharp-TE grid of the same topology, measured side by side in the same run: the issue names no
outside generator for cascades, and the question here is what the base costs (time, skew, wall
figures) against the grid we already had. Each grid is timed (best of 3, whole call including the
surface redistribution), with its quality figures from the report. Times on a shared machine are
noisy; the ratio is the figure to read."""
from __future__ import annotations

from meshloom.airfoil import naca
from meshloom.cascade.cascade_grid import cascade_grid

from timing import best_of


def run() -> list[str]:
    sections = {"sharp (anchor)": naca("6412", n=1001), "blunt": naca("6412", n=1001, sharp_te=False)}
    lines = ["| NACA 6412 cascade, pitch 0.8, 45 -> 15 deg, 161 x 49 | TE | blocks | seconds | time / sharp | "
             "folded | max skew [deg] | median skew [deg] | wall orthogonality [deg] | first cell [chords] | "
             "periodic mismatch |",
             "|---|---|---|---:|---:|---:|---:|---:|---:|---|---:|"]
    for topology in ("H", "O", "C"):
        anchor = None
        for label, foil in sections.items():
            t, g = best_of(lambda: cascade_grid(foil, 0.8, inlet_angle=45, outlet_angle=15, topology=topology,
                                                ni=161, nj=49, first_cell=1e-3))
            anchor = t if anchor is None else anchor
            r = g.report()
            lines.append(f"| {topology} | {label} | {' + '.join('x'.join(map(str, b)) for b in r['points'])} | "
                         f"{t:.3f} | {t / anchor:.2f} | {r['folded_cells']} | {r['max_skew_deg']:.1f} | "
                         f"{r['median_skew_deg']:.1f} | {r['wall_orthogonality_max_deviation_deg']:.2f} | "
                         f"{r['first_cell_min']:.3e} - {r['first_cell_max']:.3e} | "
                         f"{r['periodic_max_mismatch']:.1e} |")
    return lines


if __name__ == "__main__":
    print("\n".join(run()))
