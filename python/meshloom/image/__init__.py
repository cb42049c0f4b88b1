"""Volume images and the image-to-surface steps of chapter 7.2: the Volume type (data[k, j, i] +
spacing, origin, direction in mm, ITK/LPS), sub-voxel boundary points (7.2.1), region growing,
fuzzy connectedness, topology counts, skeletons, loop removal and Marching Tetrahedra (7.2.2).

    Volume(data, spacing, origin, direction)   .index_to_physical(ijk)  .physical_to_index(xyz)
    boundary_points(volume, sigma_mm=None, threshold=None) -> BoundaryPoints(points, normals, magnitude)
    cylinder_radius_from_peak(peak_mm, blur_mm) -> radius: a blurred tube's radius from its wall's peak
    connected_threshold(volume, seeds, lower, upper, seeds_in="physical") -> Volume (uint8 mask)
    estimate_thresholds(volume, seeds, radius_mm=5.0) -> (lower, upper)
    fuzzy_connectedness(volume, seeds, threshold=0.5, mean=None, sigma=None) -> Volume (uint8 mask)
    skeletonize(mask) -> skeleton   mask_topology(mask) -> MaskTopology(components, loops, cavities)
    remove_loops(mask, seeds, keep_rings=False) -> LoopRemoval(mask, loops, skeleton, report())
    marching_tetrahedra(volume, iso) -> meshloom.surface.TriangleSurface

Volume files are in meshloom.io (read_volume, write_volume, read_dicom_series), phantoms with
exact geometry in meshloom.examples.phantoms, pictures in meshloom.plot.image and the whole
image-to-surface run in meshloom.pipeline.vessel_surface.
"""
from __future__ import annotations

from .boundary_points import (BoundaryPoints, boundary_points, curvature_corrected, cylinder_radius_from_peak,
                              image_gradient)
from .fuzzy_connectedness import estimate_fuzzy_affinity, fuzzy_connectedness, fuzzy_connectivity
from .loop_removal import LoopRecord, LoopRemoval, remove_loops
from .marching_tetrahedra import marching_tetrahedra
from .region_growing import connected_threshold, estimate_thresholds, otsu_threshold, remove_diagonal_contacts
from .skeleton import skeletonize
from .topology import MaskTopology, mask_topology
from .volume import Volume

__all__ = ["Volume", "marching_tetrahedra", "connected_threshold", "estimate_thresholds", "otsu_threshold",
           "remove_diagonal_contacts", "BoundaryPoints", "boundary_points", "curvature_corrected",
           "cylinder_radius_from_peak", "image_gradient",
           "remove_loops", "LoopRemoval", "LoopRecord", "skeletonize", "mask_topology", "MaskTopology",
           "fuzzy_connectedness", "fuzzy_connectivity", "estimate_fuzzy_affinity"]
