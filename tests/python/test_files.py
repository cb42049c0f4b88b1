"""Files written the same way everywhere (meshloom.files): whole or not at all, under the real name
only when complete; a missing folder or file is an InputError naming the path."""
import pytest

import meshloom
from meshloom.files import atomic_write, read_bytes, write_text


def test_write_text_writes_the_whole_text_and_leaves_no_temporary(tmp_path):
    path = write_text(tmp_path / "report.json", '{"a": 1}\n')
    assert path.read_text() == '{"a": 1}\n' and sorted(p.name for p in tmp_path.iterdir()) == ["report.json"]
    assert read_bytes(path, "report") == b'{"a": 1}\n'


def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path):
    path = write_text(tmp_path / "report.json", "old\n")
    with pytest.raises(RuntimeError):
        with atomic_write(path, binary=False) as fh:
            fh.write("half")
            raise RuntimeError("disk full")
    assert path.read_text() == "old\n" and sorted(p.name for p in tmp_path.iterdir()) == ["report.json"]


def test_missing_folders_and_files_are_input_errors(tmp_path):
    with pytest.raises(meshloom.InputError, match="does not exist"):
        write_text(tmp_path / "missing" / "report.json", "x")
    with pytest.raises(meshloom.InputError, match="not found"):
        read_bytes(tmp_path / "none.json", "report")
