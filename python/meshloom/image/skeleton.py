"""Curve skeletons of masks by topology-preserving thinning (chapter 7.2.2).

Lee, Kashyap and Chu's (1994) directional thinning with the (6, 26) simple-point test of Bertrand
and Malandain: six sub-iterations peel the border voxels open towards -i, +i, -j, +j, -k, +k
that are simple (deleting them changes no component, loop or cavity) and are not curve ends,
each re-tested just before it goes, until nothing changes. A tube thins to its centre curve, a
ring to a closed curve, and the skeleton keeps the mask's components, loops and cavities.
"""
from __future__ import annotations

from .._core import image as _image
from ..progress import ProgressArg, progress_callback
from .topology import mask_bytes
from .volume import Volume

__all__ = ["skeletonize"]


def skeletonize(mask, *, progress: ProgressArg = None):
    """The uint8 curve skeleton (0/1) of the nonzero voxels of ``mask`` (a Volume, giving a Volume
    of the same geometry, or a 3-D array [k, j, i], giving an array)."""
    data = mask_bytes(mask)
    with progress_callback(progress, data.size) as callback:
        skeleton = _image.skeletonize(data, callback)
    return mask.with_data(skeleton) if isinstance(mask, Volume) else skeleton
