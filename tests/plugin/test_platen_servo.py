"""fix lmpdem/platen's servo mode against closed forms: one sphere held in place (not
integrated; R = 1 mm, E_c 15 GPa: K_n = 2 E_c R = 3e7 N/m) under an upper platen that just
touches it.  The servo moves the platen with the grains it touches and by gain x (P - sigma A) /
K_n per step, that correction at most vmax dt, and by vmax dt towards the grain while nothing
touches: with gain 1 the push is min(n K_n vmax dt, sigma A) after n steps; with gain 1/2 the
error halves every step; a grain moving at a constant speed keeps its push (the platen moves
with it).  The platen's work (trapezoid) is the spring's energy: W = P^2 / (2 K_n).  Tolerance
1e-12 relative (round-off; a speed 1e-6: a round-off error over K_n dt)."""
import pytest
from plugin_helpers import EC, new_lammps, per_atom, platen_vector, sphere_under_platen

R, DT = 1.0e-3, 1e-8
KN = 2 * EC * R
SIGMA, AREA = 4e6, 1e-5          # target sigma A = 40 N
TARGET = SIGMA * AREA


def setup(gain, vmax, area="v_area"):
    *sphere, platen = sphere_under_platen(R, DT, f"servo {SIGMA} {area} {gain} {vmax}")
    return sphere + [f"variable area equal {AREA}", platen]


@pytest.fixture
def L():
    lmp = new_lammps()
    yield lmp
    lmp.close()


def push(L):
    return -per_atom(L, "f")[0, 1]


def test_gain_one_approaches_at_vmax_and_lands_on_the_target(L):
    """vmax dt K_n = 40/7 N: the push grows by that per step and lands on sigma A at step 7."""
    vmax = TARGET / 7.0 / (KN * DT)
    L.commands_list(setup(1.0, vmax))
    for n in range(1, 10):
        L.command("run 1")
        v = platen_vector(L)
        assert push(L) == pytest.approx(min(n * KN * vmax * DT, TARGET), rel=1e-12), n
        assert v["F"] == pytest.approx(push(L), rel=1e-12) and v["target"] == pytest.approx(TARGET, rel=1e-15)
        assert v["W"] == pytest.approx(0.5 * push(L) ** 2 / KN, rel=1e-12) == v["E_n"]
    assert abs(v["v"]) < 1e-9 * vmax and v["u"] == pytest.approx(-TARGET / KN, rel=1e-12)


def test_gain_one_half_halves_the_error_each_step(L):
    """The first step at vmax (nothing touches) gives K_n vmax dt = sigma A / 2; the error then
    falls as (1/2)^n."""
    vmax = 0.5 * TARGET / (KN * DT)
    L.commands_list(setup(0.5, vmax))
    for n in range(1, 30):
        L.command("run 1")
        assert push(L) == pytest.approx(TARGET - 0.5 * TARGET * 0.5 ** (n - 1), rel=1e-12), n
    assert push(L) == pytest.approx(TARGET, rel=1e-8)


def test_a_grain_moving_at_constant_speed_keeps_its_push(L):
    """The grain driven towards the platen at 0.01 m/s: the first step's lag (K_n v dt) is gone
    after the second (the platen moves at twice the speed: the grain's and the correction's),
    then the platen moves at the grain's speed."""
    vmax = TARGET / (KN * DT)
    L.commands_list(setup(1.0, vmax) + ["run 5", "fix m all move linear 0 0.01 0 units box"])
    L.command("run 1")
    assert push(L) == pytest.approx(TARGET + KN * 0.01 * DT, rel=1e-12)
    for speed in (0.02, 0.01, 0.01):
        L.command("run 1")
        assert push(L) == pytest.approx(TARGET, rel=1e-12) and platen_vector(L)["v"] == pytest.approx(speed, rel=1e-6)


def test_the_target_follows_the_area_variable_and_fix_modify_switches_modes(L):
    """An area growing with the step: with gain 1 the push is sigma A(step) at every step once
    reached; fix_modify ... velocity V then moves the platen at V (away: the push falls by
    K_n V dt per step), fix_modify ... servo brings it back."""
    vmax = TARGET / (KN * DT)
    L.commands_list(setup(1.0, vmax, "v_grow")[:-1] + [f"variable grow equal {AREA}*(1+1e-3*step)",
                    f"fix top all lmpdem/platen y upper {R} 0.0 {EC} {EC} servo {SIGMA} v_grow 1.0 {vmax}"])
    L.command("run 2")
    for _ in range(5):
        L.command("run 1")
        step = L.extract_global("ntimestep")
        assert push(L) == pytest.approx(SIGMA * AREA * (1 + 1e-3 * step), rel=1e-12)
        assert platen_vector(L)["target"] == pytest.approx(SIGMA * AREA * (1 + 1e-3 * step), rel=1e-15)
    before, away = push(L), 1e-3
    L.command(f"fix_modify top velocity {away}")
    L.command("run 10")
    assert push(L) == pytest.approx(before - 10 * KN * away * DT, rel=1e-9) and platen_vector(L)["v"] == away
    assert platen_vector(L)["target"] == 0.0
    L.command(f"fix_modify top servo {SIGMA} v_area 1.0 {vmax}")
    L.command("run 1")
    assert push(L) == pytest.approx(TARGET, rel=1e-12)


def test_bad_servo_arguments_are_refused(L):
    L.commands_list(setup(1.0, 1.0)[:-1])
    base = f"fix top all lmpdem/platen y upper {R} 0.0 {EC} {EC} servo"
    with pytest.raises(Exception, match="gain must be in"):
        L.command(f"{base} {SIGMA} v_area 1.5 1.0")
    with pytest.raises(Exception, match="sigma must be >= 0"):
        L.command(f"{base} -1 v_area 1.0 1.0")
    with pytest.raises(Exception, match="equal-style variable v_name"):
        L.command(f"{base} {SIGMA} 1e-5 1.0 1.0")
    L.command(f"{base} {SIGMA} v_nothing 1.0 1.0")
    with pytest.raises(Exception, match="variable nothing does not exist"):
        L.command("run 1")
