"""pair_style lmpdem/contact against closed forms: unbonded spheres R_A = 1 mm, R_B = 2 mm,
K_n = 2e7 N/m, K_s = 4e6 N/m, tan 30 deg.  Kinematic drive (fix move, spins set and not
integrated): forces follow from the prescribed motion, tolerance 1e-9 relative (round-off)."""
import numpy as np
import pytest

from plugin_helpers import (EC, KN, KS, NUC, RA, RB, TANMU, header, new_lammps, per_atom, tallies,
                            two_spheres)

RTOL = 1e-9


@pytest.fixture
def L():
    lmp = new_lammps()
    yield lmp
    lmp.close()


def test_contact_normal_stiffness_and_opening(L):
    two_spheres(L, gap=1e-7, bonded=False)
    L.commands_list(["fix ma a move linear 0 0 0 units box",
                     "fix mb b move linear -0.01 0 0 units box", "run 5000"])   # 5e-7 m
    x, f = per_atom(L, "x"), per_atom(L, "f")
    delta = RA + RB - (x[1, 0] - x[0, 0])
    assert delta == pytest.approx(4e-7, rel=1e-6)
    assert f[1, 0] == pytest.approx(KN * delta, rel=RTOL) and f[0, 0] == pytest.approx(-KN * delta, rel=RTOL)
    t = tallies(L, "cc")
    assert t["E_n"] == pytest.approx(0.5 * KN * delta**2, rel=RTOL) and t["n_contacts"] == 1
    L.commands_list(["fix mb b move linear 0.01 0 0 units box", "run 4500"])     # apart again
    assert np.abs(per_atom(L, "f")).max() == 0.0
    t = tallies(L, "cc")
    assert t["n_contacts"] == 0 and t["E_n"] == 0.0 and t["E_s"] == 0.0


def test_excluded_bonded_pair_gets_no_pair_force(L):
    """Bonded with 2 um overlap at r0: the pair style must not add K_n delta on top."""
    two_spheres(L, gap=-2e-6, bonded=True)
    L.commands_list(["fix ma all move linear 0 0 0 units box", "run 10"])
    assert np.abs(per_atom(L, "f")).max() < 1e-12
    assert tallies(L, "cc")["n_contacts"] == 0


def test_sliding_friction_with_rebuilds_and_sorting(L):
    """Pressed to F_n = 50 N, contact points slid by spinning both spheres: F_s = K_s r w t
    until F_n tan mu, then capped; dissipation per slipping step F_cap dF / K_s (the slip times
    the capped force, consistent with the integrator).
    Neighbour lists are rebuilt and atoms sorted every step: the history must follow."""
    two_spheres(L, gap=0.0, bonded=False)
    L.commands_list(["neigh_modify every 1 delay 0 check no", "atom_modify sort 1 0.0005",
                     "fix ma a move linear 0 0 0 units box",
                     "fix mb b move linear -0.025 0 0 units box", "run 10000", "unfix mb"])  # 2.5 um
    fn = per_atom(L, "f")[1, 0]
    assert fn == pytest.approx(KN * 2.5e-6, rel=1e-6)
    r = RA + RB - 2.5e-6
    cap = fn * TANMU
    dF = 0.01
    dt = 1e-8
    w = dF / (KS * r * dt)
    L.commands_list([f"set atom 1 omega 0 0 {w}", f"set atom 2 omega 0 0 {w}", "run 2000"])
    f = per_atom(L, "f")[1]
    assert f[1] == pytest.approx(KS * r * w * dt * 2000, rel=RTOL)       # 20 N, still elastic
    assert f[0] == pytest.approx(fn, rel=RTOL)
    assert tallies(L, "cc")["D_friction"] == 0.0
    nelastic = int(np.floor(cap / dF)) - 2000                          # steps until the cap
    L.command(f"run {nelastic + 500}")
    f = per_atom(L, "f")[1]
    assert f[1] == pytest.approx(cap, rel=RTOL)
    trial_first = (2000 + nelastic + 1) * dF                          # first capped step
    # integrator-consistent dissipation (F_trial - F_cap) (F_prev + F_cap) / 2K_s
    drop_first = (trial_first - cap) * (trial_first - dF + cap) / (2 * KS)
    drop = dF * cap / KS                                               # F_cap x slip
    t = tallies(L, "cc")
    assert t["D_friction"] == pytest.approx(drop_first + 499 * drop, rel=1e-6)
    assert t["E_s"] == pytest.approx(cap**2 / (2 * KS), rel=RTOL)
    # torques: tau = -a n x F_s with a = R - delta/2
    tq = per_atom(L, "torque")
    delta = 2.5e-6
    assert tq[0, 2] == pytest.approx(-(RA - delta / 2) * cap, rel=1e-8)
    assert tq[1, 2] == pytest.approx(-(RB - delta / 2) * cap, rel=1e-8)


def _contact_rows(L):
    a = L.numpy.extract_compute("cl", 2, 2)              # LMP_STYLE_LOCAL, LMP_TYPE_ARRAY
    return np.zeros((0, 4)) if a is None else np.atleast_2d(np.array(a))


def test_contact_local_lists_the_stored_contact_force(L):
    """compute lmpdem/contact/local: id_A, id_B, F_n = K_n delta, |F_s| = the capped spring;
    reading it must not advance the history (the next evaluation gives the same force)."""
    two_spheres(L, gap=0.0, bonded=False)
    L.commands_list(["compute cl all lmpdem/contact/local",
                     "fix ma a move linear 0 0 0 units box",
                     "fix mb b move linear -0.025 0 0 units box", "run 10000", "unfix mb",
                     "set atom 1 omega 0 0 5e3", "set atom 2 omega 0 0 5e3", "run 3000"])
    rows = _contact_rows(L)
    assert rows.shape == (1, 4)
    ida, idb, fn, fs = rows[0]
    x, f = per_atom(L, "x"), per_atom(L, "f")[1]
    delta = RA + RB - np.linalg.norm(x[1] - x[0])
    assert (ida, idb) == (1.0, 2.0)
    assert fn == pytest.approx(KN * delta, rel=RTOL) and fn == pytest.approx(f[0], rel=RTOL)
    assert fs == pytest.approx(abs(f[1]), rel=RTOL) and fs == pytest.approx(fn * TANMU, rel=RTOL)
    L.command("run 0")
    assert per_atom(L, "f")[1] == pytest.approx(f, rel=RTOL)


def test_contact_local_is_empty_for_a_bonded_pair(L):
    two_spheres(L, gap=-2e-6, bonded=True)
    L.commands_list(["compute cl all lmpdem/contact/local",
                     "fix ma all move linear 0 0 0 units box", "run 1"])
    assert _contact_rows(L).shape == (0, 4)


def spreading_pack(L, newton="on off"):
    """125 unbonded spheres (diameters 2 mm +- 1 %) on a 2 mm lattice, spinning: the
    overlapping pairs push apart, contacts slide, open and new ones close; neighbour lists
    are rebuilt and atoms sorted every step."""
    L.commands_list([c if not c.startswith("newton") else f"newton {newton}"
                     for c in header(dim=3, half_box=0.01, ntypes=1)])
    L.commands_list([
        "lattice sc 0.002 origin 0.5 0.5 0.5",
        "region pack block -2 3 -2 3 -2 3 units lattice",
        "create_atoms 1 region pack",
        "variable d atom 2e-3*(1+0.01*sin(7.1*id))",
        "set group all diameter v_d",
        "set group all density 2500",
        "variable wx atom 2e4*sin(id*3.3)",
        "variable wy atom 2e4*sin(id*5.7)",
        "variable wz atom 2e4*sin(id*1.9)",
        "set group all omega v_wx v_wy v_wz",
        "pair_style lmpdem/contact",
        f"pair_coeff * * {EC} {NUC} {TANMU}",
        "compute cc all lmpdem/contact",
        "neigh_modify every 1 delay 0 check no",
        "atom_modify sort 1 0.002",
        "timestep 1e-8",
        "fix integ all nve/sphere",
        "thermo_style custom step c_cc[4]",
        "run 0",
    ])


def contact_history(L):
    """{(tag, partner tag): (F_s, previous normal)} from every atom's slots, as stored."""
    h = per_atom(L, "d2_lmpdem_contact_hist")
    out = {}
    for i, row in enumerate(h):
        nc = int(row[0])
        assert not row[1 + 7 * nc:].any()                   # slots past the count are clear
        for k in range(nc):
            s = row[1 + 7 * k: 8 + 7 * k]
            key = (i + 1, int(s[0]))
            assert key not in out                           # one slot per partner
            out[key] = tuple(s[1:])
    return out


def test_each_contact_once_for_both_atoms(L):
    """The list holds each pair once and one evaluation acts on both atoms: the forces sum to
    zero and so do the moments (torque + x cross f: both lever arms end at one contact point),
    every contact's two history copies are identical, and it is counted once."""
    spreading_pack(L)
    n0 = tallies(L, "cc")["n_contacts"]
    L.command("run 400")
    t = tallies(L, "cc")
    assert n0 > 150 and 0 < t["n_contacts"] < n0           # contacts opened, some remain
    assert t["D_friction"] > 0.0                            # and slid
    x, f, tq = per_atom(L, "x"), per_atom(L, "f"), per_atom(L, "torque")
    assert np.abs(f.sum(axis=0)).max() <= 1e-12 * np.abs(f).sum()
    moment = tq + np.cross(x, f)
    assert np.abs(moment.sum(axis=0)).max() <= 1e-12 * np.abs(moment).sum()
    hist = contact_history(L)
    assert len(hist) == 2 * t["n_contacts"]
    for (a, b), values in hist.items():
        assert hist[(b, a)] == values


def test_newton_pair_setting_changes_nothing():
    """The style asks for its list without newton whatever newton_pair says: on or off, the
    same bits."""
    runs = []
    for newton in ("on off", "off off"):
        L = new_lammps()
        spreading_pack(L, newton)
        L.command("run 300")
        runs.append([per_atom(L, k) for k in ("x", "v", "omega", "f", "torque")])
        L.close()
    for a, b in zip(*runs):
        assert np.array_equal(a, b)
