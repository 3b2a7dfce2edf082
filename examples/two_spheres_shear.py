"""Two bonded spheres (R_A = 1 mm held, R_B = 2 mm) compressed by 50 N, then sheared at that
held normal force until the bond fails: the shear force at failure is C R_min^2 + F_n tan(mu).

Run:  .venv/bin/python examples/two_spheres_shear.py
"""
import lmpdem
from lmpdem.model.contact import normal_stiffness, shear_limit

RA, RB = 1e-3, 2e-3
mat = lmpdem.CONCRETE
scene = lmpdem.Scene(positions=[[0, 0, 0], [RA + RB, 0, 0]], radii=[RA, RB], phases=(mat,),
                     bonds=[[0, 1]], roles=("a", "b"), role=[0, 1])
model = lmpdem.Numerics(bond_law="bpm-python", damping=0.0, timestep=3e-8)
kn = normal_stiffness(mat.E_c, RA, RB)
delta = 50.0 / kn
stages = [
    lmpdem.Stage(0, {"hold": lmpdem.Hold("a")}),
    lmpdem.Stage(400, {"press": lmpdem.Move("b", (-delta / (400 * 3e-8), 0, 0))}),
    lmpdem.Stage(6000, {"orbit": lmpdem.Orbit("b", radius=RA + RB - delta, angular_velocity=300.0)},
                 remove=("press",)),
]


def broken(sim):
    return bool(sim.break_events())  # stop the stage at the break


with lmpdem.Simulation.of(scene, model, stages) as sim:
    sim.observe(broken)
    sim.run()
    event = sim.break_events()[0]
limit = float(shear_limit(mat.cohesion, mat.tan_mu, 50.0, RA, RB))
print(f"bond broke in {event.mode} at step {event.step}: F_n = {event.F_n:.3f} N, |F_s| = {event.F_s:.3f} N")
print(f"closed form C R^2 + F_n tan(mu) = {limit:.3f} N")
# what this example claims: a shear break at the closed form's force
assert event.mode == "shear", event
assert abs(event.F_s - limit) <= 0.01 * limit, (event.F_s, limit)
