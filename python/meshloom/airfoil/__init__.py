"""Grids around airfoils (lecture 3.1): sections (NACA 4- and 5-digit, from points or coordinate
files through meshloom.io.read_airfoil), surface redistribution, wall spacing from y+, and C-, O-
and H-grids built by the structured solvers (hyperbolic marching, successive layers, elliptic
smoothing, TFI), with the base block behind a blunt trailing edge.

    naca("0012") -> Airfoil   airfoil_from_points(points) -> Airfoil   redistribute(foil, n, le, te)
    first_cell_height(y_plus, reynolds) -> chords
    airfoil_grid(foil, "C" | "O" | "H", ni=350, nj=100, first_cell=1e-5, farfield=15,
                 method="hyperbolic" | "elliptic" | "layers") -> AirfoilGrid (.report(), .multiblock())

Where things are: section.py (sections, redistribution), airfoil_grid.py (airfoil_grid, AirfoilGrid),
one file per topology (c_grid.py, o_grid.py, h_grid.py), marching.py (the march to the farfield,
successive layers), farfield_reach.py, elliptic_smoothing.py (method "elliptic" of C and O grids),
base_block.py (behind a blunt trailing edge), surface_spacing.py, wall_spacing.py, cut_lines.py.
"""
from .airfoil_grid import METHODS, TOPOLOGIES, AirfoilGrid, airfoil_grid
from .section import Airfoil, NacaSection, airfoil_from_points, naca, place_section, redistribute
from .wall_spacing import first_cell_height, points_for_growth

__all__ = ["Airfoil", "NacaSection", "airfoil_from_points", "naca", "redistribute", "place_section",
           "first_cell_height", "points_for_growth", "AirfoilGrid", "airfoil_grid", "TOPOLOGIES", "METHODS"]
