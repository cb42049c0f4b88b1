"""``make demo`` / ``meshloom demo``: every structured example of lectures 3.1-3.2 plus a
multi-block job, the airfoil and cascade grids, and the vessel phantoms taken from image to
surface, written with quality or topology reports and pictures into one folder."""
from __future__ import annotations

import time
from importlib import resources
from pathlib import Path

import numpy as np

from . import io
from .structured import MultiBlockGrid, examples, find_connections
from .structured.jobs import load_job, run_job
from .structured.plot import plot_grids
from .structured.quality import grid_quality


def _cases():
    yield "two-ellipses", [examples.two_ellipses()], "TFI of the region inside both ellipses (exercise 1)"
    yield "triangle", [examples.triangle()], "TFI with one degenerate side (exercise 2)"
    yield "annulus", [examples.annulus(129, 41, first_spacing=2e-3)], \
        "O-grid, Hermite TFI: orthogonal at the inner wall, first cell 2e-3"
    yield "pseudo-rectangular", [examples.pseudo_rectangular()], "algebraic map of lecture 3.1, Fig. 3.1.1"
    yield "curved-box", [examples.curved_box(41, 33, 25)], "3-D TFI from six curved faces"
    from .structured import elliptic_examples as ee

    # Lecture 3.4's exercise domains, smoothed by the elliptic solvers (converged to 1e-8).
    from .structured import hyperbolic_examples as hx

    yield "sphere", [hx.sphere()], "3-D hyperbolic marching from a whole sphere, its poles a singular axis"
    yield "sphere-band", [hx.sphere_band()], "3-D hyperbolic marching from a periodic latitude band of a sphere"
    yield "ogive-body", [hx.ogive_body()], "3-D hyperbolic marching: ogive-cylinder body, its sharp nose tip a pole"
    yield "wing", [hx.wing()], "3-D hyperbolic marching: tapered swept NACA 0012, symmetry plane at the root"
    yield "elliptic-cube", [ee.elliptic_cube()], "3-D Winslow with P, Q, R from the clustered TFI grid"
    yield "elliptic-cylinder", [ee.elliptic_cylinder()], "3-D Winslow in a cylinder, one block on the wall"
    yield "elliptic-sphere", [ee.elliptic_sphere()], "3-D Winslow in a sphere, the cube mapped to the ball"
    yield "elliptic-annulus-2d", [ee.elliptic_annulus_2d()], "2-D Winslow, periodic branch cut"
    yield "elliptic-annulus-3d", [ee.elliptic_annulus_3d()], "3-D Winslow, cylindrical annulus, periodic cut"


# Close-ups of the first cells (1.04e-5 chord) of the NACA 0012 C-grids: (xmin, xmax, ymin, ymax).
BOUNDARY_LAYER_ZOOMS = {name: {"le": (-0.004, 0.002, -0.003, 0.003), "te": (0.996, 1.004, -0.003, 0.003)}
                        for name in ("naca0012-C", "naca0012-C-elliptic")}


def _cfd_cases(folder: Path) -> list[tuple]:
    """Airfoil and cascade grids (issue 3): grid files with their cuts and boundaries (CGNS),
    the quality report a CFD user checks, and pictures including a near-wall zoom."""
    import json

    from .structured import layer_examples, naca
    from .structured.airfoil_grids import airfoil_grid
    from .structured.cascade import cascade_grid

    rows = []
    cases = [
        ("naca0012-C", lambda: airfoil_grid(naca("0012"), "C", ni=350, nj=100, first_cell=1.04e-5, farfield=15.0),
         "NACA 0012 C-grid 350 x 100, hyperbolic, first cell 1.04e-5, farfield 15", (-0.05, 1.15, -0.3, 0.3)),
        ("naca0012-C-elliptic", lambda: airfoil_grid(naca("0012"), "C", ni=350, nj=100, first_cell=1.04e-5,
                                                     farfield=15.0, method="elliptic"),
         "NACA 0012 C-grid 350 x 100, elliptic (Winslow with wall control), converged to 1e-8",
         (-0.05, 1.15, -0.3, 0.3)),
        ("naca0012-C-layers", lambda: airfoil_grid(naca("0012"), "C", ni=350, nj=100, first_cell=1.04e-5,
                                                   farfield=15.0, method="layers"),
         "NACA 0012 C-grid 350 x 100, successive layers through the boundary layer", (-0.05, 1.15, -0.3, 0.3)),
        ("naca4415-O", lambda: airfoil_grid(naca("4415", sharp_te=False), "O", ni=257, nj=80, first_cell=1e-5,
                                            farfield=15.0),
         "NACA 4415 blunt trailing edge, O-grid 257 x 80, hyperbolic", (0.9, 1.06, -0.06, 0.06)),
        ("naca0012-blunt-C", lambda: airfoil_grid(naca("0012", sharp_te=False), "C", ni=350, nj=100, first_cell=1e-5,
                                                  farfield=15.0),
         "NACA 0012 blunt trailing edge, C-grid with a base block", (0.97, 1.05, -0.03, 0.03)),
        ("naca0012-O", lambda: airfoil_grid(naca("0012"), "O", ni=350, nj=100, first_cell=1.04e-5, farfield=15.0),
         "NACA 0012 O-grid 350 x 100 around the sharp trailing edge (marched as a convex corner)",
         (0.9, 1.1, -0.08, 0.08)),
        ("naca2412-H", lambda: airfoil_grid(naca("2412"), "H", ni=201, nj=61, first_cell=1e-4, farfield=12.0),
         "NACA 2412 H-grid: upper and lower blocks on two cuts", (-0.05, 1.1, -0.3, 0.3)),
    ]
    for name, build, what, zoom in cases:
        start = time.perf_counter()
        result = build()
        blocks = result.multiblock().blocks
        io.write_plot3d(folder / f"{name}.x", blocks, ascii=False)
        io.write_cgns(folder / f"{name}.cgns", result.multiblock())
        report = result.report()
        (folder / f"{name}-report.json").write_text(json.dumps(report, indent=2, default=float) + "\n")
        plot_grids(blocks, folder / f"{name}.png", title=f"{name}: {what}")
        plot_grids(blocks, folder / f"{name}-wall.png", zoom=zoom, title=f"{name}: near the wall")
        if name in BOUNDARY_LAYER_ZOOMS:  # the first cells themselves: every grid line, a few hundred first cells wide
            for edge, box in BOUNDARY_LAYER_ZOOMS[name].items():
                plot_grids(blocks, folder / f"{name}-{edge}.png", zoom=box, max_lines=1000,
                           title=f"{name}: boundary layer at the {'leading' if edge == 'le' else 'trailing'} edge")
        if name == "naca0012-C":
            io.write_su2(folder / f"{name}.su2", result.multiblock())
        rows.append((name, sum(b.num_points for b in blocks), report["folded_cells"], report["max_skew_deg"],
                     time.perf_counter() - start, what))
    start = time.perf_counter()
    staggered = cascade_grid("6412", 0.8, stagger=30.0, topology="H", ni=161, nj=49, first_cell=1e-3)
    io.write_plot3d(folder / "cascade-6412-stagger30.x", staggered.multiblock.blocks, ascii=False)
    io.write_cgns(folder / "cascade-6412-stagger30.cgns", staggered.multiblock)
    plot_grids(staggered.passages(3), folder / "cascade-6412-stagger30.png",
               title="NACA 6412 cascade given by pitch 0.8 and stagger 30 deg, H-type (3 passages)")
    rows.append(("cascade-6412-stagger30", sum(b.num_points for b in staggered.multiblock.blocks),
                 staggered.report()["folded_cells"], staggered.report()["max_skew_deg"], time.perf_counter() - start,
                 "H-type passage grid from pitch and stagger"))
    for topology, blunt, shift, method, what in (
            ("H", False, "auto", "algebraic",
             "H-type passage grid, periodic lines matched point for point with index offsets"),
            ("H", False, "auto", "elliptic", "the H-type passage solved by the elliptic equations: lines orthogonal "
             "to both blades with the first cell"),
            ("H", False, "none", "algebraic",
             "H-type passage grid, axial matching (point i with point i): skewed extensions"),
            ("O", False, "auto", "algebraic", "O block around the blade inside an H passage block"),
            ("C", False, "auto", "algebraic", "C block around the blade and its wake inside an H passage block"),
            ("C", True, "auto", "algebraic", "blunt blade: C block, base block behind the trailing edge, H block"),
            ("O", True, "auto", "algebraic", "blunt blade: O block closing around the base inside an H block")):
        start = time.perf_counter()
        name = ("cascade-6412" + ("-blunt" if blunt else "") + ("" if topology == "H" else f"-{topology}")
                + ("-axial" if shift == "none" else "") + ("-elliptic" if method == "elliptic" else ""))
        blade = naca("6412", n=1001, sharp_te=False) if blunt else "6412"
        cascade = cascade_grid(blade, 0.8, inlet_angle=45.0, outlet_angle=15.0, topology=topology, ni=161, nj=49,
                               first_cell=1e-3, periodic_shift=shift, method=method)
        blocks = cascade.multiblock.blocks
        io.write_plot3d(folder / f"{name}.x", blocks, ascii=False)
        io.write_cgns(folder / f"{name}.cgns", cascade.multiblock)
        creport = cascade.report()
        (folder / f"{name}-report.json").write_text(json.dumps(creport, indent=2, default=float) + "\n")
        plot_grids(cascade.passages(3), folder / f"{name}.png",
                   title=f"NACA 6412{' blunt' if blunt else ''} cascade, {topology}-type, pitch 0.8, inlet 45 deg, "
                         "outlet 15 deg (3 passages)")
        if topology == "H" and shift == "auto":  # where the algebraic lines leave the blades off the normal
            plot_grids(cascade.passages(2), folder / f"{name}-le.png", zoom=(-0.02, 0.04, 0.775, 0.835),
                       max_lines=1000, title=f"NACA 6412 cascade, H-type, {method}: the pressure side at blade 1's "
                                             "leading edge")
        rows.append((name, sum(b.num_points for b in blocks), creport["folded_cells"], creport["max_skew_deg"],
                     time.perf_counter() - start, what))
    # 3-D elliptic wall control, sliding faces, held and mixed walls: sections before and after.
    from .structured import elliptic_3d_wall_examples as wx

    for draw, picture, what in [
            (wx.plot_wall_cases, "elliptic-3d-wall.png",
             "wall control on a twisted shell, a sheared annulus and a leaned bump"),
            (wx.plot_sliding_cases, "elliptic-3d-sliding.png", "fixed sides, sliding faces and sliding faces with "
             "edges on a sheared box, a sector, an annulus' outer cylinder and a bump"),
            (wx.plot_hold_cases, "elliptic-3d-hold.png",
             "the initial grid, held first layers and wall control on the three wall cases"),
            (wx.plot_mixed_walls, "elliptic-3d-mixed.png",
             "both ends held, both controlled, kmin held with kmax controlled on the layered annulus")]:
        start = time.perf_counter()
        draw(folder / picture)
        print(f"  {picture}: {what} ({time.perf_counter() - start:.1f} s)")
    # Lecture 3.3: successive layers, the lecture's own cases.
    for name, build, what in [
        ("layers-ellipse", lambda: layer_examples.ellipse(0.25, 5), "ellipse 2 x 0.2, Delta 0.1, N 10, s -5, eps 0.25, damped"),
        ("layers-ellipse-eps0.25-undamped", lambda: layer_examples.ellipse(0.25, 0), "the same without damping (Fig. 3.3.4)"),
        ("layers-ellipse-eps0", lambda: layer_examples.ellipse(0.0, 5), "the ellipse with eps 0, damped"),
        ("layers-ellipse-eps1", lambda: layer_examples.ellipse(1.0, 5), "the ellipse with eps 1, damped"),
        ("layers-corner", layer_examples.corner_exterior, "outside a 90-degree corner, Delta 1, N 20, s -1, eps 0.5"),
        ("layers-cavity-corner", layer_examples.cavity_corner, "inside a cavity's corner, h varied linearly near it"),
        ("layers-naca0012", layer_examples.naca0012, "NACA 0012 by successive layers"),
    ]:
        start = time.perf_counter()
        grid = build()
        q = grid_quality(grid)
        io.write_plot3d(folder / f"{name}.x", [grid], ascii=True)
        plot_grids([grid], folder / f"{name}.png", title=f"{name}: {what}")
        rows.append((name, grid.num_points, q.folded, float(np.nanmax(q.fields["max_angle_deviation_deg"])),
                     time.perf_counter() - start, what))
    for row in rows:
        print(f"  {row[0]:20s} {row[1]:>9,} points  {row[2]} folded  max angle deviation {row[3]:6.2f} deg")
    return rows


def _vessel_cases(folder: Path) -> list[tuple]:
    """Image to vessel surface (issue 4): the bundled phantoms (generated, with their exact
    geometry) segmented, freed of loops and turned into surfaces, with pictures and a topology report."""
    import json

    from .image import make_phantom
    from .image.pictures import plot_mip, render_surface
    from .image.vessel import extract_vessel_surface
    from .io.surfaces import write_surface

    rows = []
    cases = [
        ("vessel-tree", dict(kind="tree"), "vascular tree phantom 256 x 256 x 160, 0.3 x 0.3 x 0.4 mm, noise 5 %"),
        ("vessel-kissing", dict(kind="kissing", shape=(128, 144, 112)),
         "two branches 0.1 mm apart (a third of a voxel): the loop the segmentation makes is cut"),
    ]
    for name, kw, what in cases:
        start = time.perf_counter()
        phantom = make_phantom(**kw)
        phantom.write(folder / f"{name}-image.nii.gz")
        result = extract_vessel_surface(phantom.volume, phantom.truth.seed_point, truth=phantom.truth)
        write_surface(folder / f"{name}.vtp", result.surface)
        write_surface(folder / f"{name}.stl", result.surface)
        plot_mip(phantom.volume, folder / f"{name}-mip.png", mask=result.mask)
        render_surface(result.surface, folder / f"{name}.png")
        report = result.report()
        (folder / f"{name}-report.json").write_text(json.dumps(report, indent=2, default=float) + "\n")
        (folder / f"{name}-report.txt").write_text(str(result) + "\n")
        rows.append((name, report["triangles"], report["genus"], report["distance_to_truth"]["rms_voxel"],
                     report["loops"]["loops_cut"], time.perf_counter() - start, what))
        print(f"  {name:20s} {report['triangles']:>9,} triangles  genus {report['genus']}  "
              f"{rows[-1][4]} loop(s) cut  RMS to the exact surface {rows[-1][3]:.3f} voxel")
    return rows


def run_demo(folder: Path) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    rows = []
    cases = list(_cases())
    job_file = resources.files("meshloom") / "data" / "jobs" / "channel.toml"
    with resources.as_file(job_file) as path:
        job = run_job(load_job(path))
    cases.append(("channel", job.blocks, "two-block job file (data/jobs/channel.toml), orthogonal bump wall"))
    for name, grids, what in cases:
        start = time.perf_counter()
        io.write_plot3d(folder / f"{name}.x", grids, ascii=True)
        if len(grids) == 1:
            io.write_vts(folder / f"{name}.vts", grids[0], cell_data=grid_quality(grids[0]).fields)
        else:
            io.write_vtm(folder / f"{name}.vtm", grids)
        lines = [f"# {name}: {what}"]
        folded = 0
        worst = 0.0
        for g in grids:
            q = grid_quality(g)
            folded += q.folded
            worst = max(worst, float(np.nanmax(q.fields["max_angle_deviation_deg"])))
            lines.append(f"\n## block '{g.name}' ({' x '.join(map(str, g.index_shape))} points)\n{q.format_table()}")
        if len(grids) > 1:
            mb = MultiBlockGrid(grids, find_connections(grids))
            lines += [f"\n{c.describe(grids)}: max gap {mb.mismatch(c):.3g}" for c in mb.connections]
        (folder / f"{name}-quality.txt").write_text("\n".join(lines) + "\n")
        zoom = (0.8, 1.3, -0.1, 0.4) if name == "annulus" else None
        plot_grids(grids, folder / f"{name}.png", title=f"{name}: {what}")
        if zoom:
            plot_grids(grids, folder / f"{name}-wall.png", zoom=zoom, title=f"{name}: near the inner wall")
        rows.append((name, sum(g.num_points for g in grids), folded, worst, time.perf_counter() - start, what))
        print(f"  {name:20s} {rows[-1][1]:>9,} points  {folded} folded  max angle deviation {worst:6.2f} deg")
    rows += _cfd_cases(folder)
    summary = ["# meshloom demo", "", "| case | points | folded cells | max corner-angle deviation [deg] | seconds | what |",
               "|---|---:|---:|---:|---:|---|"]
    summary += [f"| {n} | {p:,} | {f} | {w:.2f} | {t:.2f} | {d} |" for n, p, f, w, t, d in rows]
    summary += ["", "Lecture examples: NAME.x (Plot3D ASCII), NAME.vts/.vtm (VTK, quality as cell data), "
                "NAME-quality.txt and NAME.png. Airfoil and cascade grids: NAME.x (Plot3D, unformatted), "
                "NAME.cgns (cuts, periodic connections and named boundaries), NAME-report.json (folds, skew, growth, "
                "wall orthogonality, first cell and farfield achieved) and NAME.png / NAME-wall.png."]
    vessels = _vessel_cases(folder)
    summary += ["", "| vessel case | triangles | genus | RMS distance to the exact surface [voxel] | loops cut | seconds "
                "| what |", "|---|---:|---:|---:|---:|---:|---|"]
    summary += [f"| {n} | {t:,} | {g} | {d:.3f} | {c} | {s:.1f} | {w} |" for n, t, g, d, c, s, w in vessels]
    summary += ["", "Vessel cases: NAME-image.nii.gz with NAME-image.truth.json (the phantom and its exact geometry), "
                "NAME.vtp / NAME.stl (the surface), NAME-mip.png (maximum-intensity projection with the segmentation "
                "outline), NAME.png (rendered surface), NAME-report.json / .txt (topology, loops cut, distance to the "
                "exact surface)."]
    (folder / "summary.md").write_text("\n".join(summary) + "\n")
    print(f"demo written to {folder.resolve()} (summary.md lists the cases)")
    return folder
