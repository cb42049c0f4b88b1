"""Example grids and images with exact geometry: the lecture examples and exercise domains of
lectures 3.1-3.4 (tfi, algebraic, hyperbolic, elliptic, elliptic_3d_walls, successive_layers), the
vascular phantoms of chapter 7 (phantoms) with the measures of centerlines against their exact axes
(centerline_truth), and the registry of named examples that ``meshloom example NAME`` builds
(registry.ALL). Data for tests, the demo and benchmarks; the
areas never import this package."""
from . import (algebraic, centerline_truth, elliptic, elliptic_3d_walls, hyperbolic, phantoms, registry,
               successive_layers, tfi)

__all__ = ["algebraic", "centerline_truth", "elliptic", "elliptic_3d_walls", "hyperbolic", "phantoms", "registry",
           "successive_layers", "tfi"]
