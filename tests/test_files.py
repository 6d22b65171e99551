"""Atomic writes: the whole file or none, with the mode any new file gets."""

import os

import pytest

from apbi_lite.files import write_atomic


def test_writes_the_whole_file_with_a_normal_mode(tmp_path):
    plain = tmp_path / "plain.txt"
    plain.write_text("x")
    path = write_atomic(tmp_path / "sub" / "out.txt", "hello")
    assert path.read_text() == "hello"
    assert os.stat(path).st_mode & 0o777 == os.stat(plain).st_mode & 0o777
    assert sorted(p.name for p in path.parent.iterdir()) == ["out.txt"]


def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path):
    target = tmp_path / "out.txt"
    target.write_text("old")
    with pytest.raises(TypeError):
        write_atomic(target, 12345)  # not bytes or text: fails while writing
    assert target.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["out.txt"]
