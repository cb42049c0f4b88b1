"""Structured grids, the core of lectures 3.1-3.4: the grid type and multi-block grids, boundary
curves and stretching functions, algebraic maps, transfinite interpolation, the domain vertex
method, successive layers, hyperbolic marching (2-D and 3-D), elliptic solves (2-D and 3-D) and
grid quality. Airfoil and cascade grids built from these are in meshloom.airfoil and
meshloom.cascade; example domains in meshloom.examples."""
from . import stretching
from .algebraic import algebraic_map
from .curve import CubicSpline, Curve, ParametricCurve, Polyline, discretize
from .domain_vertex import domain_vertex
from .elliptic import EllipticResult, elliptic
from .elliptic_3d import Elliptic3DResult, elliptic_3d
from .grid import StructuredGrid
from .hyperbolic import hyperbolic, layer_distances
from .hyperbolic_3d import hyperbolic_3d
from .multiblock import BOUNDARY_KINDS, BoundaryPatch, Connection, MultiBlockGrid, face_points, find_connections
from .quality import GridQuality, MultiBlockQuality, grid_quality, multiblock_quality
from .successive_layers import successive_layers
from .tfi import block_faces, grid_sides, tfi, tfi3d

__all__ = [
    "StructuredGrid", "Curve", "Polyline", "CubicSpline", "ParametricCurve", "discretize", "stretching",
    "tfi", "tfi3d", "block_faces", "grid_sides", "domain_vertex", "algebraic_map",
    "successive_layers", "hyperbolic", "layer_distances", "hyperbolic_3d", "elliptic", "EllipticResult",
    "elliptic_3d", "Elliptic3DResult",
    "MultiBlockGrid", "Connection", "BoundaryPatch", "BOUNDARY_KINDS", "face_points", "find_connections",
    "grid_quality", "multiblock_quality", "GridQuality", "MultiBlockQuality",
]
