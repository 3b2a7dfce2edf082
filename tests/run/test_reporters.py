"""Runs composed of parts: a user's own observable and reporter join a test without editing the
package; the stop rule ends the API run and the exported deck run by `lmp` at the same step."""
import subprocess

import numpy as np

from helpers import small_spec
from lmpdem import (Numerics, Observable, Periodic, Reporter, RunOutput, UniaxialLoading, UniaxialTest,
                    build_specimen, read_results)
from lmpdem.engine import runtime
from lmpdem.io.export import export_deck


class FastestGrain(Observable):
    def commands(self):
        return ["compute my_vmax all reduce max vx vy"]

    def read(self, sim, row):
        v = sim.engine.global_vector("my_vmax")
        return {"max_speed_xy": float(np.hypot(*v))}


class Steps(Reporter):
    def __init__(self, every):
        self.trigger = Periodic(every)
        self.seen = []

    def report(self, run, row):
        self.seen.append((row["step"], row["max_speed_xy"]))


def small_test(**loading):
    sp = build_specimen(small_spec())
    kw = {"mode": "compression", "strain_rate": 1.0, "final_strain": 0.012, **loading}
    return UniaxialTest(sp, UniaxialLoading(**kw), Numerics(damping=0.08), RunOutput(progress=False, every=100))


def test_a_users_observable_and_reporter_join_the_run(tmp_path):
    test = small_test(final_strain=1e-3)
    test.add_observable(FastestGrain())
    rep = Steps(300)
    test.add_reporter(rep)
    assert "compute my_vmax all reduce max vx vy" in test.deck().commands
    test.run(tmp_path / "r.h5")
    s = read_results(tmp_path / "r.h5").series
    assert "max_speed_xy" in s and np.all(s["max_speed_xy"] >= 0) and s["max_speed_xy"].max() > 0
    assert [k for k, _ in rep.seen] == list(range(0, int(s["step"][-1]) + 1, 300))
    # the reporter saw the very values the results file holds (one row per step, computed once)
    rows = dict(zip(s["step"].astype(int), s["max_speed_xy"]))
    assert all(rows[k] == v for k, v in rep.seen)


def thermo_steps(log):
    steps, on = [], False
    for line in log.read_text().splitlines():
        parts = line.split()
        if parts[:1] == ["Step"]:
            on = True
            continue
        if on and parts and parts[0].isdigit():
            steps.append(int(parts[0]))
        elif on and parts[:1] == ["Loop"]:
            on = False
    return steps


def test_stop_rule_ends_the_api_run_and_the_lmp_deck_at_the_same_step(tmp_path):
    test = small_test(stop_fraction=0.5)
    summary = test.run(tmp_path / "api.h5")
    assert summary["stop_reason"] == "stress below 0.5 x peak"
    assert summary["steps"] < test.total_steps            # it stopped after the peak ...
    path, _ = export_deck(test.deck(), tmp_path / "deck")
    subprocess.run([str(runtime.lmp_executable()), "-in", path.name, "-log", "log.lammps", "-screen", "none"],
                   cwd=path.parent, check=True, timeout=600)
    # ... and so did lmp, at the same output step, with the same breaks (the time column aside:
    # LAMMPS sums the elapsed time once per run command, and the API runs in chunks)
    assert thermo_steps(path.parent / "log.lammps")[-1] == summary["steps"]

    def breaks(f):
        return [line.split()[:1] + line.split()[2:] for line in f.read_text().splitlines()[1:]]
    api = breaks(tmp_path / "api.run" / "breaks.log")
    assert len(api) > 10 and breaks(path.parent / "breaks.log") == api
