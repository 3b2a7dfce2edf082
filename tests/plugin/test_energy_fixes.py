"""fix lmpdem/damping/tally and fix lmpdem/work: energy balances on small systems."""
import math

import numpy as np
import pytest
from lammps import LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR, LMP_TYPE_VECTOR

from plugin_helpers import (EC, KN, RA, RB, header, material_cmds, new_lammps,
                            per_atom, sphere_mass, tallies, two_spheres)


@pytest.fixture
def L():
    lmp = new_lammps()
    yield lmp
    lmp.close()


def fix_scalar(L, fid):
    return L.numpy.extract_fix(fid, LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR)


def fix_vector(L, fid, i):
    return L.numpy.extract_fix(fid, LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, nrow=i)


def kinetic(L, inertia=0.4):
    m, rad = per_atom(L, "rmass"), per_atom(L, "radius")
    v, w = per_atom(L, "v"), per_atom(L, "omega")
    return 0.5 * np.sum(m * np.sum(v * v, axis=1)) + 0.5 * np.sum(inertia * m * rad**2 * np.sum(w * w, axis=1))


def damped_pair_balance(L, tally_first=False, periods=60):
    """Worst |kinetic + elastic + tally - E0| / E0 of a free bonded pair under Cundall damping."""
    mA, mB = sphere_mass(RA), sphere_mass(RB)
    mu = mA * mB / (mA + mB)
    dt = 2 * math.pi * math.sqrt(mu / KN) / 1000
    two_spheres(L, dt=dt)
    vb = np.array([0.05, 0.08, 0.03])
    va = -vb * mB / mA
    fixes = ["fix damp all damping/cundall 0.1 0.1", "fix dt all lmpdem/damping/tally 0.1 0.1"]
    L.commands_list([
        f"velocity a set {va[0]} {va[1]} {va[2]} units box", f"velocity b set {vb[0]} {vb[1]} {vb[2]} units box",
        "set atom 1 omega 2000 0 300", "set atom 2 omega 0 -400 500",
        "fix integ all nve/bpm/sphere"] + (fixes[::-1] if tally_first else fixes) + ["run 0"])
    e0 = kinetic(L)
    worst = 0.0
    for _ in range(periods):
        L.command("run 1000 post no")
        t = tallies(L)
        worst = max(worst, abs(kinetic(L) + t["E_n"] + t["E_s"] + fix_scalar(L, "dt") - e0) / e0)
    return worst, e0


def test_damped_bonded_pair_energy_balance(L):
    """Free bonded pair with Cundall damping 0.1/0.1: kinetic + bond elastic + damping tally
    stays equal to the initial energy within 1e-3 of it while most of it is dissipated
    (leapfrog error ~(w dt)^2 and a boundary term ~dt f.v at dt = T/1000; measured 3e-5)."""
    worst, e0 = damped_pair_balance(L)
    d = fix_scalar(L, "dt")
    assert d > 0.5 * e0                    # a large part dissipated (free spins are not damped)
    assert fix_vector(L, "dt", 0) + fix_vector(L, "dt", 1) == pytest.approx(d, rel=1e-12)
    assert fix_vector(L, "dt", 1) > 0.0    # rotational part tallied too
    assert worst < 1e-3


def test_damping_tally_must_follow_damping_fix(L):
    """post_force runs in definition order: defined before damping/cundall the tally sees
    undamped forces and the balance fails by far (this is what the warning is about)."""
    worst, _ = damped_pair_balance(L, tally_first=True, periods=20)
    assert worst > 1e-3                    # vs 3e-5 in the right order


def plate_scene(L, plate="move", v=-6.7e-4, dt=6e-8):
    """z chain: fixed plate atom P0 (id 1, R 2 mm) - A (id 2, R 1 mm) - B (id 3, R 2 mm), bonded
    P0-A and A-B; top plate atom P1 (id 4, R 2 mm) touching B, driven down, pressing B through the
    pair contact.  For plate='rigid' the top plate is a 2-atom rigid body (ids 4, 5)."""
    L.commands_list(header(ntypes=2))
    z = [0.0, 2e-3 + RA, 2e-3 + 2 * RA + RB, 2e-3 + 2 * RA + 2 * RB + 2e-3]
    rads = [2e-3, RA, RB, 2e-3]
    for k, zk in enumerate(z):
        L.command(f"create_atoms {2 if k in (0, 3) else 1} single 0 0 {zk - 4e-3}")
    if plate == "rigid":
        L.command(f"create_atoms 2 single 4e-3 0 {z[3] - 4e-3}")
        rads.append(2e-3)
    for k, rk in enumerate(rads):
        L.commands_list([f"set atom {k + 1} diameter {2 * rk}", f"set atom {k + 1} mass {sphere_mass(rk)}"])
    L.commands_list(["bond_style zero", "bond_coeff *", "create_bonds single/bond 1 1 2",
                     "create_bonds single/bond 1 2 3"])
    L.commands_list(material_cmds())
    L.commands_list([f"timestep {dt}", "group inner id 2 3", "group bot id 1",
                     "group top id 4" if plate == "move" else "group top id 4 5",
                     "fix integ inner nve/bpm/sphere",
                     "fix damp inner damping/cundall 0.1 0.1",
                     "fix dtally inner lmpdem/damping/tally 0.1 0.1",
                     "fix mbot bot move linear 0 0 0 units box"])
    if plate == "move":
        L.command(f"fix mtop top move linear 0 0 {v} units box")
    else:
        L.commands_list([f"velocity top set 0 0 {v} units box",
                         "fix mtop top rigid single force * off off off torque * off off off"])
    L.commands_list(["fix wtop top lmpdem/work z", "fix wbot bot lmpdem/work z"])


@pytest.mark.parametrize("plate", ["move", "rigid"])
def test_plate_work_equals_stored_energy(L, plate):
    """Quasi-static (loading time 1000 periods of the chain): work of the moving plate equals
    elastic energy of springs in series, 1/k = 1/K(2,1) + 1/K(1,2) + 1/K(2,2) (contact), to
    1e-3 (the damping takes ~2e-4 of it); and equals elastic + kinetic + damping dissipation to
    2e-5 (discrete balance: trapezoid work vs leapfrog, measured ~2e-6)."""
    v, dt, nsteps = -6.7e-4, 6e-8, 50000
    plate_scene(L, plate=plate, v=v, dt=dt)
    L.command(f"run {nsteps}")
    u = -v * dt * nsteps
    k12 = KN                                        # K_n(2 mm, 1 mm) = K_n(1 mm, 2 mm)
    k22 = EC * 2e-3                                 # K_n(2 mm, 2 mm) = E_c R
    ktot = 1.0 / (1 / k12 + 1 / k12 + 1 / k22)
    w = fix_scalar(L, "wtop")
    tb, tc = tallies(L, "cb"), tallies(L, "cc")
    elastic = tb["E_n"] + tb["E_s"] + tc["E_n"] + tc["E_s"]
    assert tc["n_contacts"] == 1 and tb["n_intact"] == 2
    assert fix_vector(L, "wtop", 3) == pytest.approx(-u, rel=1e-9)          # displacement
    assert fix_vector(L, "wtop", 1) == pytest.approx(ktot * u, rel=1e-3)    # reaction force
    assert w == pytest.approx(0.5 * ktot * u * u, rel=1e-3)
    assert elastic == pytest.approx(w, rel=1e-3)
    balance = elastic + kinetic(L) + fix_scalar(L, "dtally")
    assert balance == pytest.approx(w, rel=2e-5)
    assert fix_scalar(L, "wbot") == 0.0                                      # fixed plate


@pytest.mark.parametrize("driven", ["", " driven y"])
def test_fused_damping_is_damping_cundall_and_its_tally_bit_for_bit(driven):
    """fix lmpdem/damping (one pass) against damping/cundall + lmpdem/damping/tally: the same
    trajectory and the same dissipation, bit for bit, over 3 000 steps of a damped, spinning,
    bonded pair (setup force evaluations included)."""
    out = []
    for fixes in (["fix damp all damping/cundall 0.1 0.05", f"fix dt all lmpdem/damping/tally 0.1 0.05{driven}"],
                  [f"fix dt all lmpdem/damping 0.1 0.05{driven}"]):
        L = new_lammps()
        try:
            two_spheres(L, dt=1e-8)
            L.commands_list(["velocity a set 0.01 -0.02 0.005 units box", "velocity b set -0.03 0.01 0.02 units box",
                             "set atom 1 omega 2000 0 300", "set atom 2 omega 0 -400 500",
                             "fix integ all nve/bpm/sphere", *fixes, "run 1000", "run 2000"])
            out.append((np.concatenate([per_atom(L, k).ravel() for k in ("x", "v", "omega", "f")]),
                        fix_vector(L, "dt", 0), fix_vector(L, "dt", 1)))
        finally:
            L.close()
    (a, la, aa), (b, lb, ab) = out
    assert np.array_equal(a, b)
    assert la == lb and aa == ab and la > 0.0 and aa > 0.0


def test_yade_damping_book_counts_the_driven_component(L):
    """Vector element 3 books the damping as YADE's NewtonIntegrator does, gamma |f_k| |v_k| dt
    per component: a sphere moved at v along y by fix move under a constant force F along y
    (fix addforce) books gamma F v t there, where the work of the damping (elements 1, 2) is 0."""
    two_spheres(L, gap=1e-3, dt=1e-8, bonded=False)   # apart: no force between them
    v, F, gamma, n = 0.02, 3.0, 0.1, 500
    L.commands_list([f"fix push b addforce 0 {F} 0", f"fix mv b move linear NULL {v} NULL units box",
                     f"fix dt b lmpdem/damping {gamma} 0.0 driven y", f"run {n}"])
    assert fix_vector(L, "dt", 0) == 0.0 and fix_vector(L, "dt", 1) == 0.0
    assert fix_vector(L, "dt", 2) == pytest.approx(gamma * F * v * n * 1e-8, rel=1e-12)


def test_yade_damping_book_matches_the_dissipation_of_free_motion(L):
    """On free degrees of freedom YADE's book and the work of the damping differ only by the
    velocity each samples (O(dt)): the damped bonded pair of the balance test, within 1e-3."""
    damped_pair_balance(L, periods=20)
    assert fix_vector(L, "dt", 2) == pytest.approx(fix_scalar(L, "dt"), rel=1e-3)
