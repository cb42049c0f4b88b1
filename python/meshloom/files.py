"""Files on disk, the same way everywhere in meshloom: a file read whole with an InputError that
names the path, and a file written to a temporary name beside the target and renamed only when
complete, so that a crash or a full disk never leaves a half-written file under the real name."""
from __future__ import annotations

import contextlib
import os
import secrets
from pathlib import Path

from ._core import InputError

__all__ = ["atomic_write", "read_bytes", "write_text"]


def read_bytes(path, what: str) -> bytes:
    """The whole file; InputError naming the path when it is missing or cannot be read."""
    path = Path(path)
    try:
        return path.read_bytes()
    except FileNotFoundError:
        raise InputError(f"{what} file not found: {path}") from None
    except IsADirectoryError:
        raise InputError(f"cannot read {what} file {path}: it is a folder") from None
    except OSError as exc:
        raise InputError(f"cannot read {what} file {path}: {exc.strerror or exc}") from None


@contextlib.contextmanager
def atomic_write(path, binary: bool = True):
    """Open a temporary file beside ``path``; rename it to ``path`` only when the block succeeds,
    so that a crash or a full disk never leaves a half-written file under the real name."""
    path = Path(path)
    folder = path.parent
    if not folder.is_dir():
        raise InputError(f"cannot write {path}: folder {folder} does not exist")
    tmp = folder / f".{path.name}.{secrets.token_hex(4)}.tmp"
    try:
        # os.open with mode 0o666 lets the umask decide the permissions, as open() would.
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0), 0o666)
    except OSError as exc:
        raise InputError(f"cannot write {path}: {exc.strerror or exc}") from None
    try:
        with os.fdopen(fd, "wb" if binary else "w", encoding=None if binary else "utf-8") as fh:
            yield fh
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def write_text(path, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` through atomic_write; returns the path."""
    with atomic_write(path, binary=False) as fh:
        fh.write(text)
    return Path(path)
