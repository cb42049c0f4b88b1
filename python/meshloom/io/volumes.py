"""Volume files: NIfTI (.nii, .nii.gz), NRRD (.nrrd, .nhdr), MetaImage (.mha, .mhd) and DICOM series
through SimpleITK; numpy (.npy + a .json sidecar, or .npz) and VTK XML image data (.vti) here.

Spacing, origin and direction survive every format (.vti included: VTK 9 keeps a Direction).
``read_volume`` estimates the voxel bytes from the header first and refuses a volume larger than
``max_bytes`` (default: half of the memory available now, since reading holds two copies for a
moment). Writes go to a temporary name in the target folder and are renamed at the end. Every
problem with a file raises ``meshloom.InputError`` naming the path.
"""
from __future__ import annotations

import contextlib
import gzip
import json
import os
import secrets
import shutil
import zipfile
import zlib
from pathlib import Path
from xml.etree import ElementTree as ET

import numpy as np

from .._core import InputError
from ..files import atomic_write, read_bytes
from ..image.volume import Volume
from ._vtk_xml import VTK_TYPES, ArrayReader, data_array, parse_vtk_xml, read_extent, write_xml

__all__ = ["read_volume", "write_volume", "read_dicom_series", "volume_format", "available_memory",
           "VOLUME_EXTENSIONS"]

_SITK = {".nii": "nifti", ".nii.gz": "nifti", ".nrrd": "nrrd", ".nhdr": "nrrd", ".mha": "metaimage",
         ".mhd": "metaimage"}
VOLUME_EXTENSIONS = tuple(_SITK) + (".npy", ".npz", ".vti")


def volume_format(path) -> str:
    """The extension that decides the format of ``path`` (".nii.gz", ".vti", ...); InputError for
    an unknown one."""
    name = Path(path).name.lower()
    for ext in sorted(VOLUME_EXTENSIONS, key=len, reverse=True):
        if name.endswith(ext):
            return ext
    raise InputError(f"cannot tell the volume format of {path} from its extension (known: "
                     f"{', '.join(VOLUME_EXTENSIONS)}, or a DICOM folder)")


def available_memory() -> int:
    """Bytes of memory available now (MemAvailable on Linux; free physical pages elsewhere)."""
    with contextlib.suppress(OSError, ValueError):
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemAvailable:"):
                return int(line.split()[1]) * 1024
    with contextlib.suppress(AttributeError, ValueError, OSError):
        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    return 2**34


def _check_size(nbytes: int, max_bytes, path) -> None:
    limit = available_memory() // 2 if max_bytes is None else int(max_bytes)
    if nbytes > limit:
        raise InputError(f"{path}: the volume needs {_human(nbytes)} of memory, more than the limit of "
                         f"{_human(limit)} (max_bytes; default half of the available memory)")


def _human(nbytes: int) -> str:
    for unit in ("bytes", "KiB", "MiB", "GiB", "TiB"):
        if nbytes < 1024 or unit == "TiB":
            return f"{nbytes:.0f} {unit}" if unit == "bytes" else f"{nbytes:.1f} {unit}"
        nbytes /= 1024


def _existing(path, what: str = "volume") -> Path:
    path = Path(path)
    if not path.exists():
        raise InputError(f"{what} file not found: {path}")
    return path


# --------------------------------------------------------------------------------------- reading

def read_volume(path, max_bytes: int | None = None) -> Volume:
    """The volume in ``path`` (a file of one of VOLUME_EXTENSIONS, or a folder holding one DICOM
    series). Refuses volumes needing more than ``max_bytes`` (default: half the available memory)."""
    path = Path(path)
    if path.is_dir():
        return read_dicom_series(path, max_bytes=max_bytes)
    ext = volume_format(path)
    _existing(path)
    if ext in _SITK:
        return _read_sitk(path, max_bytes)
    return {".npy": _read_npy, ".npz": _read_npz, ".vti": _read_vti}[ext](path, max_bytes)


def _sitk_error(path, exc: Exception) -> InputError:
    # ITK messages run over several lines with source locations; keep the part a person can act on.
    lines = [ln.strip() for ln in str(exc).splitlines() if ln.strip()]
    useful = [ln for ln in lines if not ln.startswith(("sitk::ERROR", "/", "itk::ERROR")) and "Location" not in ln]
    detail = (useful or lines or ["unknown error"])[-1]
    if detail.lower().startswith("description:"):
        detail = detail.split(":", 1)[1].strip()
    return InputError(f"cannot read {path}: corrupt or truncated, or not a volume file ({detail})")


_SITK_BYTES = None


def _sitk_component_bytes(pixel_id: int) -> int:
    import SimpleITK as sitk

    global _SITK_BYTES
    if _SITK_BYTES is None:
        table = {}
        for names, size in ((("UInt8", "Int8"), 1), (("UInt16", "Int16"), 2), (("UInt32", "Int32", "Float32"), 4),
                            (("UInt64", "Int64", "Float64"), 8), (("ComplexFloat32",), 8), (("ComplexFloat64",), 16)):
            for name in names:
                for prefix in ("sitk", "sitkVector"):
                    if hasattr(sitk, prefix + name):
                        table[getattr(sitk, prefix + name)] = size
        _SITK_BYTES = table
    return _SITK_BYTES.get(pixel_id, 8)


def _check_gzip(path: Path) -> None:
    """ITK reads a truncated .gz stream without complaint (the missing voxels come back as
    zeros), so the stream is decompressed once here, in chunks, to find its end."""
    try:
        with gzip.open(path, "rb") as fh:
            while fh.read(1 << 24):
                pass
    except (EOFError, OSError, zlib.error) as exc:
        raise InputError(f"cannot read {path}: corrupt or truncated gzip stream ({exc})") from None


def _check_nifti_length(path: Path, nbytes: int) -> None:
    """ITK fills a short uncompressed .nii with zeros; the header's vox_offset tells where the
    voxels start, so the file must be at least vox_offset + nbytes long."""
    with open(path, "rb") as fh:
        head = fh.read(176)
    for order in "<>":
        size = int(np.frombuffer(head[:4], order + "i4")[0]) if len(head) >= 4 else 0
        if size == 348 and len(head) >= 112:
            offset = int(np.frombuffer(head[108:112], order + "f4")[0])
            break
        if size == 540 and len(head) >= 176:
            offset = int(np.frombuffer(head[168:176], order + "i8")[0])
            break
    else:
        return  # not a header we know; ITK has read it, so leave it to ITK
    have = path.stat().st_size
    if have < offset + nbytes:
        raise InputError(f"cannot read {path}: corrupt or truncated (the header promises {offset + nbytes} bytes, "
                         f"the file has {have})")


def _read_sitk(path: Path, max_bytes, reader=None) -> Volume:
    import SimpleITK as sitk

    if path.name.lower().endswith(".gz"):
        _check_gzip(path)
    if reader is None:
        reader = sitk.ImageFileReader()
        reader.SetFileName(str(path))
        try:
            reader.ReadImageInformation()
        except RuntimeError as exc:
            raise _sitk_error(path, exc) from None
        size, dim = reader.GetSize(), reader.GetDimension()
        ncomp, pixel = reader.GetNumberOfComponents(), reader.GetPixelID()
        _check_header(path, size, dim, ncomp)
        nbytes = int(np.prod(size)) * ncomp * _sitk_component_bytes(pixel)
        _check_size(nbytes, max_bytes, path)
        if path.name.lower().endswith(".nii"):
            _check_nifti_length(path, nbytes)
    try:
        image = reader.Execute()
    except RuntimeError as exc:
        raise _sitk_error(path, exc) from None
    if image.GetDimension() == 4 and image.GetSize()[3] == 1:
        image = image[:, :, :, 0]
    try:
        return Volume.from_sitk(image)
    except InputError as exc:
        raise InputError(f"{path}: {exc}") from None


def _check_header(path, size, dim: int, ncomp: int) -> None:
    if dim == 4 and size[3] == 1:
        return  # a 4-D file with one time point is a 3-D volume
    if dim != 3:
        raise InputError(f"{path}: a 3-D volume is needed, the file holds a {dim}-D image of size {tuple(size)}")
    if ncomp != 1:
        raise InputError(f"{path}: a scalar volume is needed, the file has {ncomp} components per voxel")


def read_dicom_series(folder, series_id: str | None = None, max_bytes: int | None = None) -> Volume:
    """The DICOM series in ``folder`` (slices sorted by position by SimpleITK/GDCM); ``series_id``
    picks one when the folder holds several."""
    import SimpleITK as sitk

    folder = Path(folder)
    if not folder.is_dir():
        raise InputError(f"DICOM folder not found: {folder}")
    ids = list(sitk.ImageSeriesReader.GetGDCMSeriesIDs(str(folder)))
    if not ids:
        raise InputError(f"{folder}: no DICOM series found")
    if series_id is None:
        if len(ids) > 1:
            raise InputError(f"{folder} holds {len(ids)} DICOM series ({', '.join(ids)}); pass series_id=")
        series_id = ids[0]
    elif series_id not in ids:
        raise InputError(f"{folder}: no DICOM series {series_id!r} (found {', '.join(ids)})")
    files = list(sitk.ImageSeriesReader.GetGDCMSeriesFileNames(str(folder), series_id))
    first = sitk.ImageFileReader()
    first.SetFileName(files[0])
    try:
        first.ReadImageInformation()
    except RuntimeError as exc:
        raise _sitk_error(files[0], exc) from None
    size = first.GetSize()
    _check_size(int(size[0] * size[1] * len(files)) * first.GetNumberOfComponents()
                * _sitk_component_bytes(first.GetPixelID()), max_bytes, folder)
    reader = sitk.ImageSeriesReader()
    reader.SetFileNames(files)
    return _read_sitk(folder, max_bytes, reader=reader)


def _geometry(meta: dict, path) -> dict:
    try:
        return {"spacing": meta["spacing"], "origin": meta.get("origin", [0.0, 0.0, 0.0]),
                "direction": meta.get("direction", np.eye(3).tolist())}
    except (KeyError, TypeError):
        raise InputError(f"{path}: the geometry needs at least 'spacing' (mm), found {sorted(meta)}") from None


def _sidecar(path: Path) -> Path:
    return path.with_suffix(".json")


def _npy_header(fh, path):
    try:
        version = np.lib.format.read_magic(fh)
        if version == (1, 0):
            return np.lib.format.read_array_header_1_0(fh)
        return np.lib.format.read_array_header_2_0(fh)
    except (ValueError, OSError) as exc:
        raise InputError(f"cannot read {path}: not a valid .npy array ({exc})") from None


def _load_npy(fh, path, max_bytes, where):
    start = fh.tell()
    shape, _, dtype = _npy_header(fh, where)
    _check_size(int(np.prod(shape)) * dtype.itemsize, max_bytes, where)
    fh.seek(start)
    try:
        return np.lib.format.read_array(fh, allow_pickle=False)
    except (ValueError, OSError, EOFError) as exc:
        raise InputError(f"cannot read {where}: corrupt or truncated array ({exc})") from None


def _read_npy(path: Path, max_bytes) -> Volume:
    sidecar = _sidecar(path)
    if not sidecar.exists():
        raise InputError(f"{path}: the geometry sidecar {sidecar.name} is missing (a .npy file alone has no "
                         "spacing; write it with write_volume, or build Volume(np.load(path), spacing=...) "
                         "yourself)")
    try:
        meta = json.loads(read_bytes(sidecar, "volume geometry"))
    except ValueError as exc:
        raise InputError(f"{sidecar}: not valid JSON ({exc})") from None
    with open(path, "rb") as fh:
        data = _load_npy(fh, path, max_bytes, path)
    return _volume(data, _geometry(meta if isinstance(meta, dict) else {}, sidecar), path)


def _read_npz(path: Path, max_bytes) -> Volume:
    try:
        archive = zipfile.ZipFile(path)
    except (zipfile.BadZipFile, OSError) as exc:
        raise InputError(f"cannot read {path}: corrupt or truncated .npz ({exc})") from None
    with archive:
        names = set(archive.namelist())
        if "data.npy" not in names or "spacing.npy" not in names:
            raise InputError(f"{path}: a volume .npz holds data, spacing, origin and direction; found "
                             f"{sorted(n[:-4] for n in names)}")
        arrays = {}
        try:
            for name in ("data", "spacing", "origin", "direction"):
                if f"{name}.npy" in names:
                    with archive.open(f"{name}.npy") as fh:
                        arrays[name] = _load_npy(fh, path, max_bytes, f"{path} ({name})")
        except (zipfile.BadZipFile, EOFError, OSError, ValueError) as exc:
            if isinstance(exc, InputError):
                raise
            raise InputError(f"cannot read {path}: corrupt or truncated .npz ({exc})") from None
    data = arrays.pop("data")
    return _volume(data, _geometry(arrays, path), path)


def _volume(data, geometry: dict, path) -> Volume:
    try:
        return Volume(data, **geometry)
    except InputError as exc:
        raise InputError(f"{path}: {exc}") from None


def _floats(text, count: int, what: str, path) -> np.ndarray:
    try:
        values = np.array((text or "").split(), dtype=np.float64)
    except ValueError:
        values = np.zeros(0)
    if values.size != count:
        raise InputError(f"{path}: bad {what} {text!r}; expected {count} numbers")
    return values


def _read_vti(path: Path, max_bytes) -> Volume:
    raw = read_bytes(path, "VTK image")
    root, appended = parse_vtk_xml(raw, path)
    if root.get("type") != "ImageData":
        raise InputError(f"{path}: not a VTK ImageData file (type={root.get('type')!r})")
    image = root.find("ImageData")
    pieces = [] if image is None else image.findall("Piece")
    if len(pieces) != 1:
        raise InputError(f"{path}: expected one Piece, found {len(pieces)}")
    extent = read_extent(pieces[0].get("Extent") or image.get("WholeExtent"), path)
    size = tuple(extent[2 * a + 1] - extent[2 * a] + 1 for a in range(3))
    spacing = _floats(image.get("Spacing", "1 1 1"), 3, "Spacing", path)
    origin = _floats(image.get("Origin", "0 0 0"), 3, "Origin", path)
    direction = _floats(image.get("Direction", "1 0 0 0 1 0 0 0 1"), 9, "Direction", path).reshape(3, 3)
    arrays = pieces[0].findall("PointData/DataArray")
    if not arrays:
        raise InputError(f"{path}: the Piece has no point data (voxel values)")
    scalars = pieces[0].find("PointData").get("Scalars")
    element = next((a for a in arrays if a.get("Name") == scalars), arrays[0])
    ncomp = int(element.get("NumberOfComponents", "1") or 1)
    if ncomp != 1:
        raise InputError(f"{path}: a scalar volume is needed, array '{element.get('Name')}' has {ncomp} components")
    reader = ArrayReader(root, appended, path)
    itemsize = np.dtype(VTK_TYPES.get(element.get("type"), "f8")).itemsize
    _check_size(int(np.prod(size)) * itemsize, max_bytes, path)
    values = reader.read(element, int(np.prod(size)))
    # VTK runs i fastest, so the flat values are already data[k, j, i] in C order.
    data = values.reshape(size[::-1]).astype(values.dtype.newbyteorder("="))
    # The extent may start off zero: voxel (i0, j0, k0) is the first one stored.
    offset = np.array(extent[0::2], dtype=np.float64)
    origin = origin + direction @ (spacing * offset)
    return _volume(data, {"spacing": spacing, "origin": origin, "direction": direction}, path)


# --------------------------------------------------------------------------------------- writing

def write_volume(path, volume: Volume, compress: bool = False, ascii: bool = False) -> Path:
    """Write ``volume`` in the format of ``path``'s extension (.nii.gz is always compressed;
    ``compress`` asks the other SimpleITK formats and .npz to compress too; ``ascii`` writes .vti
    as text instead of base64). Returns the path written."""
    if not isinstance(volume, Volume):
        raise InputError(f"expected a Volume, got {type(volume).__name__}")
    path = Path(path)
    ext = volume_format(path)
    if not path.parent.is_dir():
        raise InputError(f"cannot write {path}: folder {path.parent} does not exist")
    if ext in _SITK:
        _write_sitk(path, volume, compress)
    elif ext == ".npy":
        _write_npy(path, volume)
    elif ext == ".npz":
        with atomic_write(path) as fh:
            save = np.savez_compressed if compress else np.savez
            save(fh, data=volume.data, spacing=np.asarray(volume.spacing), origin=volume.origin,
                 direction=volume.direction)
    else:
        _write_vti(path, volume, ascii)
    return path


def _write_sitk(path: Path, volume: Volume, compress: bool) -> None:
    import SimpleITK as sitk

    # A header + data pair (.mhd/.raw, .nhdr/.raw) names its data file inside the header, so the
    # pair is written under the real names in a temporary folder beside the target, and moved
    # out data first, header last.
    tmp = path.parent / f".{path.name}.{secrets.token_hex(4)}.tmp"
    try:
        tmp.mkdir()
    except OSError as exc:
        raise InputError(f"cannot write {path}: {exc.strerror or exc}") from None
    try:
        writer = sitk.ImageFileWriter()
        writer.SetFileName(str(tmp / path.name))
        writer.SetUseCompression(bool(compress) or path.name.lower().endswith(".gz"))
        try:
            writer.Execute(volume.to_sitk())
        except RuntimeError as exc:
            raise InputError(f"cannot write {path}: {str(exc).strip().splitlines()[-1]}") from None
        written = sorted(tmp.iterdir(), key=lambda p: p.name == path.name)
        for item in written:
            os.replace(item, path.parent / item.name)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def _write_npy(path: Path, volume: Volume) -> None:
    with atomic_write(path) as fh:
        np.save(fh, np.ascontiguousarray(volume.data), allow_pickle=False)
    meta = {"spacing": list(volume.spacing), "origin": volume.origin.tolist(), "direction": volume.direction.tolist(),
            "axes": "data[k, j, i]; index (i, j, k); x = origin + direction @ (spacing * (i, j, k)), mm"}
    with atomic_write(_sidecar(path), binary=False) as fh:
        json.dump(meta, fh, indent=2)
        fh.write("\n")


def _write_vti(path: Path, volume: Volume, ascii: bool) -> None:
    ni, nj, nk = volume.size
    extent = f"0 {ni - 1} 0 {nj - 1} 0 {nk - 1}"
    fmt = lambda values: " ".join(repr(float(v)) for v in values)  # noqa: E731  (exact round trip)
    root = ET.Element("VTKFile", type="ImageData", version="1.0", byte_order="LittleEndian", header_type="UInt64")
    image = ET.SubElement(root, "ImageData", WholeExtent=extent, Origin=fmt(volume.origin),
                          Spacing=fmt(volume.spacing), Direction=fmt(volume.direction.reshape(-1)))
    piece = ET.SubElement(image, "Piece", Extent=extent)
    point_data = ET.SubElement(piece, "PointData", Scalars="values")
    data = volume.data.astype(np.uint8) if volume.data.dtype == np.bool_ else volume.data
    # C order of data[k, j, i] runs i fastest, VTK's point order.
    values = np.ascontiguousarray(data, dtype=data.dtype.newbyteorder("<")).reshape(-1)
    data_array(point_data, "values", values, ascii)
    ET.SubElement(piece, "CellData")
    write_xml(path, root)
