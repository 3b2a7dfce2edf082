"""The Dask executor on a LocalCluster of two worker processes (one thread each): the quick
density study at V_I = 90 % (a compression and a tension point, seconds each) gives the local
executor's results files bit for bit; a point complete under one executor is kept by the other;
a worker killed during a run takes its run with it (no orphan) and the rerun finishes only what
is left; SIGTERM of the study stops its runs.  Then the flags' errors."""
import argparse
import json
import logging
import os
import signal
import socket
import subprocess
import sys
import time

import h5py
import numpy as np
import psutil
import pytest

from lmpdem.errors import ParameterError
from lmpdem.run.reader import checkpoint_of
from lmpdem.studies import executors, study, sweep, tasks

QUICK = ("study", "density", "--quick", "--values", "90")
#: for the kill: the runs cut to 0.04 % strain (tension: two thirds, compression a tenth of its
#: steps), a checkpoint every 500 steps
SHORT = ("loading.final_strain=0.0004", "output.checkpoint_every=500")
#: what differs between two local runs of the same point in the same folder (measured: the
#: same command run twice): when the file was made, the wall times, and whether the packing
#: came from the cache (a key of the attribute specimen_stats); nothing else is left out
VARYING = {"/created", "/wall_time_s", "series/wall_time"}
VARYING_STATS = {"packing_cached"}


@pytest.fixture(scope="module")
def cluster():
    from distributed import Client, LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None) as c, Client(c) as client:
        c.client = client
        yield c


def lmpdem(folder, *more, wait=True):
    args = [sys.executable, "-m", "lmpdem.cli", *QUICK, "-o", str(folder), *more]
    if wait:
        return subprocess.run(args, capture_output=True, text=True, timeout=300)
    return subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def todo(folder, *sets):
    """The tasks of the study ``lmpdem`` runs (with ``sets`` given to --set)."""
    return tasks(study("density", True).only([90.0]), folder, extra=sets)


def on(cluster):
    return ("--executor", "dask", "--scheduler", cluster.scheduler_address)


def contents(path) -> dict:
    """Every dataset and attribute of a results file (name: value), VARYING left out."""
    out = {}
    with h5py.File(path) as f:
        def visit(name, obj):
            out.update({f"{name}@{k}": v for k, v in obj.attrs.items()})
            if isinstance(obj, h5py.Dataset):
                out[name] = obj[()]
        out.update({f"/{k}": v for k, v in f.attrs.items()})
        f.visititems(visit)
    assert VARYING <= set(out), sorted(VARYING - set(out))   # what is left out is there
    stats = json.loads(out["/specimen_stats"])
    assert VARYING_STATS <= set(stats)
    out["/specimen_stats"] = {k: v for k, v in stats.items() if k not in VARYING_STATS}
    return {k: _bits(v) for k, v in out.items() if k not in VARYING}


def _bits(v):
    a = np.asarray(v)
    if a.dtype.kind in "biufc":
        return a.dtype.str, a.shape, a.tobytes()
    return v if isinstance(v, dict) else (a.shape, a.ravel().tolist())


def ours(caplog) -> list[str]:
    """lmpdem's log lines (the scheduler of the cluster logs here too)."""
    return [r.getMessage() for r in caplog.records if r.name.startswith("lmpdem")]


def stamps(folder) -> dict:
    return {p.name: (p.stat().st_ino, p.stat().st_mtime_ns) for p in (folder / "points").glob("*.h5")}


def runners(folder) -> list:
    """The `lmpdem run` processes writing into ``folder``."""
    found = []
    for p in psutil.process_iter(["cmdline"]):
        line = " ".join(p.info["cmdline"] or [])
        if "lmpdem.cli run" in line and str(folder) in line:
            found.append(p)
    return found


def gone(folder, seconds=30.0) -> bool:
    deadline = time.time() + seconds
    while runners(folder) and time.time() < deadline:
        time.sleep(0.2)
    return not runners(folder)


@pytest.mark.slow
def test_dask_writes_the_local_results_bit_for_bit_and_each_keeps_the_others(cluster, tmp_path, caplog):
    caplog.set_level(logging.INFO, logger="lmpdem")
    run, local = tmp_path / "run", tmp_path / "local"
    done = lmpdem(run, "--executor", "local", "--jobs", "2")
    assert done.returncode == 0, done.stderr
    run.rename(local)     # the same folder for both: paths in the files (command line) compare too
    done = lmpdem(run, *on(cluster))
    assert done.returncode == 0, done.stderr
    assert f"2 to run, on the Dask cluster at {cluster.scheduler_address} (2 worker cores)" in done.stderr
    assert "1 of 2 done, ETA " in done.stderr and "2 of 2 done" in done.stderr
    names = sorted(stamps(local))
    assert len(names) == 2 and sorted(stamps(run)) == names
    for name in names:
        a, b = contents(local / "points" / name), contents(run / "points" / name)
        assert a.keys() == b.keys()
        assert [k for k in a if a[k] != b[k]] == [], name
    # each executor takes the other's complete points as done: nothing is run again
    for folder, executor in ((run, executors.Local(2)), (local, executors.Dask(cluster.scheduler_address))):
        before = stamps(folder)
        caplog.clear()
        assert set(sweep.run(todo(folder), executor=executor).values()) == {"complete"}
        assert ours(caplog) == ["2 of 2 runs complete already; 0 to run"]
        assert stamps(folder) == before


@pytest.mark.slow
def test_a_calibration_on_the_cluster_resumes_here(cluster, tmp_path):
    """``lmpdem calibrate --executor dask``: the same search; its runs are the local
    executor's, so the same command under local reads every one back and runs none."""
    from lmpdem.calibration import calibrate
    from lmpdem.studies.definitions import INPUTS
    from lmpdem.studies.definitions import QUICK as QUICK_SETS

    scene, sets, targets = INPUTS / "compression_2d.toml", (*QUICK_SETS, "loading.strain_rate=1"), {"E": 9e9}
    first, _ = calibrate(scene, targets, tmp_path, tolerance=0.1, budget=3, sets=sets,
                         executor=executors.Dask(cluster.scheduler_address))
    assert first.met, first.reason
    before = stamps(tmp_path)
    assert len(before) == len(first.history) >= 2     # one compression run per evaluation
    again, _ = calibrate(scene, targets, tmp_path, tolerance=0.1, budget=3, sets=sets,
                         executor=executors.Local(2))
    assert stamps(tmp_path) == before
    assert [e.params for e in again.history] == [e.params for e in first.history]
    assert again.best.mean == first.best.mean


@pytest.mark.slow
def test_a_killed_worker_leaves_no_orphan_and_the_rerun_finishes_the_rest(cluster, tmp_path, caplog):
    caplog.set_level(logging.INFO, logger="lmpdem")
    sets = [x for s in SHORT for x in ("--set", s)]
    todos = todo(tmp_path, *SHORT)
    # no retry: the killed worker's task fails, the study ends incomplete and the rerun has a
    # partial file to finish (with retries the scheduler would hand it to the other worker,
    # which starts the same way, from the file's state)
    old, cluster.scheduler.allowed_failures = cluster.scheduler.allowed_failures, 0
    try:
        proc = lmpdem(tmp_path, *sets, *on(cluster), wait=False)
        deadline = time.time() + 120
        while time.time() < deadline and not _one_done_one_checkpointed(todos):
            time.sleep(0.1)
        done, cut = _one_done_one_checkpointed(todos)
        (runner,) = [p for p in runners(tmp_path) if str(cut.path) in " ".join(p.cmdline())]
        worker = runner.parent()
        assert worker.pid in cluster.client.run(os.getpid).values()
        kept = done.path.stat()
        os.kill(worker.pid, signal.SIGKILL)
        assert gone(tmp_path), "an lmpdem run outlived its worker"
        out, err = proc.communicate(timeout=120)
    finally:
        cluster.scheduler.allowed_failures = old
    assert proc.returncode == 3, err
    assert f"{cut.point.mode}, V_I = 90 %, seed 1: resumable (lost: KilledWorker: " in err, err
    assert cut.state() == "resumable"     # the run stopped cleanly (SIGTERM from the kernel)
    caplog.clear()      # the rerun (the sweep of the same study, without its report)
    assert set(sweep.run(todos, executor=executors.Dask(cluster.scheduler_address)).values()) == {"complete"}
    lines = ours(caplog)
    assert lines[0].startswith("1 of 2 runs complete already; 1 to run")
    assert any(ln.startswith(f"    {cut.point.mode}, V_I = 90 %, seed 1: complete (exit 0)") and "(resumed)" in ln
               for ln in lines), lines
    st = done.path.stat()
    assert (st.st_ino, st.st_mtime_ns) == (kept.st_ino, kept.st_mtime_ns)
    assert cut.path.with_suffix(".log").read_text().count("$ lmpdem run") == 2


def _one_done_one_checkpointed(todos):
    """(the complete task, the running one with a checkpoint) or None."""
    done = [t for t in todos if t.state() == "complete"]
    other = [t for t in todos if t not in done]
    if len(done) == 1 and _checkpoint(other[0].path) and runners(other[0].path.parent.parent):
        return done[0], other[0]
    return None


def _checkpoint(path):
    try:
        return checkpoint_of(path)
    except Exception:       # the file is being created
        return None


@pytest.mark.slow
def test_sigterm_of_the_study_stops_its_runs_on_the_workers(cluster, tmp_path):
    tension = todo(tmp_path)[1].path
    proc = lmpdem(tmp_path, *on(cluster), wait=False)
    deadline = time.time() + 120
    while time.time() < deadline and not (tension.is_file() and runners(tmp_path)):
        time.sleep(0.1)
    time.sleep(0.5)      # past its first outputs (seconds before its end)
    proc.send_signal(signal.SIGTERM)
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert gone(tmp_path, 10)
    with h5py.File(tension) as f:
        assert f.attrs["status"] == "interrupted"
    assert not [k for k in cluster.scheduler.tasks if str(k).startswith("lmpdem-run-")]


def test_the_eta_is_the_mean_run_times_the_waves_left(tmp_path, caplog):
    caplog.set_level(logging.INFO, logger="lmpdem")
    point = study("density", True).points[0]
    runs = [sweep.Task(point, seed, tmp_path / f"r{seed}.h5", (), ranks=1 + (seed == 5)) for seed in range(1, 6)]
    progress = executors.Progress(runs, cores=2)
    progress.finished(runs[0], executors.Outcome(0, 30.0, False))
    assert progress.eta() == ", ETA 2 min"     # 4 left, one of 2 ranks, on 2 cores: 4 waves of 30 s
    progress.finished(runs[4], executors.Outcome(0, 50.0, False))
    assert progress.eta() == ", ETA 80 s"      # 3 of 1 rank: 2 waves of the mean 40 s
    assert ours(caplog)[-1] == "    compression, V_I = 90 %, seed 5: missing (exit 0) after 50 s; 2 of 5 done, ETA 80 s"
    progress.lost(runs[1], RuntimeError("its worker died\nmore"))
    assert ours(caplog)[-1].endswith("seed 2: missing (lost: RuntimeError: its worker died); 3 of 5 done, ETA 40 s")
    progress.close()
    assert executors.duration(5400) == "90 min" and executors.duration(7200) == "2.0 h"


def test_the_flags_errors_name_the_flag(tmp_path):
    cases = {("--scheduler", "tcp://127.0.0.1:8786"): "--scheduler belongs to --executor dask",
             ("--executor", "dask"): "--executor dask needs --scheduler"}
    for flags, what in cases.items():
        out = lmpdem(tmp_path / "out", *flags)
        assert out.returncode == 2 and what in out.stderr and out.stderr.count("\n") == 1, (flags, out.stderr)
    assert not (tmp_path / "out").exists()
    flags = argparse.Namespace(executor="dask", scheduler=str(tmp_path / "s.json"), jobs=None)
    with pytest.raises(ParameterError, match="s.json: no such file"):
        executors.executor_from_args(flags)
    flags.scheduler, flags.jobs = "tcp://127.0.0.1:8786", 2
    with pytest.raises(ParameterError, match="--jobs belongs to --executor local"):
        executors.executor_from_args(flags)
    flags.executor, flags.scheduler = "local", None
    assert executors.executor_from_args(flags).jobs == 2


def test_no_scheduler_there_and_no_distributed_are_one_line(monkeypatch):
    with socket.socket() as s:      # a port nothing listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    with pytest.raises(ParameterError, match=f"--scheduler tcp://127.0.0.1:{port}: no Dask scheduler answers"):
        with executors.Dask(f"tcp://127.0.0.1:{port}", timeout=1):
            pass
    monkeypatch.setitem(sys.modules, "distributed", None)    # as if it were not installed
    with pytest.raises(ParameterError, match=r'--executor dask needs Dask distributed: pip install "lmpdem\[dask\]"'):
        with executors.Dask("tcp://127.0.0.1:8786"):
            pass
