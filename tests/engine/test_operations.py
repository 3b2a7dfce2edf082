"""Loading operations: what each does to the particles of its role (SI units)."""
import numpy as np
import pytest

from lmpdem import Displace, Force, Hold, Numerics, Move, Orbit, Scene, Simulation, Stage
from lmpdem.engine.operations import Grow, PlateGrains
from lmpdem.errors import ParameterError

DT = 1e-8
MODEL = Numerics(damping=0.0, timestep=DT)


def two_apart():
    """Two unbonded spheres far apart: nothing but the operations acts on them."""
    return Scene([[0, 0, 0], [0.01, 0, 0]], [1e-3, 1e-3], roles=("a", "b"), role=[0, 1])


def run(scene, ops, steps=100):
    with Simulation.of(scene, MODEL, [Stage(steps, ops)]) as sim:
        sim.run()
        return sim.engine.snapshot("x", "v", "radius")


def test_move_and_hold():
    a = run(two_apart(), {"hold": Hold("a"), "move": Move("b", (0.0, 2.0, None))})
    assert np.allclose(a["x"][0], 0.0, atol=0)
    assert a["x"][1][1] == pytest.approx(2.0 * 100 * DT, rel=1e-12)
    assert a["x"][1][0] == pytest.approx(0.01, rel=1e-12)   # free component: no force, stays


def test_force_accelerates_a_free_particle():
    sc = two_apart()
    a = run(sc, {"push": Force("b", (1.0, 0.0, 0.0))})
    m = sc.masses()[1]
    assert a["v"][1][0] == pytest.approx(100 * DT / m, rel=1e-9)


def test_displace_shifts_once():
    a = run(two_apart(), {"shift": Displace("b", (0.0, 0.0, 1e-3))}, steps=5)
    assert a["x"][1][2] == pytest.approx(1e-3, rel=1e-12)


def test_orbit_keeps_the_distance_to_the_centre():
    a = run(two_apart(), {"hold": Hold("a"), "orbit": Orbit("b", (0, 0, 0), 0.01, 1000.0)}, steps=500)
    assert np.linalg.norm(a["x"][1]) == pytest.approx(0.01, rel=1e-9)
    assert a["x"][1][1] > 0


def test_grow_scales_diameters():
    with Simulation.of(two_apart(), Numerics(damping=0.0, timestep=DT, dynamic_radius=True),
                    [Stage(100, {"grow": Grow("b", 1.2, 100)})]) as sim:
        sim.run()
        a = sim.engine.snapshot("radius")
    assert a["radius"][1] == pytest.approx(1.2e-3, rel=1e-12) and a["radius"][0] == 1e-3


def test_plate_grains_prescribed_along_the_axis_free_across():
    sc = two_apart()
    a = run(sc, {"plate": PlateGrains("b", -0.5, axis=0), "pull": Force("b", (0.0, 1.0, 0.0))})
    assert a["x"][1][0] == pytest.approx(0.01 - 0.5 * 100 * DT, rel=1e-12)   # axis: prescribed
    assert a["v"][1][1] == pytest.approx(100 * DT / sc.masses()[1], rel=1e-9)  # across: free


def test_bad_operations():
    with pytest.raises(ParameterError, match="3 components"):
        Move("b", (1.0, 0.0))
    with pytest.raises(ParameterError, match="role"):
        run(two_apart(), {"m": Move("nobody", (0, 0, 0))})
    with pytest.raises(ParameterError, match="identifier"):
        Stage(1, {"not a name": Hold("a")})


@pytest.mark.parametrize("rigid", [False, True])
def test_a_rigid_hold_does_not_compute_the_contacts_inside_its_role(rigid):
    """Two overlapping grains of one held role: with rigid=True their contact acts on nothing
    and is not computed (no contact, no force, no elastic energy); a grain of another role
    still touches them."""
    sc = Scene([[0, 0, 0], [1.9e-3, 0, 0], [0, 1.99e-3, 0]], [1e-3, 1e-3, 1e-3], roles=("p", "s"),
               role=[0, 0, 1])
    with Simulation.of(sc, MODEL, [Stage(10, {"hold": Hold("p", rigid=rigid), "fix": Hold("s")})]) as sim:
        sim.run()
        n_contacts = sim.engine.global_vector("lmpdem_contact_tally")[3]
        f = sim.engine.snapshot("f")["f"]
    assert n_contacts == (2 if not rigid else 1)
    # the p-p overlap (0.1 mm) pushes the two p grains apart only when it is computed
    assert (abs(f[1][0]) > 1e3) == (not rigid)


def test_rigid_move_needs_every_component():
    with pytest.raises(ParameterError, match="rigid=True"):
        Move("p", (0.0, None, 0.0), rigid=True)
