"""fix lmpdem/platen with friction against closed forms: one sphere (R = 1 mm, E_c 15 GPa:
K_n = 2 E_c R = 3e7 N/m, K_s = 0.2 K_n) pressed into a resting upper platen and moved
sideways by fix move sticks with F_t = K_s u while K_s u < mu F_n and slides at mu F_n after,
dissipating mu F_n per metre of slip; the tangential force is per-atom history that survives
sorting and restart files and vanishes when the sphere leaves.  Kinematic drive (fix move, no
spin): forces follow from the prescribed motion, tolerance 1e-9 relative (round-off)."""
import numpy as np
import pytest
from plugin_helpers import EC, NUC, new_lammps, per_atom, platen_vector, run_lmp, sphere_under_platen

R, MU, DT = 1.0e-3, 0.3, 1e-8
KN = 2 * EC * R
KS = NUC * KN
PRESS = 2.5e-6           # overlap: vy = 0.025 m/s for 10 000 steps
F_N = KN * PRESS         # 75 N
VX = 0.01                # sideways: 1e-10 m per step, K_s du = 6e-4 N
RTOL = 1e-9


def setup(friction=f"friction {MU} {NUC} {NUC}"):
    """The commands of a sphere just touching an upper platen at y = R (no reference overlap)."""
    return sphere_under_platen(R, DT, friction)


@pytest.fixture
def L():
    lmp = new_lammps()
    yield lmp
    lmp.close()


def press(L):
    L.commands_list(setup() + ["fix m all move linear 0 0.025 0 units box", "run 10000", "unfix m"])
    assert per_atom(L, "f")[0, 1] == pytest.approx(-F_N, rel=1e-6)


def test_sticks_below_the_coulomb_limit_and_slides_at_it(L):
    """F_t = -K_s u on the sphere up to mu F_n (= 22.5 N at u = 1.875e-5 m: step 187 500 of
    the slide), then -mu F_n; the platen feels the opposite; the torque is the lever arm
    R - delta/2 times F_t; the dissipation grows by mu F_n du per sliding step."""
    press(L)
    fn = -per_atom(L, "f")[0, 1]
    cap = MU * fn
    L.command(f"fix m all move linear {VX} 0 0 units box")
    stick = int(cap / (KS * VX * DT))
    for steps in (stick // 2, stick - 100):
        L.command(f"run {steps - L.extract_global('ntimestep') + 10000}")
        u = per_atom(L, "x")[0, 0]
        f, t, v = per_atom(L, "f")[0], per_atom(L, "torque")[0], platen_vector(L)
        assert f[0] == pytest.approx(-KS * u, rel=RTOL) and f[1] == pytest.approx(-fn, rel=1e-12)
        assert t[2] == pytest.approx((R - 0.5 * PRESS) * KS * u, rel=RTOL) and t[0] == t[1] == 0.0
        assert v["Fx"] == pytest.approx(KS * u, rel=RTOL) and v["Fy"] == 0.0
        assert v["E_s"] == pytest.approx(0.5 * KS * u**2, rel=1e-8) and v["D_friction"] == 0.0
        assert v["E_n"] == pytest.approx(0.5 * fn**2 / KN, rel=1e-6) and v["touching"] == 1
    L.command("run 2000")
    d0 = platen_vector(L)["D_friction"]
    assert per_atom(L, "f")[0, 0] == pytest.approx(-cap, rel=1e-12)
    L.command("run 1000")
    v = platen_vector(L)
    assert per_atom(L, "f")[0, 0] == pytest.approx(-cap, rel=1e-12) and v["Fx"] == pytest.approx(cap, rel=1e-12)
    assert v["D_friction"] - d0 == pytest.approx(cap * VX * DT * 1000, rel=1e-8)
    assert v["E_s"] == pytest.approx(0.5 * cap**2 / KS, rel=1e-12)
    assert v["W"] == 0.0   # a resting platen does no work


def test_leaving_the_platen_releases_the_tangential_force(L):
    press(L)
    L.commands_list([f"fix m all move linear {VX} 0 0 units box", "run 1000", "unfix m"])
    stored = platen_vector(L)["E_s"]
    assert stored > 0
    L.commands_list(["fix m all move linear 0 -0.025 0 units box", "run 10001"])
    v = platen_vector(L)
    assert np.abs(per_atom(L, "f")).max() == 0.0 and v["touching"] == 0
    assert v["E_s"] == 0.0 and v["Fx"] == 0.0
    # no tangential motion while it leaves: the cap falling with F_n and the release dissipate
    # what the spring held, no more and no less
    assert v["D_friction"] == pytest.approx(stored, rel=RTOL)


def test_history_follows_sorting_and_a_restart_file(tmp_path):
    """Slide at 1 m/s (sliding from step 375) for 3000 steps with sorting at every step, write
    a restart file, go on for 2000; read it back in a new lmp and run the 2000: the same forces
    and tallies bit for bit."""
    vx = 1.0
    body = "\n".join(setup()) + "\n" + "\n".join([
        "atom_modify sort 1 0.0005", "fix m all move linear 0 0.025 0 units box", "run 10000",
        "unfix m", f"fix m all move linear {vx} 0 0 units box", "run 3000"])
    tail = "run 2000\n" + 'print "RESULT $(fx[1]:%.17g) $(x[1]:%.17g) $(f_top[7]:%.17g) ' \
        '$(f_top[8]:%.17g) $(f_top[9]:%.17g)"'
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    run_lmp(f"plugin load {_plugin()}\n{body}\nwrite_restart state.restart\n{tail}\n", tmp_path / "a")
    (tmp_path / "b" / "state.restart").write_bytes((tmp_path / "a" / "state.restart").read_bytes())
    run_lmp(f"plugin load {_plugin()}\nread_restart state.restart\n"
            f"fix top all lmpdem/platen y upper {R} 0.0 {EC} {EC} friction {MU} {NUC} {NUC}\n"
            f"fix m all move linear {vx} 0 0 units box\ntimestep {DT}\n{tail}\n", tmp_path / "b")
    results = [_result(tmp_path / d / "log.lammps") for d in "ab"]
    assert results[0] == results[1] and float(results[0][3]) > 0


def _plugin():
    from lmpdem.engine import runtime

    return runtime.plugin_path()


def _result(log):
    return [ln for ln in log.read_text().splitlines() if ln.startswith("RESULT")][-1].split()[1:]


def test_bad_arguments_are_refused(L):
    L.commands_list(setup(friction="")[:-1])
    with pytest.raises(Exception, match="friction mu must be >= 0"):
        L.command(f"fix top all lmpdem/platen y upper {R} 0.0 {EC} {EC} friction -0.1 {NUC} {NUC}")
    with pytest.raises(Exception, match=r"\[friction mu nu_1 ... nu_2\]"):
        L.command(f"fix top all lmpdem/platen y upper {R} 0.0 {EC} {EC} friction 0.1 {NUC}")
