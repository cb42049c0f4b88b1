"""Structured grids: curves, stretching functions, algebraic maps, transfinite interpolation,
the domain vertex method, successive layers, hyperbolic marching, elliptic solves, multi-block grids, grid quality
(lectures 3.1-3.4) and airfoil sections as grid input."""
from . import elliptic_examples, examples, layer_examples, stretching
from .airfoil import (Airfoil, NacaSection, airfoil_from_points, first_cell_height, naca, read_airfoil,
                      redistribute)
from .algebraic import algebraic_map, pseudo_rectangular
from .cascade import CascadeGrid, cascade_grid
from .curves import CubicSpline, Curve, ParametricCurve, Polyline, discretize
from .domain_vertex import domain_vertex
from .elliptic import EllipticResult, elliptic
from .elliptic_3d import Elliptic3DResult, elliptic_3d
from .grid import StructuredGrid
from .hyperbolic import hyperbolic, layer_distances
from .hyperbolic_3d import hyperbolic_3d
from .layers import successive_layers
from .multiblock import BOUNDARY_KINDS, BoundaryPatch, Connection, MultiBlockGrid, face_points, find_connections
from .quality import GridQuality, MultiBlockQuality, grid_quality, multiblock_quality
from .tfi import block_faces, grid_sides, tfi, tfi3d

__all__ = [
    "StructuredGrid", "Curve", "Polyline", "CubicSpline", "ParametricCurve", "discretize", "stretching",
    "tfi", "tfi3d", "block_faces", "grid_sides", "domain_vertex", "algebraic_map", "pseudo_rectangular",
    "successive_layers", "layer_examples", "hyperbolic", "layer_distances", "hyperbolic_3d", "elliptic", "EllipticResult",
    "MultiBlockGrid", "Connection", "BoundaryPatch", "BOUNDARY_KINDS", "face_points", "find_connections", "examples",
    "grid_quality", "multiblock_quality", "GridQuality", "MultiBlockQuality",
    "CascadeGrid", "cascade_grid",
    "elliptic_3d", "Elliptic3DResult",
    "Airfoil", "NacaSection", "airfoil_from_points", "naca", "read_airfoil", "redistribute", "first_cell_height",
]
