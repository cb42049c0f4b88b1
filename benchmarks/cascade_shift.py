"""Index-shifted periodic matching benchmark: skew and time of cascade passage grids with the
default periodic_shift="auto" against the axial matching periodic_shift="none" (point i <-> point
i, the anchor the issue names: the axial grid, measured side by side in the same run), for the H, O
and C topologies (161 x 49 points, first cell 1e-3 chords) on NACA 6412 / 0012 rows: a compressor
row (pitch 0.8, inlet 45 -> outlet 15 deg), staggers 30, 45, -40 and 60 deg (extensions along the
stagger) and two turbine-like rows (20 -> -60 deg; 0 -> -65 deg at stagger -35). Figures: the
largest cell skew (largest corner-angle deviation from 90 deg) in the inflow and the outflow
extension of the passage block, over the passage block and over the whole grid, the median skew,
folded cells and the periodic mismatch. Each grid is timed (best of 3, the whole call; auto builds
up to three candidate passage blocks); times on a shared machine are noisy, read the ratio. A
case whose grid folds (MeshingError: any cell with a non-positive corner Jacobian, in any block)
is listed as such. The C-type rows are repeated with a C block 0.05 chords thick (default 0.1):
at steep outlet angles the thicker block's cells at its ends on the outlet plane are darts."""
from __future__ import annotations

import numpy as np

from meshloom import MeshingError
from meshloom.cascade.cascade_grid import cascade_grid
from meshloom.structured.quality import grid_quality

from timing import best_of

CASES = [("6412", 0.8, dict(inlet_angle=45, outlet_angle=15), "6412 p0.8 45->15"),
         ("6412", 1.0, dict(stagger=30), "6412 p1 stagger 30"),
         ("0012", 1.0, dict(stagger=45), "0012 p1 stagger 45"),
         ("0012", 0.9, dict(stagger=-40), "0012 p0.9 stagger -40"),
         ("6412", 1.0, dict(stagger=60), "6412 p1 stagger 60"),
         ("6412", 0.8, dict(inlet_angle=20, outlet_angle=-60), "6412 p0.8 20->-60"),
         ("6412", 0.9, dict(inlet_angle=0, outlet_angle=-65, stagger=-35), "6412 p0.9 0->-65 st -35")]


def _row(code, pitch, angles, topology, shift, thickness=0.1):
    t, g = best_of(lambda: cascade_grid(code, pitch, topology=topology, periodic_shift=shift, ni=161, nj=49,
                                        first_cell=1e-3, o_thickness=thickness, **angles))
    r = g.report()
    passage = g.multiblock.blocks[0 if topology == "H" else 1]
    r["passage_skew"] = float(np.nanmax(grid_quality(passage).fields["max_angle_deviation_deg"]))
    return t, r


def run() -> list[str]:
    lines = ["| case | topology | matching | shift (up, down) | seconds | time / none | folded | "
             "max skew inflow [deg] | max skew outflow [deg] | max skew passage block [deg] | max skew grid [deg] | "
             "median skew [deg] | periodic mismatch |",
             "|---|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for topology, thickness in (("H", 0.1), ("O", 0.1), ("C", 0.1), ("C", 0.05)):
        for code, pitch, angles, label in CASES:
            anchor = None
            if thickness != 0.1:
                label += f", C block {thickness:g}"
            for shift in ("none", "auto"):
                try:
                    t, r = _row(code, pitch, angles, topology, shift, thickness)
                except MeshingError:
                    lines.append(f"| {label} | {topology} | {shift} | - | - | - | folds (MeshingError) | "
                                 "- | - | - | - | - | - |")
                    continue
                if shift == "none":
                    anchor = t
                m1, m2 = r["periodic_shift"]
                ratio = f"{t / anchor:.2f}" if anchor else "-"
                lines.append(f"| {label} | {topology} | {shift} | {m1}, {m2} | {t:.3f} | {ratio} | "
                             f"{r['folded_cells']} | {r['max_skew_deg_inflow']:.1f} | "
                             f"{r['max_skew_deg_outflow']:.1f} | {r['passage_skew']:.1f} | "
                             f"{r['max_skew_deg']:.1f} | {r['median_skew_deg']:.1f} | "
                             f"{r['periodic_max_mismatch']:.1e} |")
    return lines


if __name__ == "__main__":
    print("\n".join(run()))
