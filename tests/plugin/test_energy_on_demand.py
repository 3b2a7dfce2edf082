"""The bond and pair styles tally their elastic energies only on steps that read them (a request
of compute lmpdem/bond or lmpdem/contact, a run's setup or last step); where read, the values
are those of tallying at every step, bit for bit, and a read on a step that did not tally them
is an error, not a stale value."""
import pytest

from plugin_helpers import cluster_deck, new_lammps, run_lmp, tallies, two_spheres, write_cluster

ENERGIES = "c_cb[1] c_cb[2] c_cc[1] c_cc[2]"


def _energies(tmp_path, name, every_step):
    """Energies every 100 steps of the breaking cluster; every_step: thermo asks every step."""
    w = tmp_path / name
    w.mkdir()
    write_cluster(w / "cluster.data")
    ask = f"fix ae all ave/time 100 1 100 {ENERGIES} file energies.txt format ' %.17g'\n"
    if every_step:
        ask += f"thermo_style custom step {ENERGIES}\nthermo 1\n"
    deck = cluster_deck(nsteps=0) + ask + "run 1000\nrun 1000 pre no post no\n"
    run_lmp(deck, w)
    return (w / "energies.txt").read_text()


def test_read_energies_equal_tallied_every_step(tmp_path):
    sparse = _energies(tmp_path, "sparse", every_step=False)
    dense = _energies(tmp_path, "dense", every_step=True)
    assert sparse == dense
    rows = [line.split() for line in sparse.splitlines() if not line.startswith("#")]
    assert len(rows) == 21 and float(rows[-1][1]) > 0 and float(rows[-1][3]) > 0


def test_read_between_runs_is_current():
    """Python reads between runs: the last step of a run tallies (bond compressed by a push)."""
    L = new_lammps()
    two_spheres(L, gap=-1e-6)
    L.commands_list(["fix nve all lmpdem/nve/sphere", "velocity b set -0.01 0 0", "run 50"])
    e50 = tallies(L)["E_n"]
    L.command("run 50 pre no post no")
    assert tallies(L)["E_n"] > e50 > 0


def test_stale_read_is_an_error():
    L = new_lammps()
    two_spheres(L, gap=-1e-6)
    L.commands_list(["fix nve all lmpdem/nve/sphere", "velocity b set -0.01 0 0", "run 50",
                     "reset_timestep 20"])
    with pytest.raises(Exception, match="last tallied on step 50"):
        tallies(L)


def _peaks_on_energy(tallies_kw):
    """A peaks fix reading the bond energy every step, with the tallies keyword given."""
    L = new_lammps()
    two_spheres(L, gap=-1e-6)
    L.commands_list(["fix nve all lmpdem/nve/sphere", "velocity b set -0.01 0 0",
                     "variable e equal c_cb[1]",
                     f"fix pk all lmpdem/peaks 1 v_e 0.05 0.25{tallies_kw}", "run 50"])
    return L


def test_watch_fix_wraps_its_variable_so_energies_are_tallied():
    L = _peaks_on_energy("")
    assert L.numpy.extract_fix("pk", 0, 1, 0) == tallies(L)["E_n"] > 0   # last step: the maximum


def test_watch_fix_with_tallies_no_asks_for_no_energy():
    """`tallies no` (lmpdem's peaks fix on the plate forces) leaves energy steps to their readers:
    a variable that reads one anyway is an error, not a stale value."""
    with pytest.raises(Exception, match="tallied"):
        _peaks_on_energy(" tallies no")
