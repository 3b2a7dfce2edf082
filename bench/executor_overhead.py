"""What running a study's point through the Dask executor costs over the local one
(docs/cluster.md): the whole task, from its submission to its result, of a run of about 20 s.

Case: bench/overhead.py's, the paper's 2D compression prism (1 353 grains) at the studies' 0.3 /s
to a strain of 0.15 % (through the first breaks).  A is ``executors.Local(1)``, B
``executors.Dask`` on a LocalCluster of one worker process with one thread on this machine (its
client connected once, as for a sweep of many runs: the connection is timed apart).  Pairs
alternate which goes first (A B, B A, ...), after one untimed run of each (packing cached,
imports warm); each run writes a fresh file.  Timed: ``executor.run`` of the one task (what a
sweep waits for it: submission to result) and, inside it, the run's own process (``lmpdem run``,
as the executor measures it).

The overhead is what the executor adds to the task beyond its process, B's less A's, as a share
of A's whole task (medians over the pairs): on a shared machine the run itself is slower or
faster from one run to the next by far more than the executor adds (the per-pair difference of
the whole tasks is recorded beside it, with the load average), and the run is the same process
under either executor.

    .venv/bin/python -m bench.executor_overhead [--pairs 4]   # bench/results/executor_overhead.json
"""
from __future__ import annotations

import argparse
import os
import shutil
import statistics
import time
from pathlib import Path

from . import goals
from .bench_env import SETTINGS
from .provenance import write_result

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
OUT = ROOT / "out" / "executor_overhead"
SCENE = ROOT / "inputs" / "compression_2d.toml"
SETS = ("loading.strain_rate=0.3",)    # bench/overhead.py's CASE
VARY = "loading.final_strain=0.0015"
GOAL_PERCENT = 2.0


def one(executor, folder: Path) -> dict:
    """Run the case's task afresh into ``folder`` with ``executor`` (entered); its times [s]."""
    from lmpdem.run.reader import read
    from lmpdem.studies import custom, tasks
    from lmpdem.studies.executors import Progress

    shutil.rmtree(folder, ignore_errors=True)
    (task,) = tasks(custom(str(SCENE), VARY, SETS), folder)
    task.path.parent.mkdir(parents=True)
    progress = Progress([task], executor.cores())
    t0 = time.perf_counter()
    executor.run([task], progress)
    wall = time.perf_counter() - t0
    progress.close()
    attrs = read(task.path).attrs
    assert attrs.get("complete"), f"{task.path}: the run did not complete"
    return {"task_s": wall, "process_s": progress.walls[0], "lammps_s": float(attrs["wall_time_s"])}


def measure(pairs: int) -> dict:
    from distributed import LocalCluster

    from lmpdem.studies.executors import Dask, Local

    os.environ.update(SETTINGS)   # the workers inherit the packing cache and one thread
    load = [os.getloadavg()]
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None) as cluster:
        dask, local = Dask(cluster.scheduler_address), Local(1)
        t0 = time.perf_counter()
        with dask, local:
            connect = time.perf_counter() - t0
            for name, ex in (("local", local), ("dask", dask)):   # warm-up: packing, imports
                one(ex, OUT / f"warm-{name}")
            rows = []
            for i in range(pairs):
                order = (("local", local), ("dask", dask)) if i % 2 == 0 else (("dask", dask), ("local", local))
                row = {name: one(ex, OUT / f"{i}-{name}") for name, ex in order}
                row["first"] = order[0][0]
                rows.append(row)
                print(f"pair {i + 1}/{pairs}: local {row['local']['task_s']:.2f} s, dask {row['dask']['task_s']:.2f} s")
    load.append(os.getloadavg())
    return summarize(rows, connect, load)


def summarize(rows: list, connect: float, load: list) -> dict:
    def med(name, key):
        return statistics.median(r[name][key] for r in rows)

    local = med("local", "task_s")
    whole = [100 * (r["dask"]["task_s"] - r["local"]["task_s"]) / r["local"]["task_s"] for r in rows]
    extra = [(r["dask"]["task_s"] - r["dask"]["process_s"]) - (r["local"]["task_s"] - r["local"]["process_s"])
             for r in rows]
    return {"case": f"{SCENE.relative_to(ROOT)} {' '.join(SETS)} {VARY}",
            "pairs": rows, "connect_s": connect,
            "load_average_1min_before_after": [round(load[0][0], 2), round(load[1][0], 2)],
            "median_task_s": {"local": local, "dask": med("dask", "task_s")},
            "median_process_s": {"local": med("local", "process_s"), "dask": med("dask", "process_s")},
            "executor_overhead_s": statistics.median(extra),
            "overhead_percent": 100 * statistics.median(extra) / local,
            "whole_task_difference_percent_per_pair": whole,
            "whole_task_difference_percent": statistics.median(whole)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pairs", type=int, default=4, help="A/B pairs (at least 3)")
    a = ap.parse_args()
    if a.pairs < 3:
        raise SystemExit("--pairs must be at least 3")
    doc = measure(a.pairs)
    write_result("executor_overhead", doc)
    value = doc["overhead_percent"]
    note = (f"what Dask adds to a task beyond its lmpdem run process, over local: "
            f"{doc['executor_overhead_s']:.2f} s of a {doc['median_task_s']['local']:.1f} s task (median of "
            f"{a.pairs} interleaved pairs); the whole tasks differ by {doc['whole_task_difference_percent']:+.1f} % "
            f"(median; per pair {', '.join(f'{x:+.0f}' for x in doc['whole_task_difference_percent_per_pair'])} %: "
            f"the run's own scatter on a shared machine); the client connects once a sweep, "
            f"{doc['connect_s']:.2f} s; 1-min load average {doc['load_average_1min_before_after'][0]} before, "
            f"{doc['load_average_1min_before_after'][1]} after (2 cores)")
    goals.record("dask_executor_overhead", value, "%", f"< {GOAL_PERCENT:g}", value < GOAL_PERCENT,
                 f".venv/bin/python -m bench.executor_overhead --pairs {a.pairs}", note)
    print(f"dask executor overhead: {value:+.2f} % ({note})")


if __name__ == "__main__":
    main()
