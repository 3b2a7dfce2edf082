"""The run folder: made and marked by lmpdem, refused when it is anything else, one lock per
results file, and only lmpdem's own files cleared."""
import os

import pytest

from lmpdem.errors import ParameterError
from lmpdem.run.folder import LOCK, MARKER, RunFolder


def test_made_marked_locked_and_removed_when_nothing_was_written(tmp_path):
    out = tmp_path / "sub" / "r.h5"
    with RunFolder(out) as f:
        assert f.path == tmp_path / "sub" / "r.run" and (f.path / MARKER).is_file()
        with pytest.raises(ParameterError, match=rf"another lmpdem run \(pid {os.getpid()}\) is writing"):
            RunFolder(out).open()
    assert not f.path.exists()          # made by this call, nothing of a run in it
    with RunFolder(out) as f:
        (f.path / "breaks.log").write_text("1 2 3\n")
    assert (f.path / "breaks.log").is_file()    # a run's file: the folder stays
    RunFolder(out).open().close()               # marked: adopted again


def test_a_folder_lmpdem_did_not_make_is_never_touched(tmp_path):
    thesis = tmp_path / "thesis.run"
    thesis.mkdir()
    (thesis / "chapter1.tex").write_text("x")
    with pytest.raises(ParameterError, match="not made by lmpdem"):
        RunFolder(tmp_path / "thesis.h5").open()
    assert (thesis / "chapter1.tex").read_text() == "x" and not (thesis / MARKER).exists()
    empty = tmp_path / "empty.run"
    empty.mkdir()
    RunFolder(tmp_path / "empty.h5").open().close()   # an empty folder is adopted
    assert (empty / MARKER).is_file()


@pytest.mark.parametrize("kind", ["symlink", "file", "world-writable"])
def test_links_files_and_open_folders_are_refused(tmp_path, kind):
    target = tmp_path / "elsewhere"
    target.mkdir()
    path = tmp_path / "r.run"
    if kind == "symlink":
        path.symlink_to(target)
    elif kind == "file":
        path.write_text("")
    else:
        path.mkdir()
        path.chmod(0o777)
    with pytest.raises(ParameterError, match="symbolic link|not a folder|anyone can write"):
        RunFolder(tmp_path / "r.h5").open()
    assert list(target.iterdir()) == []


def test_clear_removes_only_lmpdem_files(tmp_path):
    with RunFolder(tmp_path / "r.h5") as f:
        for name in ("breaks.log", "checkpoint.a.restart", "dump.lammpstrj", "notes.txt"):
            (f.path / name).write_text("x")
        (f.path / "lmpdemplugin.so").symlink_to(tmp_path / "victim")
        f.clear()
        assert sorted(p.name for p in f.path.iterdir()) == sorted([MARKER, LOCK, "notes.txt"])


def test_a_folder_of_an_older_lmpdem_without_marker_is_adopted(tmp_path):
    old = tmp_path / "r.run"
    old.mkdir()
    for name in ("breaks.log", "scene.data", "lmpdemplugin.so", "checkpoint.a.restart"):
        (old / name).write_text("x")
    with RunFolder(tmp_path / "r.h5") as f:
        f.clear()
        assert sorted(p.name for p in f.path.iterdir()) == sorted([MARKER, LOCK])
