"""write_atomic: whole files or nothing; links followed; devices written in place."""

import os

import pytest

from apacc.fileio import write_atomic


def test_writes_and_replaces(tmp_path):
    p = tmp_path / "out.txt"
    write_atomic(p, "one")
    write_atomic(p, b"two")
    assert p.read_bytes() == b"two"
    assert os.listdir(tmp_path) == ["out.txt"]


def test_symlink_target_is_replaced_and_link_kept(tmp_path):
    real, link = tmp_path / "real.txt", tmp_path / "link.txt"
    real.write_text("old")
    link.symlink_to(real)
    write_atomic(link, "new")
    assert link.is_symlink() and real.read_text() == "new"


def test_a_pipe_is_written_in_place(tmp_path):
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    reader = os.open(fifo, os.O_RDONLY | os.O_NONBLOCK)
    try:
        write_atomic(fifo, "through the pipe")
        assert os.read(reader, 100) == b"through the pipe"
        assert not (tmp_path / "fifo").is_file()
    finally:
        os.close(reader)


def test_failed_write_leaves_nothing(tmp_path):
    with pytest.raises(TypeError):
        write_atomic(tmp_path / "x.txt", 12345)  # type: ignore[arg-type]
    assert os.listdir(tmp_path) == []
