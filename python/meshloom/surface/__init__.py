"""Triangle surfaces: checks (closed, manifold, oriented, Euler characteristic) and conversions."""
from .triangle_surface import TriangleSurface

__all__ = ["TriangleSurface"]
