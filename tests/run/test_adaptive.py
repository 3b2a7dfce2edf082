"""Adaptive quasi-static loading (loading.adaptive_rate): the top plate slows down when the
specimen's non-affine kinetic energy rises against its elastic energy (the breaks) and speeds up
again while it stays quiet; the energy balance holds across the speed changes; the rule lives in
LAMMPS, so the exported deck run by `lmp` and a run reloaded from its checkpoints load the same."""
import subprocess

import numpy as np
import pytest

from helpers import small_spec
from lmpdem import (Numerics, ParameterError, RunOutput, UniaxialLoading, UniaxialTest,
                    build_specimen, read_results)
from lmpdem.engine import runtime
from lmpdem.io.export import export_deck
from lmpdem.run.reporters import AdaptiveRate

FAST, SLOW = 10.0, 1.0


def adaptive_test(**out):
    sp = build_specimen(small_spec())
    loading = UniaxialLoading("compression", SLOW, 0.012, 0.5, adaptive_rate=FAST)
    return UniaxialTest(sp, loading, Numerics(damping=0.08), RunOutput(progress=False, **out))


def test_the_plate_slows_at_the_breaks_speeds_up_between_and_the_balance_holds(tmp_path):
    test = adaptive_test()
    summary = test.run(tmp_path / "a.h5")
    s = read_results(tmp_path / "a.h5").series
    assert summary["stop_reason"].startswith("stress below"), "the run went through failure"
    speed = np.abs(s["velocity_top"]) / test.gauge.length      # strain rate of the plate [1/s]
    assert np.isclose(speed[0], FAST)
    assert np.all((speed > SLOW * (1 - 1e-12)) & (speed < FAST * (1 + 1e-12)))
    # one decision per output: halved, kept or raised by 10 % (unless clamped at either rate)
    free = (speed[1:] > SLOW * (1 + 1e-9)) & (speed[1:] < FAST * (1 - 1e-9))
    assert np.isclose(speed_steps(s)[free][:, None], [0.5, 1.0, 1.1]).any(axis=1).all()
    assert np.isclose(speed.min(), SLOW), "it reached the slow rate"
    slow_at = np.flatnonzero(np.isclose(speed, SLOW))
    assert speed[slow_at[0]:].max() > 2 * SLOW, "and sped up again after slowing down"
    # the driven plate's kinetic energy changes with its speed; it is no work of the specimen.
    # Measured against the test's work: the first outputs at the fast rate carry the start
    # transient's relative error (1.7e-3 at the first output at a constant 10 /s as well)
    imbalance = np.abs(s["W"] - s["E_internal"])
    assert imbalance.max() < 1e-3 * s["W"][-1], imbalance.max() / s["W"][-1]
    # fewer steps than the whole test at the slow rate
    assert summary["steps"] < 0.8 * abs(summary["final_strain"]) * test.gauge.length / \
        (SLOW * test.gauge.length * test.timestep.dt)


def test_the_exported_deck_run_by_lmp_loads_the_same(tmp_path):
    test = adaptive_test()
    summary = test.run(tmp_path / "api.h5")
    path, _ = export_deck(test.deck(), tmp_path / "deck")
    subprocess.run([str(runtime.lmp_executable()), "-in", path.name, "-log", "log.lammps", "-screen", "none"],
                   cwd=path.parent, check=True, timeout=600)

    def breaks(f):   # the time column aside (LAMMPS sums elapsed time once per run command)
        return [line.split()[:1] + line.split()[2:] for line in f.read_text().splitlines()[1:]]
    api = breaks(tmp_path / "api.run" / "breaks.log")
    assert len(api) > 10 and breaks(path.parent / "breaks.log") == api


def speed_steps(series):
    """Ratios of the plate's speed between consecutive outputs."""
    v = np.abs(series["velocity_top"])
    return v[1:] / v[:-1]


def test_a_run_reloaded_from_its_checkpoints_keeps_the_plates_speed(tmp_path):
    """The speed is restart state of fix lmpdem/adaptive: after each reload it goes on from where
    it was (at most +10 % per decision), never back to the fast rate."""
    test = adaptive_test(checkpoint_every=1500)
    rule = next(r for r in test.reporters if isinstance(r, AdaptiveRate))
    assert test.every == rule.every, "one decision per output"
    test.run(tmp_path / "cp.h5")
    s = read_results(tmp_path / "cp.h5").series
    speed = np.abs(s["velocity_top"]) / test.gauge.length
    reloads = [i for i, step in enumerate(s["step"]) if step > 0 and step % 1500 < test.every]
    assert any(speed[i - 1] < FAST / 2 for i in reloads), "a reload while the plate was slow"
    r = speed_steps(s)
    assert np.all(r < 1.1 * (1 + 1e-9)) and np.all(r > 0.5 * (1 - 1e-9)), (r.min(), r.max())


def test_adaptive_loading_refusals():
    with pytest.raises(ParameterError, match="loading.adaptive_rate"):
        UniaxialLoading("compression", 1.0, adaptive_rate=0.5)
    with pytest.raises(ParameterError, match="loading.adaptive_rate"):
        UniaxialLoading("compression", 1.0, adaptive_rate=20.0)      # above its range
    sp = build_specimen(small_spec(plate_model="rigid"))
    with pytest.raises(ParameterError, match="plates.model"):
        UniaxialTest(sp, UniaxialLoading("compression", 1.0, adaptive_rate=5.0), Numerics(),
                     RunOutput(progress=False))
