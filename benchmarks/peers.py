"""The centerline benchmark's peers (issue 15), VMTK and kimimaro, each in a virtual environment of
its own under build/peers/ (git ignores build/), made on first use from PyPI and reused after.

* VMTK (``vmtk`` on PyPI, with its own VTK): its wheels need Python >= 3.12, so its venv is made
  from pyenv's 3.12 (``$(pyenv root)/versions/3.12*/bin/python3.12``, then 3.13; the bare
  ``python3.12`` shim is disabled) or from ``$MESHLOOM_VMTK_PYTHON``. It runs only as a subprocess,
  so its VTK never meets meshloom's.
* kimimaro (TEASAR skeletons): its venv is made from the Python that runs the benchmark. It
  would install into the project's .venv without changing a package there, but it drags in pytest,
  pybind11, pathos and others as run-time dependencies; a venv of its own keeps the project's clean.

A venv is reused while its stamp (``meshloom-peer.json``: requirements, versions, install time and
size) matches the requirements below; a venv without a stamp (an interrupted install) is made again.

This file is also the driver that the peers' interpreters run, ``python peers.py vmtk ...`` and
``python peers.py kimimaro ...``: its top level imports nothing but the standard library. Each driver
reads its input, takes the memory baseline (PeakMeter), runs the peer's calls with a wall clock
around each, and writes the results (``.npz`` arrays and a ``.json`` of timings and counts).
``python peers.py setup`` makes (or checks) both venvs and prints their stamps.
"""
from __future__ import annotations

import fcntl
import glob
import json
import os
import re
import resource
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CACHE = ROOT / "build" / "peers"

# Pinned, so that a figure in BENCHMARKS.md names the version that made it.
PEERS = {
    "vmtk": {"requirements": ["vmtk==1.5.2"], "modules": ["vmtk", "vtk", "numpy"]},
    "kimimaro": {"requirements": ["kimimaro==5.8.5"], "modules": ["kimimaro", "numpy"]},
}


def _version_key(path: str) -> tuple:
    m = re.search(r"versions/(\d+)\.(\d+)\.(\d+)", path)
    return tuple(int(g) for g in m.groups()) if m else (0, 0, 0)


def vmtk_base_python() -> str:
    """A Python >= 3.12 for VMTK's venv: $MESHLOOM_VMTK_PYTHON, else pyenv's newest 3.12, else 3.13."""
    if os.environ.get("MESHLOOM_VMTK_PYTHON"):
        return os.environ["MESHLOOM_VMTK_PYTHON"]
    pyenv = shutil.which("pyenv")
    root = None
    if pyenv:
        out = subprocess.run([pyenv, "root"], check=False, capture_output=True, text=True)
        root = out.stdout.strip() if out.returncode == 0 else None
    root = root or os.environ.get("PYENV_ROOT") or os.path.expanduser("~/.pyenv")
    for minor in ("3.12", "3.13"):
        found = sorted(glob.glob(f"{root}/versions/{minor}*/bin/python{minor}"), key=_version_key)
        for candidate in reversed(found):
            if subprocess.run([candidate, "-c", "import venv"], check=False, capture_output=True).returncode == 0:
                return candidate
    raise SystemExit("VMTK's wheels need Python >= 3.12: none found under pyenv "
                     f"({root}/versions/3.12*); install one (pyenv install 3.12) or set MESHLOOM_VMTK_PYTHON")


def _base_python(name: str) -> str:
    return vmtk_base_python() if name == "vmtk" else sys.executable


def clean_env() -> dict:
    """The environment for a peer's process: nothing that points it at meshloom's Python."""
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME", "VIRTUAL_ENV", "PYTHONSTARTUP")}
    env["PYTHONNOUSERSITE"] = "1"
    return env


def _run(cmd, what: str) -> subprocess.CompletedProcess:
    out = subprocess.run([str(c) for c in cmd], check=False, capture_output=True, text=True, env=clean_env())
    if out.returncode != 0:
        tail = "\n".join((out.stdout + out.stderr).strip().splitlines()[-30:])
        raise RuntimeError(f"{what} failed (exit {out.returncode}): {' '.join(map(str, cmd))}\n{tail}")
    return out


def _size(path: Path) -> int:
    return sum(p.lstat().st_size for p in path.rglob("*") if p.is_file() and not p.is_symlink())


def environment(name: str) -> Path:
    """The python of peer ``name``'s venv, made (once) if it is missing or stale."""
    spec = PEERS[name]
    venv = CACHE / name
    python = venv / "bin" / "python"
    stamp = venv / "meshloom-peer.json"
    CACHE.mkdir(parents=True, exist_ok=True)
    with open(CACHE / f"{name}.lock", "w") as lock:  # two benchmark runs never build one venv together
        fcntl.flock(lock, fcntl.LOCK_EX)
        if stamp.exists() and python.exists():
            info = json.loads(stamp.read_text())
            if info.get("requirements") == spec["requirements"]:
                return python
        shutil.rmtree(venv, ignore_errors=True)
        base = _base_python(name)
        print(f"peers: making the {name} venv in {venv} from {base} ({', '.join(spec['requirements'])})",
              file=sys.stderr, flush=True)
        started = time.perf_counter()
        _run([base, "-m", "venv", venv], f"making the {name} venv")
        _run([python, "-m", "pip", "install", "--quiet", "--disable-pip-version-check", *spec["requirements"]],
             f"installing {name}")
        seconds = time.perf_counter() - started
        check = ("import importlib.metadata as m, json, sys; print(json.dumps({'python': sys.version.split()[0], "
                 f"'versions': {{k: m.version(k) for k in {spec['modules']!r}}}}}))")
        info = json.loads(_run([python, "-c", check], f"checking the {name} venv").stdout)
        info.update({"requirements": spec["requirements"], "base_python": base, "install_seconds": round(seconds, 1),
                     "size_bytes": _size(venv), "created": time.strftime("%Y-%m-%d %H:%M:%S")})
        stamp.write_text(json.dumps(info, indent=1) + "\n")
        print(f"peers: {name} ready in {seconds:.0f} s, {info['size_bytes'] / 2**20:.0f} MiB", file=sys.stderr,
              flush=True)
        return python


def info(name: str) -> dict:
    """The stamp of peer ``name``'s venv (making the venv first if needed)."""
    environment(name)
    return json.loads((CACHE / name / "meshloom-peer.json").read_text())


def _drive(name: str, args: list, result: Path) -> dict:
    """Run this file's driver ``name`` in the peer's venv; its result JSON with the whole
    subprocess' wall time (interpreter start, imports, reading, writing) added."""
    python = environment(name)
    started = time.perf_counter()
    _run([python, Path(__file__).resolve(), name, *args], f"the {name} driver")
    seconds = time.perf_counter() - started
    out = json.loads(result.read_text())
    out["subprocess_seconds"] = seconds
    return out


def run_vmtk(surface: Path, source, targets, out_dir: Path) -> dict:
    """vmtkcenterlines on the surface file (``pointlist`` seeds: ``source`` one point, ``targets``
    a list of points, mm; each snaps to its nearest surface vertex), then vmtkbranchextractor,
    vmtkcenterlinemerge, vmtkbifurcationreferencesystems and vmtkbifurcationvectors. Returns the
    timings (s) and peak growth (bytes) and ``arrays``, the path of an .npz holding the merged
    centerlines (points, radius = MaximumInscribedSphereRadius, lines as offsets + ids) and the
    bifurcation vectors."""
    seeds = out_dir / "vmtk-seeds.json"
    seeds.write_text(json.dumps({"source": [float(v) for v in source],
                                 "targets": [[float(v) for v in t] for t in targets]}))
    result, arrays = out_dir / "vmtk-result.json", out_dir / "vmtk-arrays.npz"
    out = _drive("vmtk", [surface, seeds, arrays, result], result)
    out["arrays"] = arrays
    return out


def run_kimimaro(mask: Path, spacing, origin, params: dict, out_dir: Path) -> dict:
    """kimimaro.skeletonize on the mask (.npy, data[k, j, i], nonzero inside) with ``params``
    (skeletonize's keyword arguments; anisotropy is the spacing). Vertices come back in mm
    (origin + index * spacing); returns timings, peak growth and ``arrays`` (.npz: vertices,
    radius, edges)."""
    result, arrays = out_dir / "kimimaro-result.json", out_dir / "kimimaro-arrays.npz"
    config = out_dir / "kimimaro-config.json"
    config.write_text(json.dumps({"spacing": [float(s) for s in spacing], "origin": [float(o) for o in origin],
                                  "params": params}))
    out = _drive("kimimaro", [mask, config, arrays, result], result)
    out["arrays"] = arrays
    return out


# ------------------------------------------------------------------------ drivers (peer venvs)

class PeakMeter:
    """Growth of the peak resident set over the resident set when made (the baseline, taken after
    the input is loaded). Linux: the kernel's high-water mark (VmHWM) is reset at the baseline
    through /proc/self/clear_refs. Not getrusage's ru_maxrss: Linux carries it across exec, so a
    child of a large parent (the benchmark holds its phantoms) starts at the parent's size and
    shows no growth at all. Elsewhere ru_maxrss growth over its value at the baseline."""

    def __init__(self):
        try:
            with open("/proc/self/clear_refs", "w") as fh:
                fh.write("5")
            self.kernel = True
            self.baseline = self._status("VmRSS")
        except OSError:
            self.kernel = False
            self.baseline = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024

    @staticmethod
    def _status(key: str) -> int:
        with open("/proc/self/status") as fh:
            for line in fh:
                if line.startswith(key + ":"):
                    return int(line.split()[1]) * 1024
        raise OSError(f"no {key} in /proc/self/status")

    def growth(self) -> int:
        peak = self._status("VmHWM") if self.kernel else resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
        return max(0, peak - self.baseline)


def _traced_paths(raw, source):
    """The source-to-target paths that VMTK traced: a path whose steepest descent stopped at once
    ("Degenerate descent detected. Target not reached") comes back as a stub at its target, and
    one such stub makes vmtkcenterlinemerge return a broken graph, so the stubs are left out (as a
    user would drop a failed path), each path's points copied with their data."""
    import numpy as np
    import vtk

    source = np.asarray(source, dtype=float)
    out, points, lines = vtk.vtkPolyData(), vtk.vtkPoints(), vtk.vtkCellArray()
    data_in, data_out = raw.GetPointData(), out.GetPointData()
    data_out.CopyAllocate(data_in, raw.GetNumberOfPoints())
    for c in range(raw.GetNumberOfCells()):
        ids = raw.GetCell(c).GetPointIds()
        line = np.array([raw.GetPoint(ids.GetId(k)) for k in range(ids.GetNumberOfIds())])
        length = np.linalg.norm(np.diff(line, axis=0), axis=1).sum() if len(line) > 1 else 0.0
        if length < 0.5 * np.linalg.norm(line[-1] - source):
            continue
        lines.InsertNextCell(len(line))
        for k in range(len(line)):
            new = points.InsertNextPoint(line[k])
            data_out.CopyData(data_in, ids.GetId(k), new)
            lines.InsertCellPoint(new)
    out.SetPoints(points)
    out.SetLines(lines)
    return out


def _vmtk_driver(surface_path: str, seeds_path: str, arrays_path: str, result_path: str) -> None:
    started = time.perf_counter()
    import numpy as np
    import vtk
    from vmtk import vmtkscripts
    from vtk.util.numpy_support import vtk_to_numpy

    imports = time.perf_counter() - started
    seeds = json.loads(Path(seeds_path).read_text())
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(surface_path)
    reader.Update()
    surface = reader.GetOutput()
    meter = PeakMeter()
    seconds = {}

    start = time.perf_counter()
    centerlines = vmtkscripts.vmtkCenterlines()
    centerlines.Surface = surface
    centerlines.SeedSelectorName = "pointlist"  # no picking: the seeds are given
    centerlines.SourcePoints = list(seeds["source"])
    centerlines.TargetPoints = [c for p in seeds["targets"] for c in p]
    centerlines.Execute()
    seconds["centerlines"] = time.perf_counter() - start
    raw = centerlines.Centerlines
    traced = _traced_paths(raw, seeds["source"])

    start = time.perf_counter()
    branches = vmtkscripts.vmtkBranchExtractor()
    branches.Centerlines = traced
    branches.Execute()
    merge = vmtkscripts.vmtkCenterlineMerge()
    merge.Centerlines = branches.Centerlines
    merge.Execute()
    seconds["branches"] = time.perf_counter() - start

    start = time.perf_counter()
    systems = vmtkscripts.vmtkBifurcationReferenceSystems()
    systems.Centerlines = branches.Centerlines
    systems.Execute()
    vectors = vmtkscripts.vmtkBifurcationVectors()
    vectors.Centerlines = branches.Centerlines
    vectors.ReferenceSystems = systems.ReferenceSystems
    vectors.Execute()
    seconds["bifurcation_vectors"] = time.perf_counter() - start
    peak = meter.growth()

    merged = merge.Centerlines
    ids, offsets = [], [0]
    for c in range(merged.GetNumberOfCells()):
        cell = merged.GetCell(c).GetPointIds()
        ids += [cell.GetId(k) for k in range(cell.GetNumberOfIds())]
        offsets.append(len(ids))
    bv = vectors.BifurcationVectors
    bv_points = np.array([bv.GetPoint(k) for k in range(bv.GetNumberOfPoints())]).reshape(-1, 3)
    bv_data = bv.GetPointData()
    empty = np.zeros((0,))

    def array(data, name):
        a = data.GetArray(name)
        return empty if a is None else vtk_to_numpy(a)

    np.savez(arrays_path, points=vtk_to_numpy(merged.GetPoints().GetData()).astype(np.float64),
             radius=vtk_to_numpy(merged.GetPointData().GetArray("MaximumInscribedSphereRadius")).astype(np.float64),
             line_ids=np.array(ids, dtype=np.int64), line_offsets=np.array(offsets, dtype=np.int64),
             line_groups=array(merged.GetCellData(), "GroupIds"),
             bv_points=bv_points, bv_vectors=array(bv_data, "BifurcationVectors").reshape(-1, 3),
             bv_orientation=array(bv_data, "BifurcationVectorsOrientation"),
             bv_groups=array(bv_data, "GroupIds"), bv_bifurcations=array(bv_data, "BifurcationGroupIds"))
    from importlib import metadata

    Path(result_path).write_text(json.dumps({
        "seconds": seconds, "seconds_total": sum(seconds.values()), "import_seconds": imports, "peak_bytes": peak,
        "surface_points": surface.GetNumberOfPoints(), "surface_triangles": surface.GetNumberOfCells(),
        "centerline_paths": raw.GetNumberOfCells(), "failed_paths": raw.GetNumberOfCells() - traced.GetNumberOfCells(),
        "centerline_points": centerlines.Centerlines.GetNumberOfPoints(),
        "versions": {"vmtk": metadata.version("vmtk"), "vtk": vtk.vtkVersion.GetVTKVersion()}}))


def _kimimaro_driver(mask_path: str, config_path: str, arrays_path: str, result_path: str) -> None:
    started = time.perf_counter()
    import kimimaro
    import numpy as np

    imports = time.perf_counter() - started
    config = json.loads(Path(config_path).read_text())
    data = np.load(mask_path)
    labels = (data != 0).astype(np.uint8).T  # x, y, z: a Fortran-ordered view, no copy
    meter = PeakMeter()
    start = time.perf_counter()
    skeletons = kimimaro.skeletonize(labels, anisotropy=tuple(config["spacing"]), progress=False,
                                     **config["params"])
    seconds = time.perf_counter() - start
    peak = meter.growth()
    skel = skeletons.get(1)
    if skel is None:
        vertices, radius, edges = np.zeros((0, 3)), np.zeros(0), np.zeros((0, 2), np.int64)
    else:
        vertices = np.asarray(skel.vertices, np.float64) + np.asarray(config["origin"])
        radius, edges = np.asarray(skel.radius, np.float64), np.asarray(skel.edges, np.int64)
    np.savez(arrays_path, vertices=vertices, radius=radius, edges=edges)
    from importlib import metadata

    Path(result_path).write_text(json.dumps({
        "seconds": {"skeletonize": seconds}, "seconds_total": seconds, "import_seconds": imports,
        "peak_bytes": peak, "input_bytes": int(labels.nbytes), "vertices": len(vertices),
        "versions": {"kimimaro": metadata.version("kimimaro")}}))


if __name__ == "__main__":
    drivers = {"vmtk": _vmtk_driver, "kimimaro": _kimimaro_driver}
    if sys.argv[1:] == ["setup"]:  # make (or check) both venvs and say what they hold
        for peer in PEERS:
            print(peer, json.dumps(info(peer)))
    elif len(sys.argv) > 1 and sys.argv[1] in drivers:
        drivers[sys.argv[1]](*sys.argv[2:])
    else:
        raise SystemExit(f"usage: python peers.py setup | {{{'|'.join(drivers)}}} ARGS "
                         "(a driver, run by the peer's venv)")
