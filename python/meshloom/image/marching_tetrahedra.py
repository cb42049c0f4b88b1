"""Iso-surfaces of volumes by Marching Tetrahedra (chapter 7.2.2), in patient coordinates (mm).

The C++ kernel streams the volume two slices at a time and cuts every straddling voxel cube into
the same six tetrahedra, so the surface is closed, 2-manifold, oriented outward, and has the
topology of the region {value >= iso} (voxels beyond the border count as outside).
"""
from __future__ import annotations

import numpy as np

from .._core import InputError
from .._core import image as _image
from ..progress import ProgressArg, progress_callback
from ..surface.triangle_surface import TriangleSurface

__all__ = ["marching_tetrahedra"]


def marching_tetrahedra(volume, iso: float, *, spacing=None, origin=None, direction=None,
                        progress: ProgressArg = None) -> TriangleSurface:
    """The surface {value = iso} of ``volume`` with normals pointing out of {value >= iso}.

    ``volume`` is a meshloom Volume (data, spacing, origin, direction), or a 3-D array indexed
    [k, j, i] with ``spacing`` (sx, sy, sz) mm, ``origin`` (3,) mm and ``direction`` (3 x 3, the
    columns are the physical directions of the i, j, k axes). float32, uint8 and bool arrays are
    read in place; other dtypes are converted to float64.
    """
    data = getattr(volume, "data", volume)
    spacing = getattr(volume, "spacing", spacing if spacing is not None else (1.0, 1.0, 1.0))
    origin = getattr(volume, "origin", origin if origin is not None else (0.0, 0.0, 0.0))
    direction = getattr(volume, "direction", direction if direction is not None else np.eye(3))
    data = np.asarray(data)
    if data.ndim != 3:
        raise InputError(f"the volume must be 3-D, got an array of shape {data.shape}")
    if data.dtype.kind not in "biuf":
        raise InputError(f"the volume must hold numbers or booleans, got dtype {data.dtype}")
    if data.dtype == np.bool_:
        data = data.view(np.uint8)
    direction = np.asarray(direction, dtype=float).reshape(3, 3)
    with progress_callback(progress, data.size) as callback:
        points, triangles = _image.marching_tetrahedra(np.ascontiguousarray(data), [float(v) for v in spacing],
                                                       [float(v) for v in origin], direction.ravel().tolist(),
                                                       float(iso), callback)
    return TriangleSurface(points, triangles)
