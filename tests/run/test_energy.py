"""The energy meter on a bonded pair flying apart (no plates, W = 0): the stored elastic energy
and the change of kinetic energy cancel, and with Cundall damping the tally takes the rest."""

from lmpdem import Numerics, Scene, Simulation, Stage
from lmpdem.run.energy import EnergyMeter, energy_commands


def imbalance(damping, dt):
    """Largest |E_elastic + dE_kin + D_damping| over the first 40 us, relative to the largest
    elastic energy, and the damping tally at the end (same relation)."""
    scene = Scene([[0, 0, 0], [3e-3, 0, 0]], [1e-3, 2e-3], bonds=[[0, 1]],
                  velocities=[[-0.01, 0.002, 0], [0.01, -0.001, 0]])
    rows = []
    with Simulation.of(scene, Numerics(damping=damping, timestep=dt), [Stage(int(round(4e-5 / dt)))],
                    commands=energy_commands(3, "cylinder")) as sim:
        meter = EnergyMeter(sim)
        sim.observe(lambda s: rows.append(meter.read()) and None, every=int(round(1e-6 / dt)))
        sim.run()
    assert all(r["W"] == 0 for r in rows)
    e_el = max(r["E_elastic"] for r in rows)
    total = max(abs(r["E_elastic"] + r["dE_kin"] + r["D_damping"]) for r in rows)
    return total / e_el, rows[-1]["D_damping"] / e_el


def test_without_damping_elastic_and_kinetic_cancel():
    # velocity Verlet's energy oscillates by about (omega dt)^2 / 8 = 1e-4 here (omega dt = 0.03)
    err, dissipated = imbalance(0.0, 2e-8)
    assert err < 1e-3 and dissipated == 0


def test_damping_tally_closes_the_balance_to_first_order_in_dt():
    """Cundall damping switches sign with f.v, so its work is a sum over a discontinuous
    integrand: the balance error is first order in dt (measured: 4.5e-3 of the peak elastic
    energy at omega dt = 0.03, alpha = 0.2, where the tally holds 2.9 times that energy)."""
    coarse, dissipated = imbalance(0.2, 2e-8)
    fine, _ = imbalance(0.2, 1e-8)
    assert dissipated > 1.0
    assert coarse < 1e-2 and 1.6 < coarse / fine < 2.4
