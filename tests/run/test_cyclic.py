"""Cyclic uniaxial loading (loading.cycle_strains, run.protocol.Cyclic): a loop inside the elastic
range gives back the work done on it and leaves no strain; past the peak each unloading is less
stiff than the one before and leaves more plastic strain; every branch ends on an output at its
target, also where a checkpoint falls on that step; bad targets are refused in one line naming
the key; the exported deck run by `lmp` turns where the API run turns."""
import subprocess

import numpy as np
import pytest

from helpers import ROOT, small_spec
from lmpdem import (Numerics, ParameterError, RunOutput, UniaxialLoading, UniaxialTest, build_specimen,
                    read_results)
from lmpdem.engine import runtime
from lmpdem.io import compose, scenefile
from lmpdem.io.export import DECK_NAME, export_deck
from lmpdem.run.cycles import FITTED, MAX_STIFFENING, branches

QUICK = ROOT / "inputs" / "cyclic_compression_quick.toml"


def cyclic_test(rate, targets, **out):
    loading = UniaxialLoading("compression", rate, cycle_strains=targets)
    return UniaxialTest(build_specimen(small_spec()), loading, Numerics(damping=0.08),
                        RunOutput(progress=False, **out))


def turns(series):
    """Step, strain and stress at the end of each branch."""
    ends = [r[-1] for r in branches(series)]
    return series["step"][ends], series["strain"][ends], series["stress"][ends]


def test_an_elastic_loop_gives_back_the_work_and_leaves_no_strain(tmp_path):
    # 0.03 % at 0.1 /s: a third of the peak stress, no bond breaks; the damping then takes
    # 3.8e-4 of the work (1.8e-2 at 1 /s)
    summary = cyclic_test(0.1, (3e-4,)).run(tmp_path / "e.h5")
    s = read_results(tmp_path / "e.h5").series
    assert summary["status_line"].startswith("finished: last cycle") and "untrustworthy" not in summary
    assert summary["n_bonds_broken"] == 0
    top = int(np.argmax(s["W"]))
    assert abs(s["W"][-1]) < 1e-3 * s["W"][top], s["W"][-1] / s["W"][top]
    assert np.abs(s["W"] - s["E_internal"]).max() < 1e-4 * s["W"][top]   # the balance across the turn
    peak, plastic = summary["cycle_peak_strain"][0], summary["cycle_plastic_strain"][0]
    assert -3.1e-4 < peak <= -3e-4
    assert abs(plastic) < 1e-3 * abs(peak), plastic          # measured 3e-5 of it
    assert abs(summary["cycle_damage"][0]) < 0.01            # E_unload = E_0 (measured -0.004)


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    test = compose.uniaxial_test(scenefile.load(QUICK))
    path = tmp_path_factory.mktemp("cyclic") / "q.h5"
    return test, test.run(path), read_results(path).series


def test_past_the_peak_each_unloading_is_softer_and_leaves_more_strain(quick):
    test, summary, s = quick
    targets = test.loading.cycle_strains
    assert len(summary["cycle_damage"]) == len(targets) and len(branches(s)) == 2 * len(targets)
    assert abs(summary["strain_at_peak"]) < targets[2], "the last two loops go past the peak"
    # each loading ends at the first output at its target
    step_strain = test.loading.strain_rate * test.timestep.dt * test.every
    reached = -np.array(summary["cycle_peak_strain"])
    assert np.all((reached >= targets) & (reached < np.array(targets) + step_strain * (1 + 1e-9))), reached
    unload = np.array(summary["cycle_unloading_modulus"])
    assert summary["cycle_unloading_fit"] == [FITTED] * len(targets)
    assert unload[0] == pytest.approx(summary["young_modulus"], rel=0.05)   # the first loop: elastic
    assert np.all(np.diff(unload) <= 0), unload
    assert np.all(np.diff(summary["cycle_damage"]) >= 0) and summary["cycle_damage"][-1] > 0.3
    plastic = -np.array(summary["cycle_plastic_strain"])
    assert np.all(np.diff(plastic) > 0) and plastic[0] < 1e-5, plastic
    # each unloading ends at the first output at zero stress
    _, _, stress = turns(s)
    assert np.all(stress[1::2] >= 0) and summary["stop_reason"] == "last cycle"


def test_a_checkpoint_on_a_turning_step_delays_the_turn_by_one_output(tmp_path):
    """At a checkpoint's step no branch ends (a resumed run goes on in the stage the checkpoint
    was written in): with a checkpoint at the step where the first loading ends, it ends one
    output later, and the run goes on from there without repeating a step."""
    plain = cyclic_test(1.0, (5e-4, 6e-4))
    plain.run(tmp_path / "a.h5")
    first = int(turns(read_results(tmp_path / "a.h5").series)[0][0])
    test = cyclic_test(1.0, (5e-4, 6e-4), checkpoint_every=first)
    assert test.every == plain.every and first % test.every == 0
    summary = test.run(tmp_path / "b.h5")
    s = read_results(tmp_path / "b.h5").series
    assert np.all(np.diff(s["step"]) > 0)
    steps, strains, _ = turns(s)
    assert steps[0] == first + test.every and len(steps) == 4
    assert summary["stop_reason"] == "last cycle" and -strains[2] >= 6e-4


def test_an_unloading_the_specimen_fails_on_is_refused_not_fitted(tmp_path, monkeypatch):
    """With a checkpoint every 20 000 steps the quick run's last unloading falls from 9.3 to 2.7
    MPa over 0.032 % of strain (measured): a line three times as stiff as E_0 (d = -1.99 before
    the fit refused it).  The fitted loops are each at most as stiff as the one before; the
    loops figure names the refused one."""
    from lmpdem.analysis import loops, plots

    path = tmp_path / "c.h5"
    summary = compose.uniaxial_test(scenefile.load(QUICK, ["output.checkpoint_every=20000"])).run(path)
    notes = summary["cycle_unloading_fit"]
    fitted = np.array([n == FITTED for n in notes])
    assert 0 < fitted.sum() < len(notes), notes
    assert all("steeper than an elastic unloading" in n for n in np.array(notes)[~fitted]), notes
    modulus, damage = np.array(summary["cycle_unloading_modulus"]), np.array(summary["cycle_damage"])
    assert np.isnan(modulus[~fitted]).all() and np.isnan(damage[~fitted]).all()
    assert np.all(damage[fitted] >= -MAX_STIFFENING) and np.all(np.diff(modulus[fitted]) <= 0), modulus
    made = {}

    def keep(fig, where, dpi=120):
        made[where.name] = fig
        return where
    monkeypatch.setattr(plots, "_save", keep)
    loops.loop_figure(path, tmp_path, -1.0, "compressive")
    refused = ", ".join(str(k + 1) for k in np.flatnonzero(~fitted))
    assert made["loops.png"].axes[1].get_title() == f"no unloading fit for cycle {refused} (summary: cycle_unloading_fit)"


def test_loops_to_a_stress_target_unloaded_to_a_strain_target_repeated(tmp_path):
    loading = UniaxialLoading("compression", 1.0, cycle_stresses=(4e6,), cycle_repeats=2, unload_strain=1e-4)
    test = UniaxialTest(build_specimen(small_spec()), loading, Numerics(damping=0.08), RunOutput(progress=False))
    summary = test.run(tmp_path / "s.h5")
    s = read_results(tmp_path / "s.h5").series
    rows = branches(s)
    assert len(rows) == 4 and summary["stop_reason"] == "last cycle"
    for up, down in zip(rows[::2], rows[1::2]):
        assert -s["stress"][up[-1]] >= 4e6 > -s["stress"][up[-2]]      # the first output at the target
        assert -s["strain"][down[-1]] <= 1e-4 < -s["strain"][down[-2]]
    assert np.isnan(summary["cycle_plastic_strain"]).all(), "no unloading reached zero stress"


def test_bad_targets_are_refused_in_one_line_naming_the_key():
    cases = [({"cycle_strains": (1e-3, 2e-3), "unload_strain": 1.5e-3}, "loading.unload_strain"),
             ({"cycle_stresses": (5e6,), "unload_stress": 6e6}, "loading.unload_stress"),
             ({"cycle_strains": (1e-3,), "cycle_stresses": (5e6,)}, "loading.cycle_strains"),
             ({"cycle_strains": (1e-3,), "stop_fraction": 0.3}, "loading.stop_fraction"),
             ({"cycle_strains": (1e-3,), "adaptive_rate": 5.0}, "loading.adaptive_rate"),
             ({"cycle_strains": (1e-3, 5e-3), "final_strain": 4e-3}, "loading.cycle_strains"),
             ({"cycle_strains": (-1e-3,)}, "loading.cycle_strains"),
             ({"cycle_strains": (1e-3,), "cycle_repeats": 0}, "loading.cycle_repeats"),
             ({"unload_strain": 1e-4}, "loading.unload_strain")]
    for kw, key in cases:
        with pytest.raises(ParameterError, match=key) as err:
            UniaxialLoading("compression", 1.0, **kw)
        assert "\n" not in str(err.value), kw
    # in a scene file, before anything is packed; platens move at one speed for the whole run
    with pytest.raises(ParameterError, match=r"loading.unload_strain = 0.002 must be below") as err:
        scenefile.load(QUICK, ["loading.unload_strain=0.002"])
    with pytest.raises(ParameterError, match="plates.model = 'wall'"):
        scenefile.load(QUICK, ["plates.model=wall"])


def thermo_blocks(log):
    """Step, strain and stress of every thermo table of a LAMMPS log (one per run command)."""
    rows, names = [], None
    for line in log.read_text().splitlines():
        words = line.split()
        if words[:1] == ["Step"]:
            names = words
        elif names and words[:1] == ["Loop"]:
            names = None
        elif names and len(words) == len(names):
            rows.append([float(w) for w in words])
    table = np.array(rows).T
    return {"step": table[0], "strain": table[3], "stress": table[2]}


def test_the_exported_deck_run_by_lmp_turns_where_the_api_run_turns(tmp_path):
    test = cyclic_test(1.0, (1e-3, 2e-3))
    test.run(tmp_path / "api.h5")
    s = read_results(tmp_path / "api.h5").series
    path, _ = export_deck(test.deck(), tmp_path / "deck")
    subprocess.run([str(runtime.lmp_executable()), "-in", DECK_NAME, "-log", "log.lammps", "-screen", "none"],
                   cwd=path.parent, check=True, timeout=600)
    lmp = thermo_blocks(path.parent / "log.lammps")
    # lmp's thermo (every output, and each run's first and last step) at the API's outputs
    at = {int(step): k for k, step in enumerate(lmp["step"])}
    rows = [at[int(step)] for step in s["step"]]
    for key in ("strain", "stress"):   # thermo_modify format float %.15g
        np.testing.assert_allclose(lmp[key][rows], s[key], rtol=1e-12, atol=1e-6 if key == "stress" else 1e-18)
    api_log = (tmp_path / "api.run" / "breaks.log").read_text().splitlines()[1:]
    lmp_log = (path.parent / "breaks.log").read_text().splitlines()[1:]

    def strip_time(lines):   # LAMMPS sums elapsed time once per run command
        return [ln.split()[:1] + ln.split()[2:] for ln in lines]
    assert len(api_log) > 10 and strip_time(lmp_log) == strip_time(api_log)


def test_export_yade_refuses_a_cyclic_program_before_writing_anything(tmp_path):
    from lmpdem.io.yade_script import write_yade

    with pytest.raises(ParameterError, match="export-yade writes a monotonic test; a cyclic program"):
        write_yade(cyclic_test(1.0, (1e-3,)), tmp_path / "case.py")
    assert not any(tmp_path.iterdir())
