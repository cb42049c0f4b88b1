"""Elliptic cascade passages: eleven H-type passages (NACA 0012, 6412, 23012 and a blunt 6412; staggers
-10..60 deg, pitch 0.5-1 chords, 81 x 25 to 321 x 97 points, shifted or axial periodic matching, a
linear-TFI start) built algebraically (the anchor, measured side by side in the same run: the issue
names no outside generator for cascades) and with ``method="elliptic"`` (the passage block solved
with wall control on both blades, P smoothed, Q and the periodic lines kept; cascade_elliptic.py).
Each grid is timed as the whole call (best of 3); quality figures from the report: wall
orthogonality over each blade but its two edge points, first-cell range, largest normal growth and
skew over every block (the worst cells are the blade-edge corners of the H topology)."""
from __future__ import annotations

from meshloom.airfoil import naca
from meshloom.cascade.cascade_grid import cascade_grid

from timing import best_of

CASES = [
    ("NACA 6412, 45 -> 15 deg, pitch 0.8, 161 x 49", dict(blade="6412", pitch=0.8, inlet_angle=45, outlet_angle=15)),
    ("NACA 6412, stagger 30, pitch 1", dict(blade="6412", pitch=1.0, stagger=30)),
    ("NACA 0012, stagger 0, pitch 0.8", dict(blade="0012", pitch=0.8, stagger=0)),
    ("NACA 23012, stagger 45, pitch 0.7", dict(blade="23012", pitch=0.7, stagger=45)),
    ("blunt NACA 6412, stagger 30, pitch 1", dict(blade="blunt-6412", pitch=1.0, stagger=30)),
    ("NACA 6412, 40 -> -10 deg, pitch 1", dict(blade="6412", pitch=1.0, inlet_angle=40, outlet_angle=-10)),
    ("NACA 6412, stagger 30, 321 x 97, first cell 2e-4", dict(blade="6412", pitch=1.0, stagger=30, ni=321, nj=97,
                                                               first_cell=2e-4)),
    ("NACA 6412, stagger 30, axial matching", dict(blade="6412", pitch=1.0, stagger=30, periodic_shift="none")),
    ("NACA 6412, stagger 30, linear TFI start", dict(blade="6412", pitch=1.0, stagger=30, orthogonal=False)),
    ("NACA 0012, stagger 60, pitch 0.5, first cell 5e-4", dict(blade="0012", pitch=0.5, stagger=60,
                                                                first_cell=5e-4)),
    ("NACA 6412, stagger 30, 81 x 25", dict(blade="6412", pitch=1.0, stagger=30, ni=81, nj=25)),
]


def run() -> list[str]:
    lines = ["| passage (161 x 49, first cell 1e-3 unless named) | method | seconds | time / algebraic | iterations | "
             "folded | wall orthogonality [deg] | first cell [chords] | max normal growth | max skew [deg] |",
             "|---|---|---:|---:|---:|---:|---:|---|---:|---:|"]
    for label, kwargs in CASES:
        kwargs = dict(kwargs)
        if kwargs["blade"] == "blunt-6412":
            kwargs["blade"] = naca("6412", n=1001, sharp_te=False)
        anchor = None
        for method in ("algebraic", "elliptic"):
            t, g = best_of(lambda: cascade_grid(topology="H", method=method, **kwargs))
            anchor = t if anchor is None else anchor
            r = g.report()
            its = r["elliptic_iterations"] if r["elliptic_iterations"] is not None else "-"
            lines.append(f"| {label} | {method} | {t:.3f} | {t / anchor:.2f} | {its} | {r['folded_cells']} | "
                         f"{r['wall_orthogonality_max_deviation_deg']:.3f} | "
                         f"{r['first_cell_min']:.4e} - {r['first_cell_max']:.4e} | {r['max_normal_growth']:.2f} | "
                         f"{r['max_skew_deg']:.1f} |")
    return lines


if __name__ == "__main__":
    print("\n".join(run()))
