"""A sweep resumes: complete points are kept, a file cut short is run again, SIGTERM stops every
running point (its file says interrupted) and the next sweep continues it from its checkpoint
(the demo scene, a few seconds a point)."""
import json
import logging
import signal
import subprocess
import sys
import time

import pytest

from helpers import ROOT
from lmpdem import read_results
from lmpdem.run.reader import checkpoint_of
from lmpdem.studies import custom, tasks
from lmpdem.studies import sweep

pytestmark = pytest.mark.slow

DEMO = str(ROOT / "lmpdem" / "presets" / "demo_compression_2d.toml")
SETS = ("loading.final_strain=0.001", "loading.stop_fraction=0")


def test_complete_points_are_kept_and_a_cut_file_is_run_again(tmp_path, caplog):
    caplog.set_level(logging.INFO, logger="lmpdem")
    todo = tasks(custom(DEMO, "model.damping=0.08,0.1", SETS), tmp_path)
    assert set(sweep.run(todo, jobs=2).values()) == {"complete"}
    lines = caplog.messages
    assert lines[0] == "0 of 2 runs complete already; 2 to run, 2 at a time"
    kept = todo[0].path.stat().st_mtime_ns
    todo[1].path.write_bytes(todo[1].path.read_bytes()[:1000])      # a kill during a write
    assert todo[1].state() == "incomplete"
    caplog.clear()
    assert set(sweep.run(todo, jobs=2).values()) == {"complete"}
    lines = caplog.messages
    assert lines[0].startswith("1 of 2 runs complete already; 1 to run")
    assert todo[0].path.stat().st_mtime_ns == kept
    assert read_results(todo[1].path).attrs["status"] == "finished"
    assert todo[1].command(ROOT).startswith("lmpdem run lmpdem/presets/demo_compression_2d.toml -o ")


def test_sigterm_interrupts_the_sweep_and_the_next_one_resumes(tmp_path):
    sets = ("loading.final_strain=0.004", "loading.stop_fraction=0", "output.checkpoint_every=2000")
    args = [sys.executable, "-m", "lmpdem.cli", "study", DEMO, "--vary", "model.damping=0.08",
            "-o", str(tmp_path), "--jobs", "1", *(x for s in sets for x in ("--set", s))]
    (task,) = tasks(custom(DEMO, "model.damping=0.08", sets), tmp_path)
    proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 120
    while time.time() < deadline and not (task.path.is_file() and _checkpoint(task.path)):
        time.sleep(0.1)
    proc.send_signal(signal.SIGTERM)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert read_results(task.path).attrs["status"] == "interrupted"
    assert task.state() == "resumable"
    done = subprocess.run(args, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert "(resumed)" in done.stderr and read_results(task.path).attrs["complete"]
    report = json.loads((tmp_path / "vary-model.damping.json").read_text())
    assert report["points"][0]["stats"]["n"] == 1


def _checkpoint(path):
    try:
        return checkpoint_of(path)
    except Exception:       # the file is being created
        return None
