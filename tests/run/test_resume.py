"""Checkpoint and resume: a run killed with SIGKILL at a random moment and resumed with
`lmpdem run --resume` gives the uninterrupted run's curves, energies and break log bit for bit,
no output step lost or repeated."""
import json
import os
import random
import signal
import subprocess
import sys
import time

import h5py
import numpy as np

from helpers import ROOT
from lmpdem import read_results

SCENE = ROOT / "lmpdem" / "presets" / "demo_compression_2d.toml"
SETS = ["--set", "output.progress=false", "--set", "output.checkpoint_every=2000"]


def lmpdem(*args, **kw):
    return subprocess.run([sys.executable, "-m", "lmpdem.cli", *map(str, args)], capture_output=True,
                          text=True, **kw)


def checkpoint_step(path):
    try:
        with h5py.File(path, "r", locking=False) as f:
            cp = f.attrs.get("checkpoint")
            return json.loads(cp)["step"] if cp else None
    except (OSError, KeyError):
        return None


def kill_after_checkpoint(path, at_least):
    p = subprocess.Popen([sys.executable, "-m", "lmpdem.cli", "run", SCENE, "-o", path, *SETS],
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    while p.poll() is None:
        step = checkpoint_step(path)
        if step is not None and step >= at_least:
            time.sleep(random.uniform(0.0, 0.3))     # somewhere between two checkpoints
            os.kill(p.pid, signal.SIGKILL)
            break
        time.sleep(0.02)
    p.wait()
    assert p.returncode == -signal.SIGKILL, "the run ended before it could be killed"


def test_a_killed_run_resumes_bit_for_bit(tmp_path):
    full, part = tmp_path / "full.h5", tmp_path / "part.h5"
    out = lmpdem("run", SCENE, "-o", full, *SETS)
    assert out.returncode == 0, out.stderr
    seed = random.randrange(1000)
    random.seed(seed)
    kill_after_checkpoint(part, random.choice([2009, 6027, 10045, 14063]))
    killed = read_results(part)
    assert killed.attrs.get("status") is None       # no final record: killed
    assert lmpdem("summary", part).returncode == 3
    out = lmpdem("run", part, "--resume")
    assert out.returncode == 0, (seed, out.stderr)
    a, b = read_results(full), read_results(part)
    assert b.attrs["status"] == "stopped" and b.attrs["resumed_from_step"] > 0
    assert np.array_equal(a.series["step"], b.series["step"]), seed   # nothing lost or repeated
    for key in ("strain", "stress", "W", "E_elastic", "D_damping", "D_broken", "balance_error",
                "lateral_strain", "n_contacts", "coordination"):
        assert np.array_equal(a.series[key], b.series[key]), (seed, key)
    assert len(a.breaks) > 50 and np.array_equal(a.breaks, b.breaks), seed
    assert len(a.snapshots) == len(b.snapshots)
    for sa, sb in zip(a.snapshots, b.snapshots):
        assert np.array_equal(sa["x"], sb["x"]) and np.array_equal(sa["bonds"], sb["bonds"])
    log = (tmp_path / "part.run" / "breaks.log").read_text()
    assert log == (tmp_path / "full.run" / "breaks.log").read_text()


def test_resume_refuses_a_changed_scene_a_complete_run_and_a_file_without_checkpoint(tmp_path):
    path = tmp_path / "r.h5"
    out = lmpdem("run", SCENE, "-o", path, *SETS, "--set", "loading.final_strain=0.001")
    assert out.returncode == 0, out.stderr
    out = lmpdem("run", path, "--resume", "--set", "model.damping=0.1")
    assert out.returncode == 2 and "changed since this run started" in out.stderr
    out = lmpdem("run", path, "--resume")
    assert out.returncode == 2 and "its run is complete" in out.stderr
    bare = tmp_path / "bare.h5"
    out = lmpdem("run", SCENE, "-o", bare, "--set", "output.progress=false", "--set",
                 "loading.final_strain=0.001")
    assert out.returncode == 0, out.stderr
    out = lmpdem("run", bare, "--resume")
    assert out.returncode == 2 and "no checkpoint" in out.stderr
    out = lmpdem("run", tmp_path / "nothing.h5", "--resume")
    assert out.returncode == 2 and "no such results file" in out.stderr
