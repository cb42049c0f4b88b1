"""Properties of the compiled core as a Python user meets it: the GIL, both VTK builds, Ctrl-C.
(The README's examples run in test_docs.py, with the guide's.)"""
import threading

import numpy as np
import pytest

import meshloom
from meshloom import _core
from meshloom.examples import tfi as examples
from meshloom.structured import block_faces, tfi3d


def test_long_calls_release_the_gil():
    faces = block_faces(examples.curved_box(121, 121, 121).points)
    done = threading.Event()
    ticks = 0

    def work():
        tfi3d(**faces)
        done.set()

    thread = threading.Thread(target=work)
    thread.start()
    while not done.is_set():
        ticks += 1
    thread.join()
    # With the GIL held for the whole call this loop could not have run at all meanwhile.
    assert ticks > 1000


def test_debian_vtk_core_and_pypi_vtk_in_one_process():
    vtk = pytest.importorskip("vtkmodules.vtkCommonCore")
    n = 24
    x = np.linspace(-1, 1, n)
    f = np.sqrt(x[:, None, None] ** 2 + x[None, :, None] ** 2 + x[None, None, :] ** 2) - 0.6
    points, triangles = _core.image.contour_volume(f, [x[1] - x[0]] * 3, [-1.0] * 3, 0.0)
    assert len(triangles) > 100 and np.allclose(np.linalg.norm(points, axis=1), 0.6, atol=0.03)
    # The wheel's VTK works beside the Debian VTK the core links; only numpy crosses between them.
    array = vtk.vtkDoubleArray()
    for value in points[:, 0]:
        array.InsertNextValue(value)
    assert array.GetNumberOfTuples() == len(points)


def test_backends_are_reachable_from_python():
    tris = _core.surface.delaunay_2d(np.array([[0, 0], [1, 0], [0, 1], [1, 1], [0.5, 0.4]], float))
    assert tris.shape == (4, 3)
    pts, tets = _core.volume.tetrahedralize_box([0, 0, 0], [1, 1, 1], 0.05)
    assert tets.shape[1] == 4 and len(tets) >= 20
    with pytest.raises(meshloom.InputError, match="duplicates"):
        _core.surface.delaunay_2d(np.array([[0, 0], [1, 0], [0, 1], [1, 0]], float))


def test_ctrl_c_stops_a_long_call_cleanly():
    import signal
    import subprocess
    import sys
    import time

    script = (
        "import sys\n"
        "from meshloom.examples import tfi as examples\n"
        "from meshloom.structured import block_faces, tfi3d\n"
        "faces = block_faces(examples.curved_box(161, 161, 161).points)\n"
        "print('ready', flush=True)\n"
        "try:\n"
        "    while True:\n"
        "        tfi3d(**faces)\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted', flush=True)\n"
        "    sys.exit(7)\n")
    proc = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == "ready"
    time.sleep(0.5)  # well inside a tfi3d call
    proc.send_signal(signal.SIGINT)
    out, _ = proc.communicate(timeout=60)
    assert proc.returncode == 7 and "interrupted" in out
