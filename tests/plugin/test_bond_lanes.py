"""The vector kernels of bond_style lmpdem/cohfrict (2 bonds per SSE2 register, 4 per AVX2
register where the CPU has AVX2; `kernel auto`, the default, takes the widest) give results
identical bit for bit to the scalar reference path (`kernel scalar`).

The 216-atom cluster of test_parallel_restart covers intact bonds, tension and shear breaks,
sliding bonds, removals in the middle of a vector pair, pair contacts and per-step twist angles
above the 1e-3 rad of the series (cos/sin lanes); the nu_c = 0 variant has no tangential
increment (ks = 0 lanes); the lattice has fixed plates (zero spin: phi = 0 lanes)."""
import numpy as np
import pytest

from lmpdem.engine.runtime import cpu_flags

from plugin_helpers import (lattice_press, lattice_setup, CLUSTER_FIXES, CLUSTER_PHYSICS, CLUSTER_SETUP, CLUSTER_START,
                            DUMP_FINAL, EC, NUC, TANMU, cluster_data, read_breaks, read_dump,
                            run_lmp, write_cluster)
from lmpdem.engine import runtime


def _deck(kernel, nuc):
    phys = CLUSTER_PHYSICS.format(EC=EC, NUC=nuc, TANMU=TANMU, log=f"log breaks.txt kernel {kernel}")
    return (f"plugin load {runtime.plugin_path()}\n" + CLUSTER_SETUP + phys + CLUSTER_START
            + CLUSTER_FIXES + "run 2000\n" + DUMP_FINAL)


def _run(tmp_path, name, deck, write=write_cluster):
    w = tmp_path / name
    w.mkdir()
    write(w / "cluster.data")
    run_lmp(deck, w)
    return (read_dump(w / "final.dump"), (w / "tallies.txt").read_text(),
            [(r["step"], r["id_a"], r["id_b"], r["mode"], r["fn"], r["fs"], r["energy"])
             for r in read_breaks(w / "breaks.txt")])


#: the vector kernels this machine runs (sse2 always, avx2 where the CPU has it)
KERNELS = ["sse2"] + (["avx2"] if "avx2" in cpu_flags() else [])


@pytest.mark.parametrize("nuc", [NUC, 0.0])
def test_lanes_equal_scalar_cluster(tmp_path, nuc):
    scalar = _run(tmp_path, "scalar", _deck("scalar", nuc))
    if nuc > 0:
        assert sum(1 for b in scalar[2] if b[3] == "shear") > 100    # the scenario breaks bonds
    for kernel in KERNELS:
        lanes = _run(tmp_path, kernel, _deck(kernel, nuc))
        assert np.array_equal(lanes[0], scalar[0]), kernel
        assert lanes[1] == scalar[1], kernel
        assert lanes[2] == scalar[2], kernel


def _lattice_deck(kernel, cohesion=140e6, shift=0.0, steps=300):
    """The lattice deck; the top layer moved sideways at `shift` m/s as well."""
    press = lattice_press(0.05).replace("move linear 0 0 -0.05", f"move linear {shift} 0 -0.05")
    return (f"plugin load {runtime.plugin_path()}\n" + lattice_setup(2) + f"""
bond_style lmpdem/cohfrict kernel {kernel}
bond_coeff 1 {EC} {NUC} {TANMU} 25e6 {cohesion}
pair_style lmpdem/contact
pair_coeff * * {EC} {NUC} {TANMU}
compute cb all lmpdem/bond
compute cc all lmpdem/contact
""" + press + f"""
thermo 100
thermo_style custom step pe ebond c_cb[1] c_cb[2]
run {steps}
write_dump all custom final.dump id x y z vx vy vz omegax omegay omegaz fx fy fz modify sort id format float %.17g
print "$(c_cb[1]:%.17g) $(c_cb[2]:%.17g) $(c_cb[5]) $(c_cc[1]:%.17g) $(bonds) $(c_cb[6]) $(c_cb[4]:%.17g)" file tallies.txt screen no
""")


@pytest.mark.parametrize("case", ["intact", "sliding"])
def test_lanes_equal_scalar_lattice(tmp_path, case):
    """6x6x6 lattice with face diagonals: fixed bottom plate (zero spins), thermo every 100
    steps (energy steps take the scalar path).  "sliding": weak cohesion (C = 0.5 MPa) and the
    top layer also moved sideways, so that bonds break in shear and go on sliding under
    pressure (capped and not) for thousands of steps."""
    def write(p):
        cluster_data(p, n=(6, 6, 6), diagonals=True, **({} if case == "intact" else dict(rmean=1e-3, ramp=8e-7)))

    args = {} if case == "intact" else dict(cohesion=0.5e6, shift=0.2, steps=3000)
    out = {}
    for k in ["scalar"] + KERNELS:
        deck = _lattice_deck(k, **args)
        w = tmp_path / k
        w.mkdir()
        write(w / "cluster.data")
        run_lmp(deck, w)
        out[k] = (read_dump(w / "final.dump"), (w / "tallies.txt").read_text())
    t = out["scalar"][1].split()
    if case == "sliding":
        assert float(t[5]) > 50 and float(t[6]) > 0.0     # sliding bonds at the end, their friction
    for k in KERNELS:
        assert np.array_equal(out[k][0], out["scalar"][0]), k
        assert out[k][1] == out["scalar"][1], k
