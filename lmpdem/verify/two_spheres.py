"""Two-sphere cases on the verification pair (``pair``: R_A = 1 mm at the origin, R_B = 2 mm on
+x, the paper's one-phase concrete; one equal-radii case), no gravity.  Forces are measured on
the particles themselves (law-agnostic): with n the unit vector from A to B, F_n = f_B . n
(compression positive) and F_s = |f_B - (f_B . n) n|.  Each bond law is verified with its own
(default) contact law: lmpdem's pair style for both.
"""
from __future__ import annotations

import math

import numpy as np

from ..model.contact import cohesion_limit, normal_stiffness, tensile_limit
from ..engine.deck import build
from ..engine.laws import BOND_LAWS
from ..engine.settings import Numerics
from ..errors import StabilityError
from ..engine.operations import Displace, Hold, Move, Orbit, Stage
from ..model.material import Material
from ..model.scene import Scene, inertia_factor
from ..engine.simulation import Simulation
from ..model.timestep import stability_limit
from . import CaseResult
from .pair import INTER, MAT, RA, RB, omega_normal, pair_scene

CASES = {}


def case(fn):
    CASES[fn.__name__] = fn
    return fn


class Recorder:
    """Per-step positions, forces, velocities and the number of intact bonds."""

    def __init__(self):
        self.rows = []

    def __call__(self, sim):
        e = sim.engine
        a = e.snapshot("x", "f", "v", "omega", "rmass", "radius")
        x, f, v, w, m, radius = a["x"], a["f"], a["v"], a["omega"], a["rmass"], a["radius"]
        d = x[1] - x[0]
        r = float(np.linalg.norm(d))
        n = d / r
        fn = float(f[1] @ n)
        fs = float(np.linalg.norm(f[1] - fn * n))
        ke = 0.5 * float(np.sum(m * np.sum(v**2, axis=1)))
        ke += 0.5 * float(np.sum(inertia_factor(3) * m * radius**2 * np.sum(w**2, axis=1)))
        self.rows.append(dict(step=e.step, time=e.time, r=r, fn=fn, fs=fs, ke=ke,
                              ebond=bond_energy(sim), bonded=n_bonds(sim)))
        return False

    def col(self, key):
        return np.array([row[key] for row in self.rows])


def n_bonds(sim) -> int:
    return sim.bond_state().intact


def bond_energy(sim) -> float:
    t = sim.bond_state()
    return float(t.E_n + t.E_s)


def breaks(sim):
    return sim.break_events()


def _model(bond_law, omega_dt, damping=0.0, ra=RA, rb=RB):
    return Numerics(bond_law=bond_law, damping=damping,
                 timestep=omega_dt / omega_normal(ra, rb), check_every=1)


def _result(name, quantity, sim_value, analytic, tol, why, bond_law, passed_extra=True, rel=None,
            **details):
    rel_err = abs(sim_value - analytic) / abs(analytic) if rel is None else rel
    details = {k: v.item() if isinstance(v, np.generic) else v for k, v in details.items()}
    return CaseResult(name, quantity, float(sim_value), float(analytic), float(rel_err), float(tol),
                      bool(rel_err <= tol and passed_extra), bond_law, why, details)


def _run(scene, model, stages, stop_after_break=None):
    """Run with a per-step recorder; optionally stop a stage ``stop_after_break`` steps after the
    first break."""
    rec = Recorder()
    with Simulation.of(scene, model, stages) as sim:
        sim.observe(rec)
        if stop_after_break is not None:
            def stopper(s):
                ev = breaks(s)
                return bool(ev) and s.step >= ev[0].step + stop_after_break
            sim.observe(stopper)
        sim.run()
        return rec, breaks(sim), sim.dt


@case
def normal_stiffness_unbonded(bond_law):
    """Unbonded pair pressed together at constant speed: F_n = K_n * overlap at every step."""
    scene = pair_scene(bonded=False)
    model = _model(bond_law, 0.05)
    dt = model.timestep
    v = 5e-9 / dt  # 1 um of overlap in 200 steps
    rec, _, _ = _run(scene, model, [Stage(200, {"hold": Hold("a"), "push": Move("b", (-v, 0, 0))})])
    overlap = RA + RB - rec.col("r")
    sel = overlap > 1e-8
    k_sim = rec.col("fn")[sel] / overlap[sel]
    kn = normal_stiffness(MAT.E_c, RA, RB)
    worst = k_sim[np.argmax(np.abs(k_sim - kn))]
    return _result("normal_stiffness_unbonded", "K_n [N/m]", worst, kn, 1e-6,
                   "kinematic loading: only round-off of the overlap (1e-16 m on 1e-6 m) enters",
                   bond_law, overlap_max=float(overlap.max()))


def _tension_break(name, bond_law, ra, rb):
    scene = pair_scene(ra, rb)
    model = _model(bond_law, 0.05, ra=ra, rb=rb)
    kn = normal_stiffness(MAT.E_c, ra, rb)
    limit = float(tensile_limit(MAT.tensile, ra, rb))
    inc = 1.93e-4 * limit  # tensile force added per step (not a divisor of the limit)
    v = inc / kn / model.timestep
    steps = int(1.2 * limit / inc)
    rec, ev, _ = _run(scene, model, [Stage(steps, {"hold": Hold("a"), "pull": Move("b", (v, 0, 0))})],
                      stop_after_break=3)
    if not ev:
        return _result(name, "tensile force at break [N]", 0.0, limit, 0.0, "no break", bond_law, False)
    step_b, mode = ev[0].step, ev[0].mode
    f_break = -ev[0].F_n
    intact = rec.col("step") < step_b
    stretch = rec.col("r")[intact] - (ra + rb)
    lin = np.max(np.abs(-rec.col("fn")[intact] - kn * stretch)) / limit
    f_before = float(-rec.col("fn")[intact][-1])
    ok = mode == "tension" and f_before < limit and lin < 1e-9
    return _result(name, "tensile force at break [N]", f_break, limit, inc / limit + 1e-9,
                   "break within one load increment (K_n v dt = 1.93e-4 T R^2) above T R_min^2",
                   bond_law, ok, rel=(f_break - limit) / limit if f_break >= limit else 1.0,
                   mode=mode, step=step_b, force_step_before=f_before, linearity_error=float(lin))


@case
def bond_tension_break(bond_law):
    """Bonded pair pulled apart slowly: linear force, break at T R_min^2 = 25 N."""
    return _tension_break("bond_tension_break", bond_law, RA, RB)


@case
def bond_tension_break_equal_radii(bond_law):
    """Equal radii (1 mm, 1 mm): K_n = E_c R, break at T R^2 = 25 N."""
    return _tension_break("bond_tension_break_equal_radii", bond_law, RA, RA)


def _shear_break(bond_law, fn_target, extra_after=3, initial_overlap=0.0):
    """Preload the bond normally to F_n = fn_target (compression +), then move B on a circle about
    A (distance, hence F_n, held exactly) until the bond fails in shear."""
    d0 = RA + RB - initial_overlap
    scene = pair_scene(distance=d0)
    model = _model(bond_law, 0.05)
    dt = model.timestep
    kn = normal_stiffness(MAT.E_c, RA, RB)
    delta = fn_target / kn            # compression of the bond from its rest length
    pre_steps = 400
    stages = [Stage(0, {"hold": Hold("a")}, name="reference")]
    if delta != 0.0:
        stages.append(Stage(pre_steps, {"pre": Move("b", (-delta / (pre_steps * dt), 0, 0))},
                            name="preload"))
    radius = d0 - delta
    limit = float(cohesion_limit(MAT.cohesion, RA, RB) + fn_target * MAT.tan_mu)
    # shear force added per step ~ K_s * (lever arm ~ radius/2) * Omega dt; keep it 1.5e-4 of the limit
    omega = 1.5e-4 * limit / (INTER.ks(RA, RB) * radius * 0.5) / dt
    steps = int(3.0 * limit / (1.5e-4 * limit))
    stages.append(Stage(steps, {"orbit": Orbit("b", center=(0, 0, 0), radius=radius,
                                               angular_velocity=omega)},
                        remove=("pre",) if delta != 0.0 else (), name="shear"))
    rec, ev, _ = _run(scene, model, stages, stop_after_break=extra_after)
    return rec, ev, limit, kn


def _shear_case(name, bond_law, fn_target, why):
    rec, ev, limit, _ = _shear_break(bond_law, fn_target)
    if not ev:
        return _result(name, "shear force at break [N]", 0.0, limit, 0.0, "no break", bond_law, False)
    step_b, mode, fn_b, fs_b = ev[0].step, ev[0].mode, ev[0].F_n, ev[0].F_s
    before = rec.col("step") < step_b
    fs_prev = rec.col("fs")[before][-1]
    fn_prev = rec.col("fn")[before][-1]
    inc = fs_b - fs_prev
    ok = mode == "shear" and fs_prev <= limit and abs(fn_b - fn_target) <= 1e-6 * max(1.0, abs(fn_target))
    rel = (fs_b - limit) / limit if fs_b > limit else 1.0
    return _result(name, "shear force at break [N]", fs_b, limit, inc / limit + 1e-9, why, bond_law,
                   ok, rel=rel, mode=mode, step=step_b, fn_at_break=fn_b, fn_step_before=fn_prev,
                   fs_step_before=fs_prev, increment=inc)


@case
def bond_shear_break(bond_law):
    """Pure shear (F_n = 0 held): break at C R_min^2 = 140 N."""
    return _shear_case("bond_shear_break", bond_law, 0.0,
                       "break within one shear increment (1.5e-4 of the limit) above C R_min^2")


@case
def bond_shear_break_compressed(bond_law):
    """Shear under a held compression of 50 N: break at C R^2 + F_n tan(mu) = 168.87 N."""
    return _shear_case("bond_shear_break_compressed", bond_law, 50.0,
                       "break within one shear increment above C R_min^2 + F_n tan(mu)")


@case
def bond_shear_break_tensioned(bond_law):
    """Shear under a held tension of 10 N (< T R^2): break at C R^2 - 10 tan(mu) = 134.23 N."""
    return _shear_case("bond_shear_break_tensioned", bond_law, -10.0,
                       "break within one shear increment above C R_min^2 + F_n tan(mu), F_n < 0")


@case
def sliding_after_break(bond_law):
    """After a shear break under 50 N of compression, continued shear slides at |F_s| = F_n tan(mu)."""
    rec, ev, limit, _ = _shear_break(bond_law, 50.0, extra_after=4000)
    tan_mu = MAT.tan_mu
    if not ev:
        return _result("sliding_after_break", "|F_s|/F_n", 0.0, tan_mu, 0.0, "no break", bond_law, False)
    after = rec.col("step") > ev[0].step
    fn, fs = rec.col("fn")[after], rec.col("fs")[after]
    carrying = fn > 0
    ratio_end = fs[carrying][-1] / fn[carrying][-1]
    cohesion_back = bool(np.any(fs[carrying] > fn[carrying] * tan_mu * (1 + 1e-9)))
    return _result("sliding_after_break", "|F_s|/F_n sliding", ratio_end, tan_mu, 1e-6,
                   "Coulomb cap is exact; no cohesion may return after the break", bond_law,
                   not cohesion_back, fn_after=float(fn[carrying][-1]))


def _free_oscillation(bond_law, omega_dt, periods, damping=0.0, every=1, stretch=0.5e-6):
    scene = pair_scene()
    model = _model(bond_law, omega_dt, damping)
    w = omega_normal()
    steps = int(periods * 2 * math.pi / omega_dt)
    stages = [Stage(0, name="reference"),
              Stage(steps, {"stretch": Displace("b", (stretch, 0, 0))}, name="free")]
    rec = Recorder()
    with Simulation.of(scene, model, stages) as sim:
        sim.observe(rec, every=every)
        sim.run()
    sel = rec.col("step") > 0
    return rec, sel, w


def _crossings(t, y):
    s = np.flatnonzero((y[:-1] < 0) & (y[1:] >= 0))
    return t[s] - y[s] * (t[s + 1] - t[s]) / (y[s + 1] - y[s])


@case
def oscillation_period(bond_law):
    """Bonded pair released from a 0.5 um stretch, no damping: T = 2 pi sqrt(m_eff / K_n)."""
    rec, sel, w = _free_oscillation(bond_law, 0.05, 10)
    t, y = rec.col("time")[sel], rec.col("r")[sel] - (RA + RB)
    up = _crossings(t, y)
    period = float(np.mean(np.diff(up)))
    return _result("oscillation_period", "period [s]", period, 2 * math.pi / w, 1e-3,
                   "velocity Verlet shortens nothing but shifts the period by (omega dt)^2/24 = 1e-4",
                   bond_law, len(up) >= 5, crossings=int(len(up)))


@case
def energy_conservation(bond_law):
    """Same pair, 100 periods, no damping: kinetic + bond elastic energy does not drift (< 1e-4).

    Drift is the change of the period-averaged energy from the first to the last period; the
    bounded oscillation of velocity Verlet, (omega dt)^2/4 of E0 at most, is checked apart."""
    omega_dt = 0.02
    rec, sel, w = _free_oscillation(bond_law, omega_dt, 100, every=3)
    t = rec.col("time")[sel]
    e = rec.col("ke")[sel] + rec.col("ebond")[sel]
    e0 = 0.5 * normal_stiffness(MAT.E_c, RA, RB) * 0.5e-6**2
    period = 2 * math.pi / w
    first = e[t < t[0] + period].mean()
    last = e[t > t[-1] - period].mean()
    drift = float(abs(last - first) / e0)
    fluct = float(np.max(np.abs(e - e0)) / e0)
    return _result("energy_conservation", "period-averaged energy drift / E0", drift, 0.0, 1e-4,
                   "no secular drift allowed beyond 1e-4; the bounded Verlet oscillation "
                   f"(omega dt)^2/4 = {omega_dt**2 / 4:.0e} is checked separately", bond_law,
                   fluct <= 1.05 * omega_dt**2 / 4, rel=drift, max_fluctuation=fluct,
                   samples=int(sel.sum()))


@case
def cundall_decay(bond_law):
    """Free pair with Cundall damping alpha = 0.08: amplitude ratio per cycle (1-a)/(1+a)."""
    alpha = 0.08
    rec, sel, _ = _free_oscillation(bond_law, 0.005, 6, damping=alpha)
    y = rec.col("r")[sel] - (RA + RB)
    peaks = np.flatnonzero((y[1:-1] > y[:-2]) & (y[1:-1] >= y[2:]) & (y[1:-1] > 0)) + 1
    amp = y[peaks]
    ratio = float(np.exp(np.mean(np.diff(np.log(amp))))) if len(amp) > 2 else 0.0
    return _result("cundall_decay", "amplitude ratio per cycle", ratio, (1 - alpha) / (1 + alpha), 1e-3,
                   "per-component Cundall law on a 1-dof oscillator; sign switches resolved to a "
                   "step (omega dt = 0.005)", bond_law, len(amp) >= 4, peaks=int(len(amp)))


@case
def critical_timestep(bond_law):
    """Stability limit of the bonded pair: the largest stable dt found by bisection equals
    2/omega_max of the linearised pair; a time step above the limit is refused.  The bond is
    made unbreakable here: a diverging trial must not break it for the next trial."""
    strong = Material(E_c=MAT.E_c, nu_c=MAT.nu_c, friction_deg=MAT.friction_deg, cohesion=1e15,
                      tensile=1e15, density=MAT.density)
    scene = Scene(positions=[[0, 0, 0], [RA + RB, 0, 0]], radii=[RA, RB], phases=(strong,),
                  bonds=[[0, 1]], roles=("a", "b"), role=[0, 1])
    m = scene.masses()
    kn, ks = INTER.kn(RA, RB), INTER.ks(RA, RB)
    lim = stability_limit(scene.positions, scene.radii, m, [[0, 1]], kn, ks, inertia_factor(3), 3)
    analytic = lim.dt_limit
    refused = False
    try:
        build(scene, Numerics(bond_law=bond_law, damping=0.0, timestep=1.001 * analytic), [Stage(1)])
    except StabilityError:
        refused = True
    default_dt = build(scene, Numerics(bond_law=bond_law, damping=0.0), [Stage(1)]).meta.timestep.dt
    model = Numerics(bond_law=bond_law, damping=0.0, timestep=0.5 * analytic)
    stretch = 0.2e-6
    with Simulation.of(scene, model, [Stage(0)]) as sim:
        sim.run()
        eng = sim.engine

        def stable(dt):
            eng.command(f"set atom 2 x {float(RA + RB + stretch)!r} y 0 z 0")
            eng.command("set atom 1 x 0 y 0 z 0")
            eng.command("velocity all set 0 0 0")
            eng.command("set atom * omega 0 0 0")
            eng.command(f"timestep {float(dt)!r}")
            eng.run(0)
            grow = 0.0
            for _ in range(200):  # 1000 steps, stopped before an unstable pair flies apart
                eng.run(5)
                x = eng.atoms("x")
                grow = max(grow, abs(np.linalg.norm(x[1] - x[0]) - RA - RB) / stretch)
                if grow > 10:
                    return False
            return True

        lo, hi = 0.95 * analytic, 1.05 * analytic
        if not stable(lo) or stable(hi):
            return _result("critical_timestep", "largest stable dt [s]", 0.0, analytic, 0.0,
                           "bracketing failed", bond_law, False)
        while (hi - lo) / analytic > 2e-5:
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if stable(mid) else (lo, mid)
    return _result("critical_timestep", "largest stable dt [s]", 0.5 * (lo + hi), analytic, 1e-3,
                   "bisection to 2e-5 over 1000-step trials; growth near the limit is ~exp(N sqrt(8 eps))",
                   bond_law, refused and default_dt < analytic, refused_above_limit=refused,
                   default_dt=default_dt)


@case
def break_continuity(bond_law):
    """Pair bonded with a 2 um initial overlap, compressed by 30 N and sheared to failure: the normal
    force just after the break vs just before.  bpm-python: the pair contact measures overlap from
    R_A+R_B, so the force jumps by K_n (R_A+R_B-r0) = 40 N; plugin: the contact keeps r0, no jump."""
    overlap0 = 2e-6
    rec, ev, _, kn = _shear_break(bond_law, 30.0, extra_after=20, initial_overlap=overlap0)
    if not ev:
        return _result("break_continuity", "normal force jump [N]", 0.0, 0.0, 0.0, "no break", bond_law, False)
    step_b = ev[0].step
    steps, fn = rec.col("step"), rec.col("fn")
    before = float(fn[steps < step_b][-1])
    later = np.flatnonzero((steps > step_b) & (fn != 0))
    after = float(fn[later[0]]) if later.size else 0.0
    expected = 0.0 if BOND_LAWS[bond_law].contact_keeps_rest_length else kn * overlap0
    jump = after - before
    return _result("break_continuity", "normal force jump [N]", jump, expected, 1e-6,
                   "exact kinematics (distance held); jump measured relative to the force before",
                   bond_law, later.size > 0, rel=abs(jump - expected) / abs(before),
                   fn_before=before, fn_after=after, step_first_contact=int(steps[later[0]]) if later.size else -1)
