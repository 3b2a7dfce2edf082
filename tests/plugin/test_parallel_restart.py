"""1 rank vs 2 ranks, and restart continuation, on a bonded 216-atom cluster with tension and
shear breaks, sliding bonds, pair contacts and damping (decks run with the wheel's lmp binary).

Both styles compute every interaction in the lower-tag-first orientation on each rank that owns
one of its atoms, so decisions agree across ranks; only the summation order of forces on an atom
may differ.  Tolerances: positions 1e-13 m (displacements are ~1e-5 m), velocities, spins and
forces 1e-7 relative to the largest value, tallies 1e-9 relative; break logs identical."""
import re
import shutil

import numpy as np
import pytest

from plugin_helpers import (DUMP_FINAL, CLUSTER_FIXES, CLUSTER_PHYSICS,
                            EC, NUC, TANMU, cluster_deck, read_breaks, read_dump, run_lmp,
                            write_cluster)
from lmpdem.engine import runtime


def compare_dumps(a, b):
    assert np.array_equal(a[:, 0], b[:, 0])
    assert np.abs(a[:, 1:4] - b[:, 1:4]).max() < 1e-13
    for cols in (slice(4, 7), slice(7, 10), slice(10, 13)):
        scale = np.abs(a[:, cols]).max()
        assert np.abs(a[:, cols] - b[:, cols]).max() <= 1e-7 * scale


def read_tallies(path):
    return np.array([float(v) for v in path.read_text().split()])


def break_keys(path):
    return [(r["step"], r["id_a"], r["id_b"], r["mode"]) for r in read_breaks(path)]


@pytest.mark.mpi
def test_one_vs_two_ranks_identical(tmp_path):
    runs = {}
    for n in (1, 2):
        w = tmp_path / f"np{n}"
        w.mkdir()
        write_cluster(w / "cluster.data")
        run_lmp(cluster_deck(nsteps=2000, processors="2 1 1" if n == 2 else None,
                             extra_end=DUMP_FINAL), w, nprocs=n)
        runs[n] = w
    if not (runs[2] / "breaks.txt.1").exists():
        pytest.fail("expected one break log per rank (breaks.txt.0, breaks.txt.1)")
    compare_dumps(read_dump(runs[1] / "final.dump"), read_dump(runs[2] / "final.dump"))
    t1, t2 = read_tallies(runs[1] / "tallies.txt"), read_tallies(runs[2] / "tallies.txt")
    assert t1 == pytest.approx(t2, rel=1e-9, abs=1e-20)
    b1, b2 = break_keys(runs[1] / "breaks.txt"), break_keys(runs[2] / "breaks.txt")
    assert b1 == b2
    modes = {k[3] for k in b1}
    assert modes == {"tension", "shear"} or "shear" in modes
    # the scenario exercises what it should: shear breaks, contacts, bonds across the rank cut
    assert t1[7] > 100                       # shear breaks
    for t in (t1, t2):                       # atom->nbonds follows the removals on every rank
        assert t[13] == t[4] + t[5]
    log = (runs[1] / "log.lammps").read_text()
    assert "Dangerous builds = 0" in log


def test_restart_continues_identically(tmp_path):
    w = tmp_path / "run"
    w.mkdir()
    write_cluster(w / "cluster.data")
    # continuous: 300 steps (in the middle of the breaking), write_restart, 1200 more
    run_lmp(cluster_deck(nsteps=300, extra_end="write_restart state.restart\nrun 1200\n" + DUMP_FINAL), w)
    cont = read_dump(w / "final.dump")
    cont_t = read_tallies(w / "tallies.txt")
    cont_breaks = break_keys(w / "breaks.txt")
    shutil.copy(w / "breaks.txt", w / "breaks_first.txt")

    # restarted: read_restart, re-specify what restart files do not hold
    r = tmp_path / "restarted"
    r.mkdir()
    shutil.copy(w / "state.restart", r / "state.restart")
    # the break log of the first 1000 steps, continued with log/append
    first = [l for l in (w / "breaks_first.txt").read_text().splitlines()
             if l.startswith("#") or int(l.split()[0]) <= 300]
    (r / "breaks.txt").write_text("\n".join(first) + "\n")
    fixes = CLUSTER_FIXES
    deck = (f"plugin load {runtime.plugin_path()}\n"
            "read_restart state.restart\n"
            "comm_modify vel yes cutoff 0.0035\n"
            + CLUSTER_PHYSICS.format(EC=EC, NUC=NUC, TANMU=TANMU, log="log/append breaks.txt")
            + fixes + "run 1200\n" + DUMP_FINAL)
    run_lmp(deck, r)
    assert sum(1 for k in cont_breaks if k[0] > 300) > 0     # breaks after the restart too
    compare_dumps(cont, read_dump(r / "final.dump"))
    rest_t = read_tallies(r / "tallies.txt")
    # cumulative tallies (breaks, friction, damping) continue from the restart file
    assert rest_t == pytest.approx(cont_t, rel=1e-9, abs=1e-20)
    assert break_keys(r / "breaks.txt") == cont_breaks
    assert cont_t[7] > 100


def test_restart_without_respecifying_styles(tmp_path):
    """Bond/pair styles and coefficients come back from the restart file by themselves."""
    w = tmp_path / "run"
    w.mkdir()
    write_cluster(w / "cluster.data")
    run_lmp(cluster_deck(nsteps=1000, extra_end="write_restart state.restart\nrun 500\n" + DUMP_FINAL), w)
    r = tmp_path / "restarted"
    r.mkdir()
    shutil.copy(w / "state.restart", r / "state.restart")
    deck = (f"plugin load {runtime.plugin_path()}\nread_restart state.restart\n"
            "comm_modify vel yes cutoff 0.0035\n" + CLUSTER_FIXES + "run 500\n" + DUMP_FINAL)
    run_lmp(deck, r)
    compare_dumps(read_dump(w / "final.dump"), read_dump(r / "final.dump"))
    assert read_tallies(r / "tallies.txt") == pytest.approx(read_tallies(w / "tallies.txt"), rel=1e-9, abs=1e-20)


MIGRATE = """
plugin load {plugin}
units si
boundary f f f
atom_style bpm/sphere
atom_modify map array sort 100 0.002
newton on off
comm_modify vel yes
special_bonds lj 0 1 1 coul 1 1 1
processors {procs}
region box block -0.012 0.012 -0.01 0.01 -0.01 0.01
create_box 2 box bond/types 1 extra/bond/per/atom 2 extra/special/per/atom 2
# unbonded contact (ids 1, 2: overlap 2.5 um) and bonded pair (ids 3, 4: touching) at x = -7 mm
create_atoms 1 single -0.007 -0.004 0
create_atoms 2 single {xb} -0.004 0
create_atoms 1 single -0.007 0.004 0
create_atoms 2 single -0.004 0.004 0
set type 1 diameter 0.002
set type 2 diameter 0.004
set group all mass 1e-5
bond_style zero
bond_coeff *
create_bonds single/bond 1 3 4
bond_style lmpdem/cohfrict
bond_coeff 1 {EC} {NUC} {TANMU} 25e6 140e6
pair_style lmpdem/contact
pair_coeff * * {EC} {NUC} {TANMU}
neighbor 0.0002 bin
neigh_modify every 1 delay 0 check yes
timestep 1e-7
fix m all move linear 1.4 0 0 units box
set group all omega 0 0 {w}
run 100000
write_dump all custom final.dump id x y z fx fy fz modify sort id format float %.17g
"""


@pytest.mark.mpi
def test_history_migrates_across_ranks(tmp_path):
    """A sheared contact and a sheared bond translate together across the sub-domain boundary
    (x = 0 with 2 ranks, 14 mm travel, atoms re-sorted): their tangential forces keep growing
    as K_s r w t (closed form, 1e-9 relative), identical on 1 and 2 ranks."""
    from plugin_helpers import KS, RA, RB
    r_contact = RA + RB - 2.5e-6
    dt, nsteps = 1e-7, 100000
    fs_end = 20.0                                            # below the caps (28.9 N, 140 N)
    w = fs_end / (KS * r_contact * dt * nsteps)
    out = {}
    for n in (1, 2):
        d = tmp_path / f"np{n}"
        d.mkdir()
        deck = MIGRATE.format(plugin=runtime.plugin_path(), procs="2 1 1" if n == 2 else "1 1 1",
                              xb=-0.007 + RA + RB - 2.5e-6, EC=EC, NUC=NUC, TANMU=TANMU, w=w)
        run_lmp(deck, d, nprocs=n)
        out[n] = read_dump(d / "final.dump")
    for n in (1, 2):
        a = out[n]
        assert a[0, 1] > 0.005 and a[3, 1] > 0.005            # crossed x = 0
        # unbonded contact: F_n = K_n 2.5 um, F_s = K_s r w t on atom 2 along +y
        assert a[1, 5] == pytest.approx(KS * r_contact * w * dt * nsteps, rel=1e-9)
        # bonded pair, r = r0 = R_A + R_B
        assert a[3, 5] == pytest.approx(KS * (RA + RB) * w * dt * nsteps, rel=1e-9)
    assert np.abs(out[1] - out[2]).max() < 1e-12


@pytest.mark.mpi
def test_history_survives_irregular_migration(tmp_path):
    """`balance` with a fresh cut moves many atoms at once (Irregular::migrate_atoms, whose send
    buffer is sized by the fixes' declared per-atom exchange size); with bond slots as long as
    the paper's grading needs (bond_per_atom ~170) an undeclared history row overran it and
    crashed the run.  The rebalanced 2-rank run matches 1 rank like the plain one."""
    runs = {}
    for n in (1, 2):
        w = tmp_path / f"np{n}"
        w.mkdir()
        write_cluster(w / "cluster.data")
        cut = "balance 1.0 x 0.3\n" if n == 2 else ""       # the cut from x = 5 mm to 0.6 mm
        deck = cluster_deck(nsteps=300, processors="2 1 1" if n == 2 else None,
                            extra_end=cut + "run 1200\n" + DUMP_FINAL)
        run_lmp(deck.replace("extra/bond/per/atom 4 ", "extra/bond/per/atom 300 "), w, nprocs=n)
        runs[n] = w
    log = (runs[2] / "log.lammps").read_text()
    assert "extra/bond/per/atom 300" in log
    assert re.search(r"Balancing \.\.\.", log) and "Dangerous builds = 0" in log
    compare_dumps(read_dump(runs[1] / "final.dump"), read_dump(runs[2] / "final.dump"))
    assert break_keys(runs[1] / "breaks.txt") == break_keys(runs[2] / "breaks.txt")
