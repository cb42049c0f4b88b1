"""Volume images: the Volume type (data[k, j, i] + spacing, origin, direction in mm, ITK/LPS),
volume files (NIfTI, NRRD, MetaImage, DICOM series, numpy, VTK image) and vascular phantoms with
exact ground truth.

    Volume(data, spacing, origin, direction)   .index_to_physical(ijk)  .physical_to_index(xyz)
    read_volume(path, max_bytes=None)   write_volume(path, volume)   read_dicom_series(folder)
    make_phantom(kind="tree", shape=(nx, ny, nz), spacing=(sx, sy, sz), seed=0, ...) -> Phantom
    read_truth(path)   write_truth(path, truth)
    marching_tetrahedra(volume, iso) -> meshloom.surface.TriangleSurface
    connected_threshold(volume, seeds, lower, upper, seeds_in="physical") -> Volume (uint8 mask)
    estimate_thresholds(volume, seeds, radius_mm=5.0) -> (lower, upper)
    boundary_points(volume, sigma_mm=None, threshold=None) -> BoundaryPoints(points, normals, magnitude)
    remove_loops(mask, seeds, keep_rings=False) -> LoopRemoval(mask, loops, skeleton, report())
    skeletonize(mask) -> skeleton   mask_topology(mask) -> MaskTopology(components, loops, cavities)
    fuzzy_connectedness(volume, seeds, threshold=0.5, mean=None, sigma=None) -> Volume (uint8 mask)
    plot_mip(volume, path, mask=None, axis="k")   render_surface(surface, path)   (PNG files)
    extract_vessel_surface(volume, seeds) -> VesselSurface(surface, mask, loops, report())
"""
from __future__ import annotations

from .boundary import BoundaryPoints, boundary_points, image_gradient
from .fuzzy import estimate_fuzzy_affinity, fuzzy_connectedness, fuzzy_connectivity
from .isosurface import marching_tetrahedra
from .loops import LoopRecord, LoopRemoval, remove_loops
from .pictures import plot_mip, render_surface
from .io import VOLUME_EXTENSIONS, read_dicom_series, read_volume, volume_format, write_volume
from .phantom import (KINDS, Phantom, PhantomTruth, make_phantom, phantom_geometry, read_truth, render_phantom,
                      truth_path, write_truth)
from .segment import connected_threshold, estimate_thresholds, remove_diagonal_contacts
from .skeleton import skeletonize
from .topology import MaskTopology, mask_topology
from .vessel import VesselSurface, extract_vessel_surface, mask_field
from .volume import Volume

__all__ = ["Volume", "read_volume", "write_volume", "read_dicom_series", "volume_format", "VOLUME_EXTENSIONS",
           "Phantom", "PhantomTruth", "make_phantom", "phantom_geometry", "render_phantom", "read_truth",
           "write_truth", "truth_path", "KINDS", "marching_tetrahedra",
           "connected_threshold", "estimate_thresholds", "remove_diagonal_contacts", "BoundaryPoints",
           "boundary_points", "image_gradient",
           "remove_loops", "LoopRemoval", "LoopRecord", "skeletonize", "mask_topology", "MaskTopology",
           "fuzzy_connectedness", "fuzzy_connectivity", "estimate_fuzzy_affinity", "plot_mip", "render_surface",
           "extract_vessel_surface", "VesselSurface", "mask_field"]
