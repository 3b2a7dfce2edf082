"""Exact break criterion of the paper, checked from Python on bpm/rotational bonds ("bpm-python").

Self-contained on purpose (numpy and a ``lammps`` instance only): the deck exporter copies this
file next to an exported deck so that ``run_exact.py`` reproduces an API run without lmpdem.

Criterion (Nitka & Tejchman eqs. 4-5, F_n compression positive): a bond breaks in tension when
-F_n >= T R_min^2, else in shear when |F_s| > C R_min^2 + F_n tan(mu) (never below 0).  A bond found
failing at step n is broken through BPM's own path at step n+1: its bond type (one per bond) gets
critical values so small that BPM's sum criterion exceeds 1 (special lists are updated by BPM and
the pair contact acts at once).  The released normal energy is F_n(n) F_n(n+1)/2K_n (integrator-
consistent, F_n(n+1) from the velocity-Verlet drift of this step), as in the plugin.

Overlapping pairs (r0 < R_A + R_B): the pair style measures overlap from R_A + R_B, so handing such
a pair over at the break would push with K_n (R_A + R_B - r) at once (in a settled packing many
times the bond's tensile strength: a break cascade).  Such a bond is kept in BPM as a sliding
contact instead, as the plugin does (after a shear break, and after a tension break unless
``tension_contact=False``): normal force max(0, K_n (r0 - r)) (its K_r is switched between K_n and
~0 at every check as r crosses r0), **no tangential force** (BPM's shear is elastic from the
rotations and cannot be capped at F_n tan(mu); the plugin's contact is frictional), until
r >= max(r0, R_A + R_B), when it is broken through BPM (no overlap left: no jump).  Units SI.
"""
from __future__ import annotations

import math

import numpy as np

#: compute ids the deck defines for this module (named here, not in ``ids``: an exported deck
#: runs this file without the package): bond/local dist dx dy dz b1 b5 b6 b7, and
#: property/local btype batom1 batom2
BOND_COMPUTE = "lmpdem_bond"
PROP_COMPUTE = "lmpdem_bprop"
TINY = 1e-30
KR_OFF = 1e-200     # K_r of a sliding contact while open (0 would divide inside BPM)
#: BPM's shear angle is acos of a dot product, resolved to ~2e-8 rad: a bond whose |F_s| is below
#: K_s r x this holds round-off (2.7e-13 J on the demo's 394 unstrained bonds), not stored energy
GAMMA_ROUNDOFF = 1e-7
#: likewise |F_n| below K_n r x this is the round-off of r - r0 (1.6e-46 J on the demo at step 0)
STRETCH_ROUNDOFF = 1e-14
OVERLAP_TOL = 1e-9  # |R_A + R_B - r0| below this x (R_A + R_B): not an overlapping pair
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
                 tension_contact=True, log_path=None):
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
        self.tension_contact = bool(tension_contact)
        self.sliding = np.zeros(len(self.kn), dtype=bool)   # kept as a contact from r0
        self.closed = np.zeros(len(self.kn), dtype=bool)    # ... and its K_r is K_n (r < r0)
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

    def _slide(self, k: int, closed: bool) -> None:
        """Coefficients of a sliding contact: K_r = K_n while closed (r < r0), ~0 while open;
        no tangential stiffness; BPM's own criterion off."""
        self.closed[k] = closed
        kr = float(self.kn[k]) if closed else KR_OFF
        self.lmp.command(f"bond_coeff {k + 1} {kr!r} 0.0 0 0 1e100 1e300 1e300 1e300 0 0 0 0")

    def n_sliding(self) -> int:
        return int(np.count_nonzero(self.sliding))

    def state(self):
        """bond_state() of the current step (cached: several users ask at one step)."""
        step = int(self.lmp.extract_global("ntimestep"))
        if self._state is None or self._state[0] != step:
            self._state = (step, bond_state(self.lmp))
        return self._state[1]

    def _predicted(self, s):
        """Centre distance of every listed bond at the next force evaluation: each grain moves by
        dt v + dt^2 f / 2m, the drift of velocity Verlet from this step's v and f (exact for
        grains the integrator moves; approximate for grains a fix drives), added to this step's
        bond vector (minimum image: periodic seams are safe)."""
        lmp = self.lmp
        ids = np.array(lmp.numpy.extract_atom("id"), dtype=np.int64)
        n = len(ids)
        if n == 0 or len(s["r"]) == 0:
            return s["r"].copy()
        v = np.array(lmp.numpy.extract_atom("v"))[:n]
        f = np.array(lmp.numpy.extract_atom("f"))[:n]
        m = np.array(lmp.numpy.extract_atom("rmass"))[:n]
        dt = float(lmp.extract_global("dt"))
        disp = dt * v + (0.5 * dt * dt / m)[:, None] * f
        row = np.full(int(ids.max()) + 1, -1, np.int64)
        row[ids] = np.arange(n)
        ii, jj = s["id_i"], s["id_j"]
        inside = (ii < len(row)) & (jj < len(row))
        i = np.where(inside, row[np.minimum(ii, len(row) - 1)], -1)
        j = np.where(inside, row[np.minimum(jj, len(row) - 1)], -1)
        ok = (i >= 0) & (j >= 0)
        d = s["n"] * s["r"][:, None]
        d[ok] += disp[j[ok]] - disp[i[ok]]
        return np.linalg.norm(d, axis=1)   # an atom not owned here: no drift added for it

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
        fn, fs = s["fn"], s["fs"]
        r_next = self._predicted(s)
        # normal force the next evaluation would give with K_n (compression positive)
        fn_next = self.kn[idx] * (s["r0"] - r_next)
        # sliding contacts: end once apart (r >= max(r0, R_A + R_B)), else follow r vs r0, both
        # judged at the next force evaluation (no one-step delay of the switch)
        for row in np.flatnonzero(self.sliding[idx]):
            k = int(idx[row])
            r, r0 = r_next[row], s["r0"][row]
            if r >= max(r0, self.ra[k] + self.rb[k]):
                self.sliding[k] = False
                self.pending[k] = -fn_next[row] if fn_next[row] != 0 else 1.0
                self._force_break(k, self.pending[k])
            elif (r < r0) != self.closed[k]:
                self._slide(k, bool(r < r0))
        fresh = self.broken[idx] == 0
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
                r, r0, rab = s["r"][row], s["r0"][row], self.ra[k] + self.rb[k]
                closed = bool(r_next[row] < r0)
                keep = (abs(rab - r0) > OVERLAP_TOL * rab and r_next[row] < max(r0, rab)
                        and (mode == 2 or self.tension_contact))
                # released: what the bond held and the contact does not (a closed contact keeps
                # F_n); the normal part in the integrator-consistent form F_n(n) F_n(n+1)/2K_n of
                # docs/plugin.md: F_n(n) was applied, the trial F_n(n+1) is not
                energy = (0.0 if keep and closed else fn[row] * fn_next[row] / (2 * self.kn[k])) + \
                    (fs[row] ** 2 / (2 * self.ks[k]) if self.ks[k] > 0 else 0.0)
                id_a, id_b = int(self.id_a[k]), int(self.id_b[k])
                n = s["n"][row] if int(s["id_i"][row]) == id_a else -s["n"][row]
                delta = self.ra[k] + self.rb[k] - s["r"][row]
                xa = x[tag[id_a]] if id_a in tag else x[tag[id_b]] - s["r"][row] * n
                cp = xa + (self.ra[k] - 0.5 * delta) * n
                ev = (step, time, id_a, id_b, MODES[mode], *cp, float(fn[row]), float(fs[row]), float(energy))
                new.append(ev)
                if keep:
                    self.sliding[k] = True
                    self._slide(k, closed)
                else:
                    self.pending[k] = -fn_next[row] if fn_next[row] != 0 else 1.0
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
        """(normal, shear) elastic energy of the bonds of this rank [J] as the next force
        evaluation holds them: a bond broken at this step (still listed until BPM removes it at
        the next one) holds none (its energy is in the break event), a sliding contact holds its
        normal part while closed and no shear."""
        s = self.state()
        k = s["index"]
        held = np.array([kk not in self.pending for kk in k.tolist()], bool)
        sliding = self.sliding[k]
        fn = np.where(np.abs(s["fn"]) > self.kn[k] * s["r"] * STRETCH_ROUNDOFF, s["fn"], 0.0)
        fn = np.where(held & (~sliding | self.closed[k]), fn, 0.0)
        en = float(np.sum(fn ** 2 / (2 * self.kn[k])))
        ks = self.ks[k]
        fs = np.where(s["fs"] > ks * s["r"] * GAMMA_ROUNDOFF, s["fs"], 0.0)
        fs = np.where(held & ~sliding, fs, 0.0)
        es = float(np.sum(np.where(ks > 0, fs ** 2 / (2 * np.where(ks > 0, ks, 1.0)), 0.0)))
        return en, es
