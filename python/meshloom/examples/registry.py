"""The named examples of ``meshloom example NAME``, job files (``example = "NAME"``) and the demo:
``ALL`` maps each name to a function returning a StructuredGrid. The registry imports the
builders; no builder imports the registry."""
from __future__ import annotations

from . import algebraic, elliptic, hyperbolic, successive_layers, tfi

__all__ = ["ALL"]

ALL = {
    # lectures 3.1 and 3.2: transfinite interpolation and the algebraic map
    "two-ellipses": tfi.two_ellipses,
    "triangle": tfi.triangle,
    "annulus": tfi.annulus,
    "curved-box": tfi.curved_box,
    "pseudo-rectangular": algebraic.pseudo_rectangular,
    # 3-D hyperbolic marching
    "sphere": hyperbolic.sphere,
    "sphere-band": hyperbolic.sphere_band,
    "ogive-body": hyperbolic.ogive_body,
    "wing": hyperbolic.wing,
    # the exercise domains of lecture 3.4, smoothed by the elliptic solvers
    **elliptic.ALL,
    # the cases of lecture 3.3, by successive layers
    **successive_layers.EXAMPLES,
}
