"""Passage grids of linear blade cascades (turbomachinery rows unrolled to 2-D): cascade_grid (what
the user calls, and the CascadeGrid it returns) builds H-type passages (h_passage), O or C
blocks around the blade inside an H block (o_passage, c_passage; what they share: inner_block)
from the blade (blade_section), with periodic boundaries matched point for point with index
offsets (periodic_shift), blunt trailing edges with a base block (blunt_edge) and the elliptic
smoothing of H passages (elliptic_passage).

    cascade_grid("6412", pitch=0.8, inlet_angle=45, outlet_angle=15, topology="H" | "O" | "C",
                 method="algebraic" | "elliptic") -> CascadeGrid (.report(), .multiblock)
"""
from .cascade_grid import TOPOLOGIES, CascadeGrid, cascade_angles, cascade_grid

__all__ = ["CascadeGrid", "cascade_grid", "cascade_angles", "TOPOLOGIES"]
