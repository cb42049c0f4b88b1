"""Iso-surface benchmark (issue 4): meshloom's Marching Tetrahedra against vtkFlyingEdges3D (Debian
VTK, through meshloom's backend call) and scikit-image's marching_cubes when it is installed, on
the same 512 x 512 x 200 volume and iso-value, side by side in one run. Peak memory is the growth
of the peak resident set during the call over the resident set before it (memory.PeakGrowth: the
high-water mark reset before the call), measured in a fresh process, over the volume's bytes.
The implementations take turns (round-robin, three rounds, best of each), so that the load of a
shared machine falls on all of them alike."""
from __future__ import annotations

import json
import subprocess
import sys
import time

import numpy as np
from memory import PeakGrowth

SHAPE = (200, 512, 512)  # k, j, i
SPACING = (0.7, 0.7, 1.25)


def volume(dtype: str = "float32") -> np.ndarray:
    """Six wavy tubes of varying radius (a CT-sized stand-in until the phantom generator lands),
    built slice by slice into its final dtype so that no volume-sized temporary exists."""
    k, j, i = (np.arange(n, dtype=np.float32) for n in SHAPE)
    y, x = np.meshgrid(j, i, indexing="ij")
    out = np.empty(SHAPE, dtype)
    for kk in range(SHAPE[0]):
        d = np.full(y.shape, np.inf, np.float32)
        for c in range(6):
            cx, cy = 60 + 70 * c + 10 * np.sin(kk / 20 + c), 256 + 80 * np.cos(kk / 30 + c)
            d = np.minimum(d, np.hypot(x - cx, y - cy) - (8 + 3 * np.sin(kk / 15 + c)))
        out[kk] = -d
    return out


def call(impl: str, vol: np.ndarray):
    from meshloom import _core

    if impl == "meshloom-mt":
        return lambda: _core.image.marching_tetrahedra(vol, list(SPACING), [0, 0, 0], [1, 0, 0, 0, 1, 0, 0, 0, 1], 0.0, None)
    if impl == "vtk-flying-edges":
        return lambda: _core.image.contour_volume(vol, [SPACING[2], SPACING[1], SPACING[0]], [0, 0, 0], 0.0)
    from skimage.measure import marching_cubes

    return lambda: marching_cubes(vol, 0.0, spacing=(SPACING[2], SPACING[1], SPACING[0]))


def child(impl: str, dtype: str) -> None:
    vol = volume(dtype)
    fn = call(impl, vol)
    with PeakGrowth() as peak:
        start = time.perf_counter()
        out = fn()
        seconds = time.perf_counter() - start
    print(json.dumps({"seconds": seconds, "peak": peak.bytes, "bytes": vol.nbytes, "triangles": int(len(out[1]))}))


def measure_all(cases: dict, repeats: int = 3) -> dict:
    """{name: best run} of every (impl, dtype) in ``cases``, taking turns."""
    runs = {name: [] for name in cases}
    for _ in range(repeats):
        for name, (impl, dtype) in cases.items():
            runs[name].append(json.loads(subprocess.run([sys.executable, __file__, impl, dtype], capture_output=True,
                                                        text=True, check=True).stdout))
    return {name: min(r, key=lambda x: x["seconds"]) for name, r in runs.items()}


def run() -> list[str]:
    impls = ["meshloom-mt", "vtk-flying-edges"]
    try:
        import skimage  # noqa: F401

        impls.append("skimage-marching-cubes")
    except ImportError:
        pass
    # VTK's backend call works on float64; give every implementation the same float64 volume.
    cases = {impl: (impl, "float64") for impl in impls}
    cases["meshloom-mt (float32 volume)"] = ("meshloom-mt", "float32")
    results = measure_all(cases)
    ref = results["vtk-flying-edges"]["seconds"]
    lines = ["| implementation, 512 x 512 x 200 | seconds | / FlyingEdges3D (goal <= 2) | peak / volume bytes (goal <= 3) | triangles |",
             "|---|---:|---:|---:|---:|"]
    for name, r in results.items():
        lines.append(f"| {name} | {r['seconds']:.3f} | {r['seconds'] / ref:.2f} | {r['peak'] / r['bytes']:.2f} | {r['triangles']:,} |")
    return lines


if __name__ == "__main__":
    if len(sys.argv) == 3:
        child(sys.argv[1], sys.argv[2])
    else:
        print("\n".join(run()))
