"""The results file survives its disk: a new file replaces an old one only once it holds
outputs, a full disk ends the run with the file readable up to its last output (then it
resumes from its checkpoint), and a block is never written into the last free bytes."""
import shutil
import subprocess
import sys

import numpy as np
import pytest

from helpers import ROOT
from lmpdem.errors import DiskFull
from lmpdem.run import results
from lmpdem.run.results import RESERVE, ResultsFile
from lmpdem.run.reader import read

SCENE = ROOT / "lmpdem" / "presets" / "demo_compression_2d.toml"
ROW = {"step": 0.0, "strain": 0.0, "stress": 0.0}


def test_a_new_file_takes_the_old_name_only_once_it_holds_rows(tmp_path):
    path = tmp_path / "r.h5"
    path.write_text("the old results")
    f = ResultsFile(path, {"lmpdem_version": "x"})
    assert path.read_text() == "the old results" and f.path != path
    f.record(ROW)
    f.write()
    assert f.path == path and path.read_bytes()[:8] == b"\x89HDF\r\n\x1a\n"
    f.finish({"status": "finished"})
    assert read(path).series["step"].tolist() == [0.0]
    kept = tmp_path / "k.h5"
    kept.write_text("kept")
    g = ResultsFile(kept, {"lmpdem_version": "x"})
    g.finish({"status": "failed"})       # ended before its first output: the old file stays
    assert kept.read_text() == "kept" and g.kept_old
    assert sorted(p.name for p in tmp_path.iterdir()) == ["k.h5", "r.h5"]


@pytest.mark.parametrize("free_at_end, rows", [(RESERVE + 1000, 600), (10_000, 300)])
def test_a_full_disk_keeps_what_was_flushed(tmp_path, monkeypatch, free_at_end, rows):
    """Fault-injected: the disk has room for the first block and then only the reserve; the
    rows held back go into the released reserve if they fit (else they are dropped, counted)."""
    ballast = tmp_path / "ballast"
    free = {"bytes": 100 * RESERVE}
    monkeypatch.setattr(results, "free_bytes", lambda path: free["bytes"])
    f = ResultsFile(tmp_path / "r.h5", {"lmpdem_version": "x"}, ballast=ballast)
    assert ballast.stat().st_size == RESERVE
    for k in range(300):
        f.record({**ROW, "step": float(k)})
    f.write()
    free["bytes"] = RESERVE + 1000          # the next block does not fit beside the reserve
    for k in range(300, 600):
        f.record({**ROW, "step": float(k)})
    with pytest.raises(DiskFull, match="lmpdem run .* --resume"):
        f.write()
    free["bytes"] = free_at_end
    f.finish({"status": "failed", "error_type": "DiskFull"})
    assert not ballast.exists()              # released for the final record
    r = read(tmp_path / "r.h5")
    assert r.series["step"].tolist() == [float(k) for k in range(rows)]
    assert r.attrs["status"] == "failed" and r.attrs.get("rows_dropped_disk_full", 0) == 600 - rows


def test_a_run_needs_room_for_its_reserve(tmp_path, monkeypatch):
    monkeypatch.setattr(results, "free_bytes", lambda path: RESERVE)
    with pytest.raises(DiskFull, match="kB free"):
        ResultsFile(tmp_path / "r.h5", {"lmpdem_version": "x"}, ballast=tmp_path / "b")
    assert not (tmp_path / "r.h5").exists()


def lmpdem(*args):
    return subprocess.run([sys.executable, "-m", "lmpdem.cli", *map(str, args)], capture_output=True,
                          text=True, timeout=600)


@pytest.fixture
def small_disk(tmp_path):
    """A 4 MB tmpfs (mounting needs root: CI runs as root; elsewhere the test says why it skips)."""
    mnt = tmp_path / "disk"
    mnt.mkdir()
    done = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=4m", "tmpfs", str(mnt)], capture_output=True)
    if done.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here ({done.stderr.decode().strip()}); the fault-injected "
                    "tests above cover the same code")
    yield mnt
    subprocess.run(["umount", str(mnt)], check=True)


def test_a_real_full_disk_fails_cleanly_and_resumes_bit_for_bit(small_disk, tmp_path):
    sets = ["--set", "output.progress=false", "--set", "output.checkpoint_every=3000"]
    fill = small_disk / "fill"
    fill.write_bytes(b"\0" * (shutil.disk_usage(small_disk).free - 1_500_000))
    path = small_disk / "g.h5"
    out = lmpdem("run", SCENE, "-o", path, *sets)
    assert out.returncode == 2 and "disk" in out.stderr and "internal error" not in out.stderr, out.stderr
    r = read(path)
    assert r.attrs["status"] == "failed" and r.attrs["error_type"] == "DiskFull"
    assert len(r.series["step"]) > 5 and "checkpoint" in r.attrs
    fill.unlink()
    out = lmpdem("run", path, "--resume")
    assert out.returncode == 0, out.stderr
    ref = tmp_path / "ref.h5"
    assert lmpdem("run", SCENE, "-o", ref, *sets).returncode == 0
    a, b = read(path), read(ref)
    assert np.array_equal(a.series["stress"], b.series["stress"]) and np.array_equal(a.breaks, b.breaks)
