"""2D (dimension 2, discs, fix nve/bpm/sphere disc + enforce2d): the same law in the plane."""
import math

import numpy as np
import pytest

from plugin_helpers import (FT, KN, KS, RA, RB, new_lammps, per_atom, read_breaks,
                            sphere_mass, tallies, two_spheres)


@pytest.fixture
def L():
    lmp = new_lammps()
    yield lmp
    lmp.close()


def test_2d_normal_and_shear_forces_then_tension_break(L, tmp_path):
    """Kinematic in-plane motion of B (x then y): F_n = K_n (r0 - r) along n and the
    tangential spring -K_s du_s (minus the frame rotation of the step) in the plane; then a
    pull to the tension break at 25 N.  Closed forms to 1e-6 (the bond turns by 1e-5 rad)."""
    log = tmp_path / "b.txt"
    two_spheres(L, dim=2, log=log)
    L.commands_list(["fix ma a move linear 0 0 0 units box", "fix e2d all enforce2d", "run 0",
                     "fix mb b move linear 0 0.01 0 units box", "run 3000"])   # tangential 3e-7 m
    f = per_atom(L, "f")[1]
    x = per_atom(L, "x")
    d = x[1] - x[0]
    r = np.linalg.norm(d)
    n = d / r
    ut = 3e-7
    fs = f - np.dot(f, n) * n
    assert np.linalg.norm(fs) == pytest.approx(KS * ut, rel=1e-4)   # rotation of n is 1e-4 rad
    assert np.dot(f, n) == pytest.approx(-KN * (r - (RA + RB)), rel=1e-6, abs=1e-9)
    assert abs(f[2]) == 0.0
    L.commands_list(["unfix mb", "fix mb b move linear 0.01 0 0 units box", "run 13000"])
    (row,) = read_breaks(log)
    assert row["mode"] == "tension"
    assert FT <= -row["fn"] <= FT + KN * 1e-10 * 1.01
    assert tallies(L)["n_tension"] == 1 and L.extract_global("nbonds") == 0


def test_2d_disc_energy_conservation(L):
    """Free bonded discs with spin: translational + disc rotational (I = m r^2 / 2) + bond
    elastic energy constant to 1e-4 over 100 normal periods (Verlet fluctuation ~5e-6)."""
    mA, mB = sphere_mass(RA, 2), sphere_mass(RB, 2)
    mu = mA * mB / (mA + mB)
    dt = 2 * math.pi * math.sqrt(mu / KN) / 1000
    two_spheres(L, dim=2, dt=dt)
    vb = np.array([0.0005, 0.0008, 0.0])       # 2d masses are per metre of thickness
    va = -vb * mB / mA
    L.commands_list([
        f"velocity a set {va[0]} {va[1]} 0 units box", f"velocity b set {vb[0]} {vb[1]} 0 units box",
        "set atom 1 omega 0 0 3", "set atom 2 omega 0 0 -5",
        "fix integ all nve/bpm/sphere disc", "fix e2d all enforce2d", "run 0"])
    m = np.array([mA, mB])
    rad = np.array([RA, RB])

    def energy():
        v, w = per_atom(L, "v"), per_atom(L, "omega")
        ke = 0.5 * np.sum(m * np.sum(v * v, axis=1)) + 0.5 * np.sum(0.5 * m * rad**2 * w[:, 2] ** 2)
        t = tallies(L)
        return ke + t["E_n"] + t["E_s"], t

    e0, _ = energy()
    dev = 0.0
    for _ in range(100):
        L.command("run 1000 post no")
        e, t = energy()
        dev = max(dev, abs(e - e0) / e0)
    assert t["n_intact"] == 1, t
    assert t["E_s"] > 1e-3 * e0, t
    assert dev < 1e-4


def test_new_instance_after_closing_one():
    """A second bonded instance in the same process starts clean (no stale plugin state)."""
    for _ in range(3):
        L = new_lammps()
        two_spheres(L, gap=-1e-6)
        L.commands_list(["fix ma all move linear 0 0 0 units box", "run 100"])
        t = tallies(L)
        assert t["n_intact"] == 1 and t["n_tension"] == 0 and t["n_shear"] == 0
        assert np.abs(per_atom(L, "f")).max() < 1e-12
        L.close()
