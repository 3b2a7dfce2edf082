"""Exact break criterion of the paper, checked from Python on bpm/rotational bonds ("bpm-python").

Self-contained on purpose (numpy and a ``lammps`` instance only): the deck exporter copies this
file next to an exported deck so that ``run_exact.py`` reproduces an API run without lmpdem.

Criterion (Nitka & Tejchman eqs. 4-5, F_n compression positive): a bond breaks in tension when
-F_n >= T R_min^2, else in shear when |F_s| > C R_min^2 + F_n tan(mu) (never below 0).  A bond found
failing at step n is broken through BPM's own path at step n+1: its bond type (one per bond) gets
critical values so small that BPM's sum criterion exceeds 1 (special lists are updated by BPM and
the pair contact acts at once).  Units SI.
"""
from __future__ import annotations

import math

import numpy as np

#: compute ids the deck defines for this module
BOND_COMPUTE = "lmpdem_bond"      # bond/local dist dx dy dz b1 b5 b6 b7
PROP_COMPUTE = "lmpdem_bprop"     # property/local btype batom1 batom2
TINY = 1e-30
LOG_HEADER = "# step time id_A id_B mode x y z F_n F_s energy_released\n"
MODES = {1: "tension", 2: "shear"}


def bond_commands() -> list[str]:
    return [f"compute {BOND_COMPUTE} all bond/local dist dx dy dz b1 b5 b6 b7",
            f"compute {PROP_COMPUTE} all property/local btype batom1 batom2"]


def _local(lmp, cid):
    from lammps.constants import LMP_SIZE_COLS, LMP_STYLE_LOCAL, LMP_TYPE_ARRAY

    ncols = lmp.extract_compute(cid, LMP_STYLE_LOCAL, LMP_SIZE_COLS)
    a = lmp.numpy.extract_compute(cid, LMP_STYLE_LOCAL, LMP_TYPE_ARRAY)
    if a is None:
        return np.zeros((0, ncols))
    return np.array(a, dtype=float).reshape(-1, ncols)


def bond_state(lmp):
    """Intact bonds of this rank: dict of arrays (bond index, atom ids, normal and shear force).

    F_I is the force on atom I = batom1; n points from I to J; F_n = -F_I.n (compression +)."""
    b = _local(lmp, BOND_COMPUTE)
    p = _local(lmp, PROP_COMPUTE)
    if len(b) != len(p):
        raise RuntimeError("bond/local and property/local disagree on the bond list")
    # bond/local dx = x_I - x_J
    d = -b[:, 1:4]
    r = b[:, 0]
    n = d / r[:, None]
    f_i = b[:, 5:8]
    fn = -np.einsum("ij,ij->i", f_i, n)
    fs_vec = f_i + fn[:, None] * n
    return {"index": p[:, 0].astype(np.int64) - 1, "id_i": p[:, 1].astype(np.int64),
            "id_j": p[:, 2].astype(np.int64), "r": r, "r0": b[:, 4], "n": n, "fn": fn,
            "fs": np.linalg.norm(fs_vec, axis=1)}


class BondChecker:
    """Applies the exact criterion to bpm/rotational bonds with one bond type per bond.

    Arrays are per bond (in the order of the deck's bonds, bond type = index + 1): atom ids
    with id_a < id_b and their radii [m], K_n, K_s [N/m], tensile limit T R_min^2 and cohesion
    C R_min^2 [N], tan(mu)."""

    def __init__(self, lmp, id_a, id_b, ra, rb, kn, ks, f_tension, f_cohesion, tan_mu,
                 log_path=None):
        self.lmp = lmp
        self.id_a = np.asarray(id_a, np.int64)
        self.id_b = np.asarray(id_b, np.int64)
        if np.any(self.id_a >= self.id_b):
            raise ValueError("BondChecker: id_a must be smaller than id_b for every bond")
        self.kn = np.asarray(kn, float)
        self.ks = np.asarray(ks, float)
        self.f_tension = np.asarray(f_tension, float)
        self.f_cohesion = np.asarray(f_cohesion, float)
        self.tan_mu = np.asarray(tan_mu, float)
        self.ra = np.asarray(ra, float)
        self.rb = np.asarray(rb, float)
        self.broken = np.zeros(len(self.kn), dtype=np.int8)  # 0 intact, else mode
        self.pending: dict[int, float] = {}                 # index -> sign of F_r when forced
        self.events: list[tuple] = []
        self._state = None
        self._log = None
        if log_path is not None:
            self._log = open(log_path, "a", buffering=1)
            if self._log.tell() == 0:
                self._log.write(LOG_HEADER)

    def close(self):
        if self._log is not None:
            self._log.close()
            self._log = None

    def _force_break(self, k: int, fr_sign: float) -> None:
        """Critical values so small that BPM's B = F_r/F_rc + |F_s|/F_sc exceeds 1 next step."""
        frc = math.copysign(TINY, fr_sign)
        self.lmp.command(f"bond_coeff {k + 1} {float(self.kn[k])!r} {float(self.ks[k])!r} 0 0 {frc!r} {TINY!r} "
                         "1e300 1e300 0 0 0 0")

    def state(self):
        """bond_state() of the current step (cached: several users ask at one step)."""
        step = int(self.lmp.extract_global("ntimestep"))
        if self._state is None or self._state[0] != step:
            self._state = (step, bond_state(self.lmp))
        return self._state[1]

    def check(self) -> list[tuple]:
        """Test every intact bond of this rank at the current step; returns new break events
        (step, time, id_A, id_B, mode, x, y, z, F_n, F_s, energy)."""
        s = self.state()
        idx = s["index"]
        present = set(idx.tolist())
        # a forced bond still present (F_r changed sign within the step): force it again
        for k, sign in list(self.pending.items()):
            if k in present:
                row = int(np.flatnonzero(idx == k)[0])
                self._force_break(k, -s["fn"][row] if s["fn"][row] != 0 else -sign)
            else:
                del self.pending[k]
        fresh = self.broken[idx] == 0
        fn, fs = s["fn"], s["fs"]
        tension = -fn >= self.f_tension[idx]
        limit = np.maximum(0.0, self.f_cohesion[idx] + fn * self.tan_mu[idx])
        shear = ~tension & (fs > limit)
        fail = np.flatnonzero(fresh & (tension | shear))
        new = []
        if fail.size:
            step = int(self.lmp.extract_global("ntimestep"))
            time = float(self.lmp.extract_global("atime"))
            x, tag = self._positions()
            for row in fail:
                k = int(idx[row])
                mode = 1 if tension[row] else 2
                self.broken[k] = mode
                energy = fn[row] ** 2 / (2 * self.kn[k]) + \
                    (fs[row] ** 2 / (2 * self.ks[k]) if self.ks[k] > 0 else 0.0)
                id_a, id_b = int(self.id_a[k]), int(self.id_b[k])
                n = s["n"][row] if int(s["id_i"][row]) == id_a else -s["n"][row]
                delta = self.ra[k] + self.rb[k] - s["r"][row]
                xa = x[tag[id_a]] if id_a in tag else x[tag[id_b]] - s["r"][row] * n
                cp = xa + (self.ra[k] - 0.5 * delta) * n
                ev = (step, time, id_a, id_b, MODES[mode], *cp, float(fn[row]), float(fs[row]), float(energy))
                new.append(ev)
                self.pending[k] = -fn[row] if fn[row] != 0 else 1.0
                self._force_break(k, self.pending[k])
                if self._log is not None:
                    self._log.write("%d %.17g %d %d %s %.17g %.17g %.17g %.17g %.17g %.17g\n" % ev)
        self.events.extend(new)
        return new

    def _positions(self):
        ids = np.array(self.lmp.numpy.extract_atom("id"))
        x = np.array(self.lmp.numpy.extract_atom("x"))[: len(ids)]
        return x, {int(t): i for i, t in enumerate(ids)}

    def elastic_energy(self):
        """(normal, shear) elastic energy of the intact bonds of this rank [J]."""
        s = bond_state(self.lmp)
        k = s["index"]
        en = float(np.sum(s["fn"] ** 2 / (2 * self.kn[k])))
        ks = self.ks[k]
        es = float(np.sum(np.where(ks > 0, s["fs"] ** 2 / (2 * np.where(ks > 0, ks, 1.0)), 0.0)))
        return en, es
