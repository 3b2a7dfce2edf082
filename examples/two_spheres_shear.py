"""Two bonded spheres (R_A = 1 mm held, R_B = 2 mm) compressed by 50 N, then sheared at that
held normal force until the bond fails: the shear force at failure is C R_min^2 + F_n tan(mu).

Run:  .venv/bin/python examples/two_spheres_shear.py
"""
import numpy as np

import lmpdem
from lmpdem.model.contact import normal_stiffness, shear_limit

RA, RB = 1e-3, 2e-3
mat = lmpdem.CONCRETE
scene = lmpdem.Scene(positions=[[0, 0, 0], [RA + RB, 0, 0]], radii=[RA, RB], phases=(mat,),
                     bonds=[[0, 1]], roles=("a", "b"), role=[0, 1])
model = lmpdem.Model(bond_law="bpm-python", damping=0.0, timestep=3e-8)
kn = normal_stiffness(mat.E_c, RA, RB)
delta = 50.0 / kn
stages = [
    lmpdem.Stage(0, {"hold": lmpdem.Hold("a")}),
    lmpdem.Stage(400, {"press": lmpdem.Move("b", (-delta / (400 * 3e-8), 0, 0))}),
    lmpdem.Stage(6000, {"orbit": lmpdem.Orbit("b", radius=RA + RB - delta, angular_velocity=300.0)},
                 remove=("press",)),
]
history = []


def record(sim):
    x, f = sim.engine.atoms("x"), sim.engine.atoms("f")
    n = (x[1] - x[0]) / np.linalg.norm(x[1] - x[0])
    fn = f[1] @ n
    history.append((sim.step, fn, np.linalg.norm(f[1] - fn * n)))
    return bool(sim.checker.events)  # stop the stage at the break


with lmpdem.Simulation(scene, model, stages) as sim:
    sim.observe(record)
    sim.run()
    step, _, _, _, mode, *_, fn, fs, energy = sim.checker.events[0]
print(f"bond broke in {mode} at step {step}: F_n = {fn:.3f} N, |F_s| = {fs:.3f} N")
print(f"closed form C R^2 + F_n tan(mu) = {float(shear_limit(mat.cohesion, mat.tan_mu, 50.0, RA, RB)):.3f} N")
