"""Topology of binary masks: components, loops and cavities (chapter 7.2.2).

The object connects through voxel faces, the background through faces, edges and corners (the
(6, 26) pair). The Euler characteristic of the cubical complex on the object's voxel centres
(V - E + S - C: voxels, face links, unit squares, unit cubes) equals components - loops +
cavities; components and cavities are counted by flood fill, so loops follows. After the
region-growing post-check these are the numbers of the Marching Tetrahedra surface: one closed
surface per component and cavity, of total genus ``loops``.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from .._core import InputError
from .._core import image as _image

__all__ = ["MaskTopology", "mask_topology", "mask_bytes"]


@dataclass(frozen=True)
class MaskTopology:
    """Counts of a mask: ``voxels`` (object voxels), ``components`` (face-connected, b0),
    ``loops`` (tunnels and handles, the surfaces' total genus, b1), ``cavities`` (enclosed
    background pockets, b2) and ``euler`` = components - loops + cavities."""

    voxels: int
    components: int
    loops: int
    cavities: int
    euler: int

    @property
    def is_tree(self) -> bool:
        """One component, no loop, no cavity: a surface of genus 0."""
        return self.components == 1 and self.loops == 0 and self.cavities == 0

    def as_dict(self) -> dict:
        return asdict(self)


def mask_bytes(mask, *, binary: bool = False) -> np.ndarray:
    """The data of a Volume (or a 3-D array) as C-contiguous uint8 0/1, nonzero = object.
    ``binary=True`` refuses values other than 0 and 1 instead of thresholding them."""
    data = np.asarray(getattr(mask, "data", mask))
    if data.ndim != 3:
        raise InputError(f"the mask must be 3-D (indexed [k, j, i]), got shape {data.shape}")
    if data.size == 0:
        raise InputError(f"the mask is empty (shape {data.shape})")
    if data.dtype.kind not in "biuf":
        raise InputError(f"the mask must hold numbers or booleans, got dtype {data.dtype}")
    if binary and data.dtype != np.bool_:
        bad = (data != 0) & (data != 1)
        if np.any(bad):
            k, j, i = np.argwhere(bad)[0]
            raise InputError(f"the mask must be binary (0 and 1 only); voxel (i, j, k) = ({i}, {j}, {k}) is "
                             f"{data[k, j, i]!r}")
    if data.dtype in (np.bool_, np.uint8) and (data.dtype == np.bool_ or binary):
        return np.ascontiguousarray(data.view(np.uint8))
    return np.ascontiguousarray(data != 0, dtype=np.uint8)


def mask_topology(mask) -> MaskTopology:
    """The :class:`MaskTopology` of the nonzero voxels of a Volume or 3-D array [k, j, i]."""
    return MaskTopology(**_image.mask_topology(mask_bytes(mask)))
