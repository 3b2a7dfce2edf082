"""bond_style lmpdem/cohfrict against closed forms (two spheres R_A = 1 mm, R_B = 2 mm, paper
material: K_n = 2e7 N/m, K_s = 4e6 N/m, F_t = 25 N, F_c = 140 N, tan 30 deg).

Most cases are kinematic: positions driven by fix move, spins set and not integrated, so the bond
law is tested alone and the expected forces follow from the prescribed motion exactly; only
round-off separates measurement from closed form (tolerances 1e-9 relative unless stated)."""
import math

import numpy as np
import pytest

from plugin_helpers import (EC, FC, FT, KN, KS, RA, RB, TANMU, header, material_cmds, new_lammps,
                            per_atom, read_breaks, sphere_mass, tallies, two_spheres)

RTOL = 1e-9


@pytest.fixture
def L():
    lmp = new_lammps()
    yield lmp
    lmp.close()


def force_on_b(L):
    return per_atom(L, "f")[1]


def run_until(L, cond, max_steps, chunk=1):
    """Advance `chunk` steps at a time until cond() holds; returns the number of steps run."""
    n = 0
    while n < max_steps:
        L.command(f"run {chunk} pre no post no")
        n += chunk
        if cond():
            return n
    raise AssertionError("condition not reached")


def test_normal_stiffness_tension_and_compression(L):
    two_spheres(L)
    L.commands_list(["fix ma a move linear 0 0 0 units box", "run 0"])
    for v, nsteps in ((0.01, 5000), (-0.01, 10000)):       # 1e-10 m per step
        L.commands_list([f"fix mb b move linear {v} 0 0 units box", f"run {nsteps}"])
        x = per_atom(L, "x")
        u = x[1, 0] - x[0, 0] - (RA + RB)                   # extension
        f = per_atom(L, "f")
        assert f[1, 0] == pytest.approx(-KN * u, rel=RTOL)  # F_n = K_n (r0 - r), on B along +n
        assert f[0, 0] == pytest.approx(KN * u, rel=RTOL)
        assert np.allclose(f[:, 1:], 0.0, atol=1e-12)
        t = tallies(L)
        assert t["E_n"] == pytest.approx(0.5 * KN * u * u, rel=RTOL)
        assert t["E_s"] < 1e-30 and t["n_intact"] == 1 and t["n_sliding"] == 0
    assert u == pytest.approx(-5e-7, rel=1e-6)              # ended in compression


def _pull_to_tension_break(L, tmp_path, style_args):
    """Bond with an initial overlap of 2 um, pulled slowly (K_n v dt = 2e-4 N per step) until it
    breaks at the first step with -F_n >= 25 N; the break step carries no force."""
    log = tmp_path / "breaks.txt"
    two_spheres(L, gap=-2e-6, log=log, style_args=style_args)
    L.commands_list(["fix ma a move linear 0 0 0 units box", "run 0",
                     "displace_atoms b move 1.24e-6 0 0 units box",        # F_n = -24.8 N
                     "fix mb b move linear 0.001 0 0 units box", "run 950"])   # 1e-11 m / step
    assert tallies(L)["n_intact"] == 1
    run_until(L, lambda: tallies(L)["n_tension"] == 1, 200)
    assert np.allclose(per_atom(L, "f"), 0.0, atol=0.0)      # no force on the break step
    (row,) = read_breaks(log)
    assert row["mode"] == "tension" and (row["id_a"], row["id_b"]) == (1, 2)
    dF = KN * 1e-11
    assert FT <= -row["fn"] <= FT + dF * (1 + 1e-6)           # exact criterion, step resolution
    # released energy consistent with the integrator: F_n(n) F_n(n-1) / 2K_n (the force of the
    # previous step was dF smaller in magnitude), not F_n^2 / 2K_n
    assert row["energy"] == pytest.approx(row["fn"] * (row["fn"] + dF) / (2 * KN), rel=RTOL)
    t = tallies(L)
    assert t["E_released"] == pytest.approx(row["energy"], rel=RTOL)
    assert t["E_released_tension"] == pytest.approx(row["energy"], rel=RTOL)
    return t


def test_tension_break_keeps_a_contact_from_r0_while_overlapping(L, tmp_path):
    """Default (tension contact): the still-overlapping pair stays a cohesionless contact measured
    from r0 — no push at the hand-over; pressed back below r0 it carries K_n (r0 - r); it ends when
    the spheres separate, and only then is the pair style's ordinary contact possible."""
    t = _pull_to_tension_break(L, tmp_path, "")
    assert t["n_intact"] == 0 and t["n_sliding"] == 1
    r0 = RA + RB - 2e-6
    L.command("run 1 pre no post no")
    assert np.allclose(force_on_b(L), 0.0, atol=0.0)          # r > r0: no tension, no push
    assert tallies(L, "cc")["n_contacts"] == 0
    # press back by 2 um: r < r0, compressive only, measured from r0
    L.commands_list(["unfix mb", "displace_atoms b move -2e-6 0 0 units box", "run 1 post no"])
    x = per_atom(L, "x")
    r = x[1, 0] - x[0, 0]
    assert r < r0
    assert force_on_b(L)[0] == pytest.approx(KN * (r0 - r), rel=RTOL)
    assert tallies(L)["n_sliding"] == 1
    # separate beyond R_A + R_B: the contact ends, no force, the bond is gone
    L.commands_list(["displace_atoms b move 4e-6 0 0 units box", "run 1 post no"])
    t = tallies(L)
    assert t["n_sliding"] == 0 and L.extract_global("nbonds") == 0
    assert np.allclose(force_on_b(L), 0.0, atol=0.0)


def test_tension_break_end_hands_over_to_the_pair_style(L, tmp_path):
    """tension end (YADE's rule): the interaction ends at once; since the spheres still overlap,
    the pair style pushes with K_n (R_A + R_B - r) at the next step."""
    t = _pull_to_tension_break(L, tmp_path, "tension end")
    assert t["n_intact"] == 0 and t["n_sliding"] == 0
    assert L.extract_global("nbonds") == 0
    L.command("run 1 pre no post no")
    x = per_atom(L, "x")
    delta = RA + RB - (x[1, 0] - x[0, 0])
    assert delta > 0.7e-6
    assert force_on_b(L)[0] == pytest.approx(KN * delta, rel=RTOL)    # pair contact, same K_n
    assert tallies(L, "cc")["n_contacts"] == 1


def spin_both(L, w):
    # no integrator: centres stay, spins stay; the contact points slide by r w dt per step
    L.commands_list([f"set atom 1 omega 0 0 {w}", f"set atom 2 omega 0 0 {w}"])


def test_pure_shear_break_at_C_Rmin2(L, tmp_path):
    """Counter-sliding contact points with fixed centres: F_s = K_s r w t exactly, F_n = 0.
    Initial overlap 1 um so that the sliding contact persists after the break."""
    log = tmp_path / "breaks.txt"
    two_spheres(L, gap=-1e-6, log=log)
    r = RA + RB - 1e-6
    dt = 1e-8
    w_fast = 130.0013 / (KS * r * dt * 1000)                   # 130 N after 1000 steps
    spin_both(L, w_fast)
    L.command("run 1000")
    f = force_on_b(L)
    assert f[1] == pytest.approx(KS * r * w_fast * dt * 1000, rel=1e-9)
    assert abs(f[0]) < 1e-9
    w_slow = 0.01 / (KS * r * dt)                            # 0.01 N per step
    spin_both(L, w_slow)
    run_until(L, lambda: tallies(L)["n_shear"] == 1, 1200, chunk=10)
    (row,) = read_breaks(log)
    assert row["mode"] == "shear"
    assert FC < row["fs"] <= FC + 0.01 * (1 + 1e-6)
    assert abs(row["fn"]) < 1e-9
    # released: all stored shear energy (cap F_n tan mu = 0)
    # (the force of the previous step was 0.01 N smaller: F_s(n) F_s(n-1) / 2K_s)
    assert row["energy"] == pytest.approx(row["fs"] * (row["fs"] - 0.01) / (2 * KS), rel=1e-7)
    t = tallies(L)
    assert t["n_sliding"] == 1 and t["n_intact"] == 0 and L.extract_global("nbonds") == 1
    assert t["E_released_shear"] == pytest.approx(row["energy"], rel=RTOL)
    assert np.allclose(force_on_b(L), 0.0, atol=1e-9)         # |F_s| <= F_n tan mu = 0


@pytest.mark.parametrize("overlap", [0.0, 1e-6])
def test_shear_break_under_held_compression_then_sliding(L, tmp_path, overlap):
    """F_n = 50 N held; break at |F_s| > C R^2 + F_n tan mu; afterwards |F_s| = F_n tan mu and
    F_n is unchanged across the break (with an initial overlap r0 < R_A + R_B too)."""
    log = tmp_path / "breaks.txt"
    two_spheres(L, gap=-overlap, log=log)
    dt = 1e-8
    L.commands_list(["fix ma a move linear 0 0 0 units box", "run 0",
                     "fix mb b move linear -0.025 0 0 units box", "run 10000",  # -2.5 um
                     "unfix mb"])
    fn_held = force_on_b(L)[0]
    assert fn_held == pytest.approx(50.0, rel=1e-6)
    r = (per_atom(L, "x")[1] - per_atom(L, "x")[0])[0]
    limit = FC + fn_held * TANMU
    w_fast = (limit - 2.0013) / (KS * r * dt * 1000)
    spin_both(L, w_fast)
    L.command("run 1000")
    dfs = 0.005
    spin_both(L, dfs / (KS * r * dt))
    before = force_on_b(L)
    run_until(L, lambda: tallies(L)["n_shear"] == 1, 1000)
    after = force_on_b(L)
    (row,) = read_breaks(log)
    assert row["mode"] == "shear"
    assert limit < row["fs"] <= limit + dfs * (1 + 1e-6)
    assert after[0] == pytest.approx(before[0], rel=RTOL)    # normal force continuous
    cap = fn_held * TANMU
    assert after[1] == pytest.approx(cap, rel=RTOL)          # capped on the break step
    # dissipation consistent with the integrator: (F_trial - F_cap) (F_prev + F_cap) / 2K_s
    assert row["energy"] == pytest.approx((row["fs"] - cap) * (row["fs"] - dfs + cap) / (2 * KS), rel=1e-7)
    # keep sliding: trial cap + dfs from a previous force at the cap: F_cap * slip per step
    d0 = tallies(L)["D_friction"]
    L.command("run 100")
    assert force_on_b(L)[1] == pytest.approx(cap, rel=RTOL)
    assert force_on_b(L)[0] == pytest.approx(fn_held, rel=RTOL)
    drop = dfs * cap / KS
    t = tallies(L)
    assert t["D_friction"] - d0 == pytest.approx(100 * drop, rel=1e-7)
    assert t["E_s"] == pytest.approx(cap ** 2 / (2 * KS), rel=RTOL)
    assert t["n_sliding"] == 1


@pytest.mark.parametrize("overlap", [0.0, 2e-6])
def test_shear_break_under_held_tension(L, tmp_path, overlap):
    """F_n = -10 N held: break at |F_s| > C R^2 - 10 tan mu.  The sliding contact cannot carry
    tension: F_n -> 0 and F_s -> 0; it ends at once when r >= max(r0, R_A + R_B) (touching
    spheres, overlap 0) and persists with zero force while the spheres still overlap."""
    log = tmp_path / "breaks.txt"
    two_spheres(L, gap=-overlap, log=log)
    dt = 1e-8
    L.commands_list(["fix ma a move linear 0 0 0 units box", "run 0",
                     "fix mb b move linear 0.005 0 0 units box", "run 10000", "unfix mb"])
    fn_held = force_on_b(L)[0]
    assert fn_held == pytest.approx(-10.0, rel=1e-6)
    r = (per_atom(L, "x")[1] - per_atom(L, "x")[0])[0]
    limit = FC + fn_held * TANMU
    spin_both(L, (limit - 2.0013) / (KS * r * dt * 1000))
    L.command("run 1000")
    dfs = 0.005
    spin_both(L, dfs / (KS * r * dt))
    run_until(L, lambda: tallies(L)["n_shear"] == 1, 1000)
    (row,) = read_breaks(log)
    assert row["mode"] == "shear" and limit < row["fs"] <= limit + dfs * (1 + 1e-6)
    assert row["fn"] == pytest.approx(fn_held, rel=1e-6)
    # everything stored is released: shear energy and the (tensile, held) normal energy, in the
    # integrator-consistent form F(n) F(n-1) / 2K
    # (the previous step's force is fs - dfs to 1e-7: the increment is set through a spin rate)
    assert row["energy"] == pytest.approx(row["fs"] * (row["fs"] - dfs) / (2 * KS) + fn_held ** 2 / (2 * KN),
                                          rel=1e-6)
    assert np.allclose(force_on_b(L), 0.0, atol=1e-9)
    t = tallies(L)
    if overlap == 0.0:
        assert L.extract_global("nbonds") == 0 and t["n_sliding"] == 0
    else:
        assert L.extract_global("nbonds") == 1 and t["n_sliding"] == 1
    assert t["E_n"] == 0.0 and t["E_s"] == 0.0


def test_nu_zero_glue_has_no_shear(L, tmp_path):
    """nu_c = 0 (plate glue): no tangential force whatever the sliding, never a shear break."""
    two_spheres(L, log=tmp_path / "b.txt")
    L.command(f"bond_coeff * {EC} 0.0 {TANMU} 25e6 140e6")
    spin_both(L, 1000.0)
    L.commands_list(["fix ma a move linear 0 0 0 units box", "fix mb b move linear 0.001 0.01 0 units box",
                     "run 2000"])
    f = force_on_b(L)
    x = per_atom(L, "x")
    d = x[1] - x[0]
    n = d / np.linalg.norm(d)
    assert np.linalg.norm(f - np.dot(f, n) * n) < 1e-9 * abs(np.dot(f, n))
    assert np.allclose(per_atom(L, "torque"), 0.0, atol=1e-15)
    assert tallies(L)["n_intact"] == 1


def rotate_pair(L, axis, quarter_steps, dt=1e-8):
    """Rigid rotation of both spheres about the pair's midpoint (fix move rotate also sets the
    spins), by 90 degrees in `quarter_steps` steps."""
    x = per_atom(L, "x")
    c = 0.5 * (x[0] + x[1])
    L.commands_list([f"fix rot all move rotate {c[0]} {c[1]} {c[2]} {axis} {4 * quarter_steps * dt}",
                     f"run {quarter_steps}", "unfix rot"])


def test_rigid_rotation_leaves_forces_zero(L):
    two_spheres(L, gap=-1e-6)
    L.command("run 0")
    rotate_pair(L, "0 0 1", 1000)
    rotate_pair(L, "1 1 0", 1000)
    f = per_atom(L, "f")
    assert np.abs(f).max() < 1e-6          # 1e-6 N vs 20 N per micrometre of stretch
    assert np.abs(per_atom(L, "torque")).max() < 1e-9
    t = tallies(L)
    assert t["E_s"] < 1e-20 and t["n_intact"] == 1


def test_rigid_rotation_carries_shear_force(L):
    """A pre-sheared bond (F_s = 50 N along y) rotated rigidly by 90 deg about z, then about the
    bond axis: the stored force turns with the pair, its magnitude is kept (exact rotation)."""
    two_spheres(L, gap=-1e-6)
    r = RA + RB - 1e-6
    dt = 1e-8
    spin_both(L, 50.0 / (KS * r * dt * 1000))
    L.command("run 1000")
    L.commands_list(["set atom * omega 0 0 0"])
    f0 = force_on_b(L)
    assert f0[1] == pytest.approx(50.0, rel=1e-9)
    rotate_pair(L, "0 0 1", 1000)           # n: x -> y, F_s: y -> -x
    f1 = force_on_b(L)
    assert f1 == pytest.approx([-50.0, 0.0, 0.0], abs=1e-6)
    rotate_pair(L, "0 1 0", 1000)           # about the bond axis (now y): F_s: -x -> +z
    f2 = force_on_b(L)
    assert f2 == pytest.approx([0.0, 0.0, 50.0], abs=1e-6)
    assert tallies(L)["E_s"] == pytest.approx(50.0 ** 2 / (2 * KS), rel=1e-9)


def test_energy_conservation_free_bonded_pair(L):
    """Free pair, no damping: normal and tangential oscillation, spins (twist and rolling).
    kinetic (translation + rotation) + bond elastic energy; drift < 1e-4 over 100 normal
    periods (velocity Verlet fluctuations are ~(w dt)^2/8 = 5e-6 at dt = T/1000)."""
    mA, mB = sphere_mass(RA), sphere_mass(RB)
    mu = mA * mB / (mA + mB)
    period = 2 * math.pi * math.sqrt(mu / KN)
    dt = period / 1000
    two_spheres(L, dt=dt)
    vb = np.array([0.05, 0.08, 0.03])
    va = -vb * mB / mA
    L.commands_list([
        f"velocity a set {va[0]} {va[1]} {va[2]} units box",
        f"velocity b set {vb[0]} {vb[1]} {vb[2]} units box",
        "set atom 1 omega 2000 0 300", "set atom 2 omega 0 -400 500",
        "fix integ all nve/bpm/sphere",
        "compute ke all ke", "compute er all erotate/sphere",
        "thermo_style custom step c_ke c_er", "run 0"])

    def energy():
        from lammps import LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR
        ke = L.numpy.extract_compute("ke", LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR)
        er = L.numpy.extract_compute("er", LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR)
        t = tallies(L)
        return ke + er + t["E_n"] + t["E_s"], t

    e0, _ = energy()
    es = []
    for _ in range(100):
        L.command("run 1000 post no")
        e, t = energy()
        es.append(e)
        assert t["n_intact"] == 1
    es = np.array(es)
    assert t["E_s"] > 1e-3 * e0                     # the shear spring took part
    assert np.abs(es - e0).max() / e0 < 1e-4


def test_break_keeps_history_of_the_other_bonds(L, tmp_path):
    """Chain A(1 mm)-B(2 mm)-C(2 mm): B's bond to C sits behind its bond to A in B's arrays and
    moves when A-B breaks; B-C must keep its reference length and force (15 N) through it."""
    L.commands_list(header())
    L.commands_list([
        "create_atoms 1 single 0 0 0", f"create_atoms 2 single {RA + RB} 0 0",
        f"create_atoms 2 single {RA + 3 * RB} 0 0",
        f"set atom 1 diameter {2 * RA}", f"set atom 2*3 diameter {2 * RB}",
        "set atom * mass 1e-5", "timestep 1e-8",
        "bond_style zero", "bond_coeff *", "create_bonds single/bond 1 1 2",
        "create_bonds single/bond 1 2 3"])
    L.commands_list(material_cmds(log=tmp_path / "b.txt"))
    L.commands_list(["group a id 1", "group b id 2", "group c id 3",
                     "fix mb b move linear 0 0 0 units box", "run 0",
                     "fix mc c move linear 0.005 0 0 units box", "fix ma a move linear 0 0 0 units box",
                     "run 10000", "unfix mc", "fix mc c move linear 0 0 0 units box"])   # +0.5 um
    k22 = EC * RB
    fc = per_atom(L, "f")[2, 0]
    assert fc == pytest.approx(-k22 * 0.5e-6, rel=1e-6)
    L.commands_list(["fix ma a move linear -0.1 0 0 units box", "run 1200"])   # 1e-9 m / step
    while tallies(L)["n_tension"] == 0:      # step by step through the break step
        L.command("run 1 pre no post no")
        assert per_atom(L, "f")[2, 0] == pytest.approx(fc, rel=1e-9)
    L.command("run 100")
    t = tallies(L)
    assert t["n_tension"] == 1 and t["n_intact"] == 1
    assert per_atom(L, "f")[2, 0] == pytest.approx(fc, rel=1e-9)
    assert t["E_n"] == pytest.approx(fc**2 / (2 * k22), rel=1e-9)
    # both copies of the B-C history agree (B's slot 0, C's slot 0)
    h = per_atom(L, "d2_lmpdem_bond_hist")
    assert np.array_equal(h[1, :8], h[2, :8]) and h[1, 0] == pytest.approx(2 * RB, rel=1e-12)


def test_per_atom_history_is_current_after_each_run_chunk(L):
    """The force loop keeps the history in bond-list order and writes it back to the atoms' rows
    at the end of every run, chunks of `run N pre no post no` included: both atoms' rows then
    hold the shear force that acts (F_s = K_s r w t along +y on B)."""
    two_spheres(L)
    r, dt = RA + RB, 1e-8
    w = 1.0 / (KS * r * dt * 100)                            # 1 N per 100 steps
    spin_both(L, w)
    L.command("run 0")
    for k in range(1, 4):
        L.command("run 30 pre no post no")
        h = per_atom(L, "d2_lmpdem_bond_hist")
        assert np.array_equal(h[0, :8], h[1, :8])
        assert h[0, 0] == pytest.approx(r, rel=1e-12) and h[0, 7] == 1.0     # r0, intact
        fs_b = force_on_b(L)[1]
        assert fs_b == pytest.approx(KS * r * w * dt * 30 * k, rel=1e-9)
        assert h[0, 2] == pytest.approx(fs_b, rel=1e-12)                # F_s on B


def test_a_fix_that_moves_atoms_before_the_history_sync_is_refused():
    """fix balance migrates atoms in its pre_exchange: defined before the bond style's sync fix
    it would move stale rows, so the run stops with an error naming it; after, it runs."""
    for before, ok in ((True, False), (False, True)):
        L = new_lammps()
        try:
            L.commands_list(header())
            L.commands_list(["create_atoms 1 single 0 0 0", f"create_atoms 2 single {RA + RB} 0 0",
                             f"set atom 1 diameter {2 * RA}", f"set atom 2 diameter {2 * RB}",
                             "set atom * mass 1e-5", "timestep 1e-8", "bond_style zero", "bond_coeff *",
                             "create_bonds single/bond 1 1 2"])
            bal = "fix lb all balance 10 1.0 shift x 5 1.1"
            L.commands_list(([bal] if before else []) + material_cmds() + ([] if before else [bal]))
            if ok:
                L.command("run 20")
                assert tallies(L)["n_intact"] == 1
            else:
                with pytest.raises(Exception, match=r"fix lb \(balance\) acts before atoms migrate"):
                    L.command("run 20")
        finally:
            L.close()
