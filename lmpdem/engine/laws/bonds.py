"""Bond laws: lmpdem's bond style (``plugin``) and bpm/rotational checked from Python
(``bpm-python``); a scene without bonds has ``NoBonds``."""
from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np

from ...errors import LmpdemError
from ..commands import Command, num
from ..hooks import Hook
from ..triggers import Periodic
from ..ids import BOND_TALLY, BPM_BUILTIN, SNAP_BONDS
from .records import BREAK_LOG, BUILTIN_COEFFS_NAME, HUGE, BondState, BreakEvent, BreakLog


# -- bond laws -----------------------------------------------------------------------------------
class BondLaw:
    """Base: a scene without bonds needs nothing of a bond law."""

    name = ""
    default_contact = "plugin"
    #: after a break in shear, the pair's contact measures its overlap from the bond's rest
    #: length (no force jump) rather than from R_A + R_B
    contact_keeps_rest_length = False
    #: the most MPI ranks the law runs on (None: any number)
    max_ranks = None
    #: the law reads the grains' orientations (quaternions), so the integrator must update them
    needs_orientation = False
    #: why a checkpointed run cannot resume with this law ("" if it can)
    no_resume = ""

    def __init__(self, scene, model):
        self.scene = scene
        self.model = model

    def types_and_coeffs(self) -> tuple[np.ndarray, list[str], dict]:
        """(bond type of every bond, bond_coeff arguments, files the deck includes)."""
        raise NotImplementedError

    def style(self) -> str:
        raise NotImplementedError

    def after_coeffs(self) -> list[str]:
        """Commands after the pair coefficients: switches and what the run loop reads."""
        return []

    def updater(self):
        """The law's Python-side work during the run (``engine.hooks.Hook``), or None."""
        return None

    def state(self, sim) -> BondState:
        raise NotImplementedError

    def breaks(self, sim) -> list[BreakEvent]:
        raise NotImplementedError

    def snapshot_commands(self) -> list[str]:
        return []

    def snapshot(self, engine) -> dict:
        return {}

    def thermo(self) -> list[str]:
        return []

    def elastic_energy_expression(self) -> str | None:
        """The bonds' stored elastic energy as a LAMMPS formula (None: not known to LAMMPS)."""
        return None

    def broken_expression(self) -> str | None:
        """The number of broken bonds as a LAMMPS formula (None: not known to LAMMPS)."""
        return None

    def export(self, directory: Path) -> str:
        """Write what an exported deck needs besides in.lmpdem; returns a note for the user."""
        return ""

    def close(self) -> None:
        pass


class NoBonds(BondLaw):
    def elastic_energy_expression(self):
        return "0"

    def types_and_coeffs(self):
        return np.zeros(0, int), [], {}

    def state(self, sim):
        return BondState()

    def breaks(self, sim):
        return []


class PluginBond(BondLaw):
    """lmpdem/cohfrict: the exact law checked every step inside LAMMPS, one bond type per pair
    of phases; breaks logged by the style."""

    name = "plugin"
    default_contact = "plugin"
    contact_keeps_rest_length = True
    log = None   # the break log, read incrementally

    def types_and_coeffs(self):
        sc = self.scene
        pa = np.minimum(sc.phase[sc.bonds[:, 0]], sc.phase[sc.bonds[:, 1]])
        pb = np.maximum(sc.phase[sc.bonds[:, 0]], sc.phase[sc.bonds[:, 1]])
        keys, inv = np.unique(np.stack([pa, pb], axis=1), axis=0, return_inverse=True)
        coeffs = []
        for k, (a, b) in enumerate(keys):
            it = sc.interactions(int(a), int(b))
            coeffs.append(f"{k + 1} {num(it.E_c)} {num(it.nu_c)} {num(it.tan_mu)} "
                          f"{num(it.tensile)} {num(it.cohesion)}")
        return inv.reshape(-1) + 1, coeffs, {}

    def style(self):
        line = "bond_style lmpdem/cohfrict log{} " + f"{BREAK_LOG} tension {self.model.tension_break}"
        # a resumed run goes on appending to the break log
        return Command(line.format(""), "styles", resumed=line.format("/append"))

    def after_coeffs(self):
        return [f"compute {BOND_TALLY} all lmpdem/bond"]

    def state(self, sim):
        v = sim.engine.global_vector(BOND_TALLY)
        return BondState(*(float(x) for x in v[:4]), *(int(x) for x in v[4:8]))

    def breaks(self, sim):
        if self.log is None:
            self.log = BreakLog(sim.workdir / BREAK_LOG)
        return self.log.read()

    def snapshot_commands(self):
        # F_n, |F_s|, state, id_A, id_B of every bond still in the list (intact or sliding)
        return [f"compute {SNAP_BONDS[0]} all bond/local b1 b2 b3 b5 b6"]

    def snapshot(self, engine):
        b = engine.local_array(SNAP_BONDS[0])
        b = b[b[:, 2] > 0]
        return {"bonds": b[:, 3:5].astype(np.int64), "bond_force": b[:, 0:2],
                "bond_state": b[:, 2].astype(np.int8)}

    def thermo(self):
        return [f"c_{BOND_TALLY}[{k}]" for k in (1, 2, 3, 5, 7, 8)]

    def elastic_energy_expression(self):
        return f"c_{BOND_TALLY}[1]+c_{BOND_TALLY}[2]"

    def broken_expression(self):
        return f"c_{BOND_TALLY}[7]+c_{BOND_TALLY}[8]"


class BpmPythonBond(BondLaw):
    """bpm/rotational with its own criterion disabled (one bond type per bond); the exact
    criterion is checked from Python every ``check_every`` steps (``bondcheck``).  One rank.
    A broken bond of an overlapping pair (r0 < R_A + R_B) stays in BPM as a frictionless contact
    from r0 until the spheres part (``bondcheck``): no force jump at the break."""

    name = "bpm-python"
    # the plugin's contact: the same linear law as pair_style granular (K_n from the radii,
    # K_s = nu_c K_n, Coulomb cap), and it books its friction, which granular does not: with
    # granular the demo's energy balance stays at 6.5e-3, with it 1.2e-4 (docs/verification.md)
    default_contact = "plugin"
    contact_keeps_rest_length = True
    max_ranks = 1
    needs_orientation = True    # bpm/rotational's shear and moments come from the rotations
    no_resume = ("bond_law = 'bpm-python' keeps its broken-bond state in Python, which a LAMMPS "
                 "restart file does not hold; checkpointed runs use bond_law = 'plugin'")

    def __init__(self, scene, model):
        super().__init__(scene, model)
        self.checker = None

    def coeffs(self, builtin: bool) -> list[str]:
        """One bond type per bond: K_r, K_s from the radii; no bending/twisting.  builtin=False
        disables BPM's criterion; builtin=True sets BPM's own sum criterion F_r/F_rc + |F_s|/F_sc
        >= 1 with F_rc = T R^2, F_sc = C R^2 (the pure-lmp deck's approximate option)."""
        sc = self.scene
        out = []
        for b, ((i, j), it) in enumerate(zip(sc.bonds, sc.bond_interactions())):
            ra, rb = sc.radii[i], sc.radii[j]
            rmin2 = min(ra, rb) ** 2
            frc = max(it.tensile * rmin2, 1e-300) if builtin else HUGE  # 0 would divide inside BPM
            fsc = max(it.cohesion * rmin2, 1e-300) if builtin else HUGE
            out.append(f"{b + 1} {num(it.kn(ra, rb))} {num(it.ks(ra, rb))} 0 0 {num(frc)} {num(fsc)} "
                       f"{HUGE:g} {HUGE:g} 0 0 0 0")
        return out

    def types_and_coeffs(self):
        files = {BUILTIN_COEFFS_NAME: "\n".join(f"bond_coeff {c}" for c in self.coeffs(True)) + "\n"}
        return np.arange(1, self.scene.n_bonds + 1), self.coeffs(False), files

    def style(self):
        return "bond_style bpm/rotational smooth no break yes"

    def after_coeffs(self):
        from ..bondcheck import bond_commands

        # the pure-lmp deck can switch to BPM's own (approximate) criterion: -var lmpdem_bpm_builtin 1
        return [f"variable {BPM_BUILTIN} index 0",
                f'if "${{{BPM_BUILTIN}}} == 1" then "include {BUILTIN_COEFFS_NAME}"'] + bond_commands()

    def updater(self):
        return _ExactCriterion(self)

    def state(self, sim):
        c = self.checker
        if c is None:
            return BondState(intact=self.scene.n_bonds)
        en, es = c.elastic_energy()
        modes = [e[4] for e in c.events]
        sliding = c.n_sliding()
        return BondState(en, es, float(sum(e[10] for e in c.events)), 0.0,
                         len(c.state()["index"]) - sliding, sliding,
                         modes.count("tension"), modes.count("shear"))

    def breaks(self, sim):
        return [] if self.checker is None else [BreakEvent(*e) for e in self.checker.events]

    def snapshot_commands(self):
        return [f"compute {SNAP_BONDS[0]} all bond/local dist",
                f"compute {SNAP_BONDS[1]} all property/local batom1 batom2"]

    def snapshot(self, engine):
        return {"bonds": engine.local_array(SNAP_BONDS[1]).astype(np.int64).reshape(-1, 2)}

    def export(self, directory):
        here = Path(__file__).resolve().parents[1]
        shutil.copyfile(here / "bondcheck.py", directory / "bondcheck.py")
        shutil.copyfile(here / "deck_runner.py", directory / "run_exact.py")
        cfg = {"check_every": self.model.check_every, "arrays": checker_arrays(self.scene, self.model)}
        (directory / "bondcheck.json").write_text(json.dumps(cfg))
        return ("bpm-python: the exact criterion runs in Python: python run_exact.py; pure lmp "
                f"breaks no bond (-var {BPM_BUILTIN} 1: BPM's own sum criterion)")

    def close(self):
        if self.checker is not None:
            self.checker.close()


class _ExactCriterion(Hook):
    """bpm-python's criterion every ``model.check_every`` steps, before anything reads the step."""

    updater = True

    def __init__(self, law: BpmPythonBond):
        self.law = law
        self.trigger = Periodic(law.model.check_every)

    def attach(self, sim):
        from ..bondcheck import BondChecker

        if sim.engine.nprocs > 1:
            raise LmpdemError("bond_law='bpm-python' checks bonds from one Python process; "
                              "run it on 1 rank (MPI runs use bond_law='plugin')")
        self.law.checker = BondChecker(sim.lmp, **checker_arrays(self.law.scene, self.law.model),
                                       log_path=sim.workdir / BREAK_LOG)

    def act(self, sim):
        self.law.checker.check()


def checker_arrays(scene, model=None) -> dict:
    """Per-bond arrays of the exact criterion (BondChecker keyword arguments), deck bond order;
    ``model.tension_break`` = 'end' hands an overlapping pair to the pair style at a tension break."""
    a = np.minimum(scene.bonds[:, 0], scene.bonds[:, 1])
    b = np.maximum(scene.bonds[:, 0], scene.bonds[:, 1])
    inter = scene.bond_interactions()
    ra, rb = scene.radii[a], scene.radii[b]
    rmin2 = np.minimum(ra, rb) ** 2
    return dict(
        id_a=(a + 1).tolist(), id_b=(b + 1).tolist(), ra=ra.tolist(), rb=rb.tolist(),
        kn=[float(it.kn(x, y)) for it, x, y in zip(inter, ra, rb)],
        ks=[float(it.ks(x, y)) for it, x, y in zip(inter, ra, rb)],
        f_tension=(np.array([it.tensile for it in inter]) * rmin2).tolist(),
        f_cohesion=(np.array([it.cohesion for it in inter]) * rmin2).tolist(),
        tan_mu=[float(it.tan_mu) for it in inter],
        tension_contact=model is None or model.tension_break == "contact")
