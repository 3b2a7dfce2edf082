"""How a sweep's runs get run (``sweep.run``): each is one ``lmpdem run`` process (under
``mpiexec -n N`` from 2 ranks on), its output appended to ``PATH.log`` beside its results file.

* ``Local(jobs)``: processes on this machine, ``jobs`` cores, a core per rank.
* ``Dask(scheduler)``: the workers of a Dask distributed cluster (``--scheduler
  tcp://host:8786`` or the file ``dask scheduler --scheduler-file`` writes), which all see the
  study's folder (a shared file system).  Each run is a task of ``run_task``, which decides in
  the worker, from the file's state when it starts, whether to resume it or run it afresh: a
  task retried after its worker died finds the partial file.  A run of N ranks asks for N of the
  workers' ``cores`` resource where the workers declare one (``dask worker --nthreads C
  --resources cores=C``); where none does, it takes one worker thread whatever its ranks
  (docs/cluster.md).  ``distributed`` is imported only here, for this executor.

A point is done when its file is complete, so a sweep begun under one executor goes on under the
other.  ``add_executor_arguments``, ``executor_from_args``: the flags of ``lmpdem study``, ``calibrate``.
"""
from __future__ import annotations

import dataclasses
import fcntl
import logging
import math
import os
import signal
import subprocess
import sys
import time
import uuid
from pathlib import Path
from typing import TYPE_CHECKING, NamedTuple

from .. import progress as bars
from ..errors import ParameterError
from ..run.folder import LOCK

if TYPE_CHECKING:
    from .sweep import Task

log = logging.getLogger("lmpdem.studies.sweep")
EXIT_USER = 2    # `lmpdem run`: the run was refused (e.g. a checkpoint of another deck)
POLL_S = 2.0     # how often a Dask task looks whether the study was stopped
THREADS = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
INSTALL = 'pip install "lmpdem[dask]"'

#: run in the child before its program (Linux): the kernel sends it SIGTERM when the thread that
#: started it dies (a Dask worker killed by its nanny or the batch system, a study killed with
#: -9), so no run goes on as an orphan beside its task's retry; exec'd, as a preexec_fn is unsafe
#: in a threaded process (a worker).  It gives up if that process died before the prctl.
_GUARD = ("import ctypes, os, signal, sys\n"
          "ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG\n"
          "os.getppid() == int(sys.argv[1]) or sys.exit(128 + signal.SIGTERM)\n"
          "os.execvp(sys.argv[2], sys.argv[2:])")


class Outcome(NamedTuple):
    """What a run's process ended with: exit code, wall time [s], whether it resumed."""

    code: int
    seconds: float
    resumed: bool


def start(task: "Task", resume: bool, drop=()) -> subprocess.Popen:
    """One ``lmpdem run`` process (a core per rank: no OpenMP or BLAS threads, as a Dask worker
    sets them for its own children too, so a run gets the same environment under either
    executor), its output appended to PATH.log, in a session of its own (a Ctrl-C in the
    terminal reaches the study, which stops its runs), ended by the kernel if the process that
    started it dies; without the environment variables ``drop``."""
    env = {k: v for k, v in os.environ.items() if k not in drop} | THREADS
    argv = task.argv(resume)
    if sys.platform.startswith("linux"):
        argv = [sys.executable, "-c", _GUARD, str(os.getpid()), *argv]
    with open(task.path.with_suffix(".log"), "a") as out:
        out.write(f"$ {task.command()}{' (resumed)' if resume else ''}\n")
        out.flush()
        return subprocess.Popen(argv, stdout=out, stderr=subprocess.STDOUT, env=env, start_new_session=True)


def stop(procs) -> None:
    """SIGTERM every process (each run marks its file interrupted), then wait for each."""
    procs = list(procs)
    for proc in procs:
        proc.send_signal(signal.SIGTERM)
    for proc in procs:
        proc.wait()


class Progress:
    """The whole sweep's progress: a bar (terminal or notebook) and, in the log (a cluster job
    has no terminal), each run's end with the time left: the mean wall time of the runs
    finished so far times the waves of runs left, ``cores`` at a time (a run takes a core per
    rank)."""

    def __init__(self, pending: list, cores: int = 1):
        self.left, self.n, self.cores = list(pending), len(pending), cores
        self.walls: list[float] = []
        self.starts = 0
        self.bar = bars.bar(self.n, unit="run", bar_format="study: {n}/{total} runs, {elapsed}<{remaining}")

    def started(self, task: "Task", resume: bool) -> None:
        self.starts += 1
        log.info(f"[{self.starts}/{self.n}] {_name(task)}" + (" (resumed)" if resume else "")
                 + f" -> {task.path.name}")

    def finished(self, task: "Task", out: Outcome) -> None:
        self.walls.append(out.seconds)
        why = f": {task.error()}" if out.code else ""
        self._end(task, f"{task.state()} (exit {out.code}) after {out.seconds:.0f} s"
                  + (" (resumed)" if out.resumed else "") + why)

    def lost(self, task: "Task", why) -> None:
        """A run that returned nothing (its worker died, it was cancelled): ``why``, an
        exception or a word."""
        if isinstance(why, BaseException):
            why = f"{type(why).__name__}: {(str(why).splitlines() or [''])[0][:200]}"
        self._end(task, f"{task.state()} (lost: {why})")

    def _end(self, task: "Task", what: str) -> None:
        self.left.remove(task)
        self.bar.update()
        log.info(f"    {_name(task)}: {what}; {self.n - len(self.left)} of {self.n} done{self.eta()}")

    def eta(self) -> str:
        """', ETA ...' of the runs left ('' before the first has finished, or with none left)."""
        if not self.walls or not self.left:
            return ""
        slots = max(1, self.cores // max(t.ranks for t in self.left))
        return f", ETA {duration(sum(self.walls) / len(self.walls) * math.ceil(len(self.left) / slots))}"

    def close(self) -> None:
        self.bar.close()


def _name(task: "Task") -> str:
    return f"{task.point.mode}, {task.point.label}, seed {task.seed}"


def duration(seconds: float) -> str:
    """'42 s', '12 min', '3.5 h'."""
    if seconds < 100:
        return f"{seconds:.0f} s"
    return f"{seconds / 60:.0f} min" if seconds < 6000 else f"{seconds / 3600:.1f} h"


class Local:
    """Processes on this machine, ``jobs`` cores at a time (default: every core); a run takes a
    core per rank, and one of more ranks than ``jobs`` runs alone."""

    def __init__(self, jobs: int | None = None):
        self.jobs = max(1, jobs or os.cpu_count() or 1)

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        pass

    def describe(self) -> str:
        return f"{self.jobs} at a time"

    def cores(self) -> int:
        return self.jobs

    def run(self, pending: list, progress: Progress) -> None:
        """Run ``pending`` in order; Ctrl-C or SIGTERM stops every running one (each marks its
        file interrupted) and is raised again."""
        pending = list(pending)
        running: dict = {}   # task: (process, start time, resumed)
        try:
            while pending or running:
                while pending and (not running or sum(r.ranks for r in running) + pending[0].ranks <= self.jobs):
                    t = pending.pop(0)
                    resume = t.state() == "resumable"
                    progress.started(t, resume)
                    running[t] = (start(t, resume), time.perf_counter(), resume)
                time.sleep(0.2)
                for t, (proc, t0, resumed) in list(running.items()):
                    if proc.poll() is None:
                        continue
                    del running[t]
                    if resumed and proc.returncode == EXIT_USER:   # refused: run it afresh
                        running[t] = (start(t, False), time.perf_counter(), False)
                        continue
                    progress.finished(t, Outcome(proc.returncode, time.perf_counter() - t0, resumed))
        except BaseException:
            stop(proc for proc, _, _ in running.values())
            raise


def run_task(task: "Task", stop_event: str | None = None) -> Outcome:
    """Run ``task`` here (in a Dask worker): resumed if its file is resumable when the task
    starts, afresh if it is incomplete (or its checkpoint is refused), not at all if complete;
    stopped (its file marked interrupted) once the distributed Event ``stop_event`` is set."""
    stopped = _event(stop_event)
    t0 = time.perf_counter()
    if not _wait_unlocked(task, stopped):
        return Outcome(128 + signal.SIGTERM, 0.0, False)
    state = task.state()
    if state == "complete":
        return Outcome(0, 0.0, False)
    resume = state == "resumable"
    log.info(f"{_name(task)}" + (" (resumed)" if resume else "") + f" -> {task.path}")
    drop = _nanny_environ()
    code = _wait(start(task, resume, drop), stopped)
    if resume and code == EXIT_USER:
        resume, code = False, _wait(start(task, False, drop), stopped)
    return Outcome(code, time.perf_counter() - t0, resume)


def _nanny_environ() -> tuple[str, ...]:
    """What a Dask nanny set in its worker's environment for the worker's own sake
    (``distributed.nanny.pre-spawn-environ``: a malloc trim threshold) beyond THREADS: a run
    goes without it, in the environment it would have under the local executor."""
    import dask

    _distributed()   # its defaults are in dask.config once it is imported
    env = dask.config.get("distributed.nanny.pre-spawn-environ", None) or {}
    return tuple(k for k, v in env.items() if k not in THREADS and os.environ.get(k) == str(v))


def _event(name: str | None):
    """A callable telling whether the study was stopped (never, without an event)."""
    if name is None:
        return lambda: False
    from distributed import Event

    event = Event(name)
    return event.is_set


def _wait(proc: subprocess.Popen, stopped) -> int:
    while True:
        try:
            return proc.wait(timeout=POLL_S)
        except subprocess.TimeoutExpired:
            if stopped():
                stop([proc])
                return proc.returncode


def _wait_unlocked(task: "Task", stopped) -> bool:
    """Wait while another process holds the results file's lock (the run of a worker that died,
    still writing that it was interrupted); False if the study was stopped meanwhile."""
    try:
        fd = os.open(task.path.with_suffix(".run") / LOCK, os.O_RDONLY)
    except OSError:   # no run folder yet: nobody holds it
        return True
    try:
        while True:
            try:
                fcntl.flock(fd, fcntl.LOCK_SH | fcntl.LOCK_NB)   # released when fd is closed
                return True
            except BlockingIOError:
                if stopped():
                    return False
                time.sleep(0.5)
            except OSError:   # a file system without flock: lmpdem run will say if it is held
                return True
    finally:
        os.close(fd)


class Dask:
    """The workers of the Dask scheduler at ``scheduler``: an address (``tcp://host:8786``) or
    the JSON file ``dask scheduler --scheduler-file`` writes."""

    def __init__(self, scheduler: str, timeout: float = 30.0):
        self.scheduler, self.timeout = str(scheduler), timeout
        self.client = None
        path = Path(self.scheduler)
        as_file = path.is_file() or self.scheduler.endswith(".json")
        if as_file and not path.is_file():   # Client would wait for it to appear
            raise ParameterError(f"--scheduler {self.scheduler}: no such file (the scheduler file that "
                                 "`dask scheduler --scheduler-file` writes: start the scheduler first)")
        self.where = {"scheduler_file": str(path)} if as_file else {"address": self.scheduler}

    def __enter__(self):
        distributed = _distributed()
        try:
            self.client = distributed.Client(**self.where, timeout=self.timeout, set_as_default=False)
        except (OSError, ValueError, TypeError) as exc:
            raise ParameterError(f"--scheduler {self.scheduler}: no Dask scheduler answers there "
                                 f"({type(exc).__name__}: {exc})") from None
        return self

    def __exit__(self, *exc) -> None:
        if self.client is not None:
            self.client.close()
            self.client = None

    def describe(self) -> str:
        return f"on the Dask cluster at {self.client.scheduler.address} ({self.cores()} worker cores)"

    def cores(self) -> int:
        """The workers' cores: their ``cores`` resource where they declare one, else their threads."""
        return _workers(self.client)[0]

    def run(self, pending: list, progress: Progress) -> None:
        """A task per run, all submitted at once (the scheduler keeps the order of submission);
        Ctrl-C or SIGTERM stops the running ones (their files marked interrupted) and cancels
        every task."""
        resources = self._resources(pending)
        stop_event = f"lmpdem-stop-{uuid.uuid4().hex[:12]}"
        futures: dict = {}
        try:
            for t in pending:
                fut = self.client.submit(run_task, dataclasses.replace(t, path=t.path.absolute()), stop_event,
                                         key=f"lmpdem-run-{t.path.stem}-{stop_event[-12:]}", pure=False,
                                         resources=resources(t))
                futures[fut] = t
            left = list(futures)
            while left:   # polled: distributed's as_completed passes over a task whose worker died
                time.sleep(0.2)
                for fut in [f for f in left if f.done()]:
                    left.remove(fut)
                    progress.cores = self.cores() or progress.cores
                    if fut.status == "finished":
                        progress.finished(futures[fut], fut.result())
                    else:
                        progress.lost(futures[fut], fut.exception() if fut.status == "error" else fut.status)
        except BaseException:
            self._stop(stop_event, list(futures))
            raise

    def _resources(self, pending: list):
        """Each run's Dask resources: ``cores`` = its ranks where the workers declare cores."""
        biggest = _workers(self.client)[1]
        ranks = max(t.ranks for t in pending)
        if biggest is None:
            if ranks > 1:
                log.warning(f"runs of {ranks} MPI ranks take one worker thread each: start the workers with "
                            "--resources cores=C (C: the cores each has) for a run to take a core per rank")
            return lambda t: None
        if ranks > biggest:
            raise ParameterError(f"a run of {ranks} MPI ranks needs a worker with --resources cores={ranks} "
                                 f"or more; the largest declares {biggest}")
        return lambda t: {"cores": t.ranks}

    def _stop(self, stop_event: str, futures: list) -> None:
        """Tell the running tasks to stop their runs, give them a while to, cancel every task."""
        from distributed import Event

        try:
            Event(stop_event, client=self.client).set()
            deadline = time.monotonic() + 60
            while time.monotonic() < deadline and not all(f.done() for f in futures):
                time.sleep(0.2)
        except BaseException:   # a second Ctrl-C: cancel now
            pass
        finally:
            self.client.cancel(futures, force=True)


def _workers(client) -> tuple[int, int | None]:
    """(the workers' cores, the largest ``cores`` resource one declares, or None)."""
    try:
        workers = client.scheduler_info(n_workers=-1)["workers"].values()
    except TypeError:   # distributed before 2025: every worker without asking
        workers = client.scheduler_info()["workers"].values()
    declared = [w["resources"]["cores"] for w in workers if "cores" in w.get("resources", {})]
    if declared:
        return int(sum(declared)), int(max(declared))
    return int(sum(w["nthreads"] for w in workers)), None


def _distributed():
    try:
        import distributed
    except ImportError:
        raise ParameterError(f"--executor dask needs Dask distributed: {INSTALL}") from None
    return distributed


def add_executor_arguments(parser) -> None:
    """``--executor {local,dask}`` and ``--scheduler ADDRESS_OR_FILE`` of a sweeping command."""
    parser.add_argument("--executor", choices=("local", "dask"), default="local",
                        help="where the runs run: processes on this machine (default) or the workers "
                        "of a Dask cluster (--scheduler; docs/cluster.md)")
    parser.add_argument("--scheduler", metavar="ADDRESS_OR_FILE", help="with --executor dask: the "
                        "scheduler's address (tcp://host:8786) or the file `dask scheduler "
                        "--scheduler-file` writes")


def executor_from_args(args) -> Local | Dask:
    """The executor the flags of ``add_executor_arguments`` (and ``--jobs``, if any) ask for."""
    jobs = getattr(args, "jobs", None)
    if args.executor == "dask":
        if not args.scheduler:
            raise ParameterError("--executor dask needs --scheduler ADDRESS_OR_FILE (tcp://host:8786, "
                                 "or the file `dask scheduler --scheduler-file` writes)")
        if jobs is not None:
            raise ParameterError("--jobs belongs to --executor local (on a Dask cluster the workers' "
                                 "cores say how many run at a time)")
        return Dask(args.scheduler)
    if args.scheduler:
        raise ParameterError("--scheduler belongs to --executor dask (add --executor dask)")
    return Local(jobs)
