"""Volume files: round trips of every format with anisotropic spacing and an oblique direction,
DICOM series, VTK's own reader for .vti, and bad files."""
import gzip
import json
import locale

import numpy as np
import pytest
import SimpleITK as sitk

import meshloom
from meshloom import io
from meshloom.image import Volume
from meshloom.io import read_dicom_series, read_volume, write_volume

SPACING = (0.7, 0.7, 1.25)


def oblique_direction():
    a, b = 0.4, -0.25
    rz = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
    rx = np.array([[1, 0, 0], [0, np.cos(b), -np.sin(b)], [0, np.sin(b), np.cos(b)]])
    return rz @ rx


def volume(dtype=np.float32, direction=None):
    rng = np.random.default_rng(3)
    data = (rng.random((6, 7, 8)) * 1000 - 200).astype(dtype)  # distinct sizes: an axis mix-up shows
    return Volume(data, SPACING, np.array([-40.5, 12.25, 3.0]), oblique_direction() if direction is None else direction)


def assert_same(back, vol, atol=1e-6):
    assert back.shape == vol.shape
    np.testing.assert_array_equal(back.data, vol.data)
    np.testing.assert_allclose(back.spacing, vol.spacing, atol=atol)
    np.testing.assert_allclose(back.origin, vol.origin, atol=atol * 100)
    np.testing.assert_allclose(back.direction, vol.direction, atol=atol)


@pytest.mark.parametrize("name", ["v.nii", "v.nii.gz", "v.nrrd", "v.nhdr", "v.mha", "v.mhd", "v.npy", "v.npz", "v.vti"])
@pytest.mark.parametrize("dtype", [np.float32, np.int16])
def test_round_trip_keeps_voxels_and_geometry(tmp_path, name, dtype):
    vol = volume(dtype)
    write_volume(tmp_path / name, vol)
    back = read_volume(tmp_path / name)
    assert back.data.dtype == np.dtype(dtype)
    # NIfTI keeps its transform in float32
    assert_same(back, vol, atol=1e-5 if name.startswith("v.nii") else 1e-12)
    # no temporary files are left beside the result
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]


@pytest.mark.parametrize("name", ["m.nrrd", "m.mha", "m.vti", "m.npz"])
def test_compressed_and_ascii_variants(tmp_path, name):
    vol = volume(np.uint8, direction=np.eye(3))
    write_volume(tmp_path / name, vol, compress=True, ascii=True)
    assert_same(read_volume(tmp_path / name), vol, atol=1e-12)


def test_header_and_data_pairs_point_at_the_real_data_file(tmp_path):
    write_volume(tmp_path / "pair.mhd", volume())
    header = (tmp_path / "pair.mhd").read_text()
    assert "ElementDataFile = pair.raw" in header
    assert (tmp_path / "pair.raw").exists()


def test_npy_sidecar_holds_the_geometry(tmp_path):
    vol = volume()
    write_volume(tmp_path / "a.npy", vol)
    meta = json.loads((tmp_path / "a.json").read_text())
    assert meta["spacing"] == list(SPACING)
    np.testing.assert_array_equal(np.load(tmp_path / "a.npy"), vol.data)


def test_vti_is_read_by_vtk_with_the_same_geometry(tmp_path):
    vtk = pytest.importorskip("vtk")
    from vtk.util.numpy_support import vtk_to_numpy

    vol = volume()
    write_volume(tmp_path / "v.vti", vol)
    reader = vtk.vtkXMLImageDataReader()
    reader.SetFileName(str(tmp_path / "v.vti"))
    reader.Update()
    image = reader.GetOutput()
    assert image.GetDimensions() == vol.size
    np.testing.assert_allclose(image.GetSpacing(), SPACING)
    np.testing.assert_allclose(image.GetOrigin(), vol.origin)
    direction = np.array([image.GetDirectionMatrix().GetElement(r, c) for r in range(3) for c in range(3)])
    np.testing.assert_allclose(direction.reshape(3, 3), vol.direction)
    point = [0.0, 0.0, 0.0]
    image.TransformIndexToPhysicalPoint(5, 2, 4, point)
    np.testing.assert_allclose(point, vol.index_to_physical(np.array([5.0, 2, 4])))
    values = vtk_to_numpy(image.GetPointData().GetScalars())
    np.testing.assert_array_equal(values.reshape(vol.shape), vol.data)


def test_vti_written_by_vtk_is_read(tmp_path):
    vtk = pytest.importorskip("vtk")
    from vtk.util.numpy_support import numpy_to_vtk

    vol = volume(direction=np.eye(3))
    image = vtk.vtkImageData()
    image.SetDimensions(*vol.size)
    image.SetSpacing(*vol.spacing)
    image.SetOrigin(*vol.origin)
    image.GetPointData().SetScalars(numpy_to_vtk(vol.data.reshape(-1), deep=True))
    writer = vtk.vtkXMLImageDataWriter()
    writer.SetFileName(str(tmp_path / "vtk.vti"))
    writer.SetInputData(image)
    writer.Write()  # appended raw, zlib-compressed by default
    assert_same(read_volume(tmp_path / "vtk.vti"), vol, atol=1e-12)


def write_dicom_series(folder, vol):
    """One .dcm file per slice with the tags a series reader needs (as SimpleITK's examples do)."""
    # GDCM's writer switches the process locale to "C" (ASCII), which would change Python's default
    # text encoding for every later test; put it back.
    saved = locale.setlocale(locale.LC_ALL)
    try:
        _write_dicom_slices(folder, vol)
    finally:
        locale.setlocale(locale.LC_ALL, saved)


def _write_dicom_slices(folder, vol):
    image = vol.to_sitk()
    writer = sitk.ImageFileWriter()
    writer.KeepOriginalImageUIDOn()
    d = vol.direction.reshape(-1)
    orientation = "\\".join(f"{v:.10f}" for v in (d[0], d[3], d[6], d[1], d[4], d[7]))
    series = "1.2.826.0.1.3680043.2.1125.1.4242"
    for k in range(vol.shape[0]):
        piece = image[:, :, k]
        for tag, value in (("0008|0060", "CT"), ("0020|000d", series + ".1"), ("0020|000e", series + ".2"),
                           ("0020|0037", orientation), ("0008|0008", "DERIVED\\SECONDARY"),
                           ("0020|0032", "\\".join(f"{v:.10f}" for v in image.TransformIndexToPhysicalPoint((0, 0, k)))),
                           ("0020|0013", str(k + 1)), ("0018|0050", str(vol.spacing[2])),
                           ("0008|0018", f"{series}.3.{k + 1}")):
            piece.SetMetaData(tag, value)
        writer.SetFileName(str(folder / f"slice{k:03d}.dcm"))
        writer.Execute(piece)


def test_dicom_series_keeps_spacing_origin_and_direction(tmp_path):
    vol = volume(np.int16)
    write_dicom_series(tmp_path, vol)
    for back in (read_dicom_series(tmp_path), read_volume(tmp_path), io.read_volume(tmp_path)):
        assert_same(back, vol, atol=1e-6)


def test_dicom_errors(tmp_path):
    with pytest.raises(meshloom.InputError, match="no DICOM series"):
        read_dicom_series(tmp_path)
    with pytest.raises(meshloom.InputError, match="DICOM folder not found"):
        read_dicom_series(tmp_path / "nope")
    write_dicom_series(tmp_path, volume(np.int16))
    with pytest.raises(meshloom.InputError, match="no DICOM series 'x'"):
        read_dicom_series(tmp_path, series_id="x")


# ------------------------------------------------------------------------------------- bad files

def test_missing_file_names_the_path(tmp_path):
    for name in ("none.nii.gz", "none.vti", "none.npy", "none.npz"):
        with pytest.raises(meshloom.InputError, match=f"not found: .*{name}"):
            read_volume(tmp_path / name)


def test_unknown_extension(tmp_path):
    (tmp_path / "v.xyz").write_text("x")
    with pytest.raises(meshloom.InputError, match="cannot tell the volume format"):
        read_volume(tmp_path / "v.xyz")
    with pytest.raises(meshloom.InputError, match="cannot tell the volume format"):
        write_volume(tmp_path / "v.png", volume())


@pytest.mark.parametrize("name", ["t.nii.gz", "t.nii", "t.nrrd", "t.mha", "t.npy", "t.npz", "t.vti"])
def test_truncated_files_are_input_errors(tmp_path, name):
    vol = volume()
    path = tmp_path / name
    write_volume(path, vol)
    raw = path.read_bytes()
    path.write_bytes(raw[: len(raw) * 2 // 3])
    with pytest.raises(meshloom.InputError, match=r"t\.(nii|nrrd|mha|npy|npz|vti)"):
        read_volume(path)


def test_truncated_nifti_gzip_stream(tmp_path):
    # a valid .nii.gz cut inside its compressed stream: the header still reads, the voxels do not
    path = tmp_path / "cut.nii.gz"
    write_volume(path, volume())
    whole = gzip.decompress(path.read_bytes())
    path.write_bytes(gzip.compress(whole)[:-200])
    with pytest.raises(meshloom.InputError, match="corrupt or truncated"):
        read_volume(path)


def test_garbage_is_an_input_error(tmp_path):
    for name in ("g.nii.gz", "g.mha", "g.vti", "g.npz"):
        (tmp_path / name).write_bytes(b"this is not an image at all" * 10)
        with pytest.raises(meshloom.InputError):
            read_volume(tmp_path / name)


def test_volume_too_large_for_memory_is_refused_from_the_header(tmp_path):
    vol = volume()
    for name in ("big.nii.gz", "big.nrrd", "big.npy", "big.npz", "big.vti"):
        write_volume(tmp_path / name, vol)
        with pytest.raises(meshloom.InputError, match=r"needs 1\.3 KiB of memory, more than the limit of 1000 bytes"):
            read_volume(tmp_path / name, max_bytes=1000)
        assert read_volume(tmp_path / name, max_bytes=vol.nbytes).shape == vol.shape


def test_npy_without_sidecar_and_bad_npz(tmp_path):
    np.save(tmp_path / "bare.npy", np.zeros((2, 3, 4)))
    with pytest.raises(meshloom.InputError, match="sidecar bare.json is missing"):
        read_volume(tmp_path / "bare.npy")
    np.savez(tmp_path / "other.npz", x=np.zeros(3))
    with pytest.raises(meshloom.InputError, match="holds data, spacing"):
        read_volume(tmp_path / "other.npz")
    np.savez(tmp_path / "flat.npz", data=np.zeros((3, 4)), spacing=np.ones(3))
    with pytest.raises(meshloom.InputError, match="flat.npz: volume data must be 3-D"):
        read_volume(tmp_path / "flat.npz")


def test_2d_and_4d_files_are_refused(tmp_path):
    sitk.WriteImage(sitk.Image(5, 6, sitk.sitkFloat32), str(tmp_path / "flat.nii"))
    with pytest.raises(meshloom.InputError, match="3-D volume is needed, the file holds a 2-D image"):
        read_volume(tmp_path / "flat.nii")
    sitk.WriteImage(sitk.Image([3, 4, 5, 2], sitk.sitkFloat32), str(tmp_path / "time.nii"))
    with pytest.raises(meshloom.InputError, match="4-D image"):
        read_volume(tmp_path / "time.nii")
    sitk.WriteImage(sitk.Image([3, 4, 5, 1], sitk.sitkFloat32), str(tmp_path / "one.nii"))
    assert read_volume(tmp_path / "one.nii").size == (3, 4, 5)  # one time point is a 3-D volume


def test_writing_into_a_missing_folder_or_a_non_volume(tmp_path):
    with pytest.raises(meshloom.InputError, match="does not exist"):
        write_volume(tmp_path / "no" / "v.nii.gz", volume())
    with pytest.raises(meshloom.InputError, match="expected a Volume"):
        write_volume(tmp_path / "v.nii.gz", np.zeros((2, 2, 2)))


def test_failed_write_keeps_the_old_file(tmp_path, monkeypatch):
    path = tmp_path / "keep.nii.gz"
    write_volume(path, volume())
    before = path.read_bytes()

    def broken(self, image):
        raise RuntimeError("disk full")

    monkeypatch.setattr(sitk.ImageFileWriter, "Execute", broken)
    with pytest.raises(meshloom.InputError, match="disk full"):
        write_volume(path, volume(np.int16))
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["keep.nii.gz"]
