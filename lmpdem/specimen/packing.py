"""Random packing of a specimen: placement, frictionless settling in LAMMPS, then bonding.

1. Placement: diameters (largest first) shrunk by s0 so that their measure ratio is
   ``placement_ratio`` are placed at random inside the outline by random sequential addition
   (no overlap where possible within ``max_tries``).
2. Settling (LAMMPS, friction 0, no gravity, inside frictionless walls on the outline): the
   diameters grow back to full size in stages, then the assembly relaxes under Cundall damping
   until the unbalanced force ratio (mean |resultant force| over mean |contact force|) falls
   below ``unbalanced_tol`` (default 1e-3, stricter than YADE's customary 1e-2) or the kinetic
   energy is below ``ke_tol`` of its peak.  Masses during settling are scaled to m ~ d (every
   particle then has the same contact frequency; only the static end state is used).
3. The result is cached on disk by a hash of every input: same inputs and seed, same packing,
   bit for bit.  Bonding touching pairs and removing contact forces is done by ``specimen``.
SI units.
"""
from __future__ import annotations

import hashlib
import json
import logging
import math
import time
import warnings
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from .. import portable, progress
from ..engine import ids
from ..engine.settings import Numerics, settling_timestep
from ..errors import LmpdemWarning
from ..params import check, param
from .geometry import Outline
from ..engine.operations import Grow, Stage
from ..model import memo
from ..model.material import Material
from ..model.scene import Scene

PACKING_VERSION = 1  # bump when the algorithm changes: invalidates caches
log = logging.getLogger(__name__)
PROGRESS_EVERY_S = 5.0  # seconds between two progress messages of a long packing


@dataclass(frozen=True)
class PackingSettings:
    """How a specimen is packed and settled (see the module docstring); SI units."""

    seed: int = param(1, "random seed (same seed, same packing, bit for bit)", lo=0)
    placement_ratio: float | None = param(None, "measure ratio of the shrunk random placement; "
                                          "default 0.45 (2D) / 0.30 (3D)", lo=0.05, hi=0.8)
    # upper bounds: far above any useful value (100-2500 x the defaults), low enough that a typo
    # (1e20) is refused instead of a packing that never ends
    max_tries: int = param(40, "random spots tried per particle before the least overlapping one",
                           lo=1, hi=100_000)
    # lower bound 1.001: a few hundred stages at most (1 + 1e-9 made 3e8 stages, a silent hang)
    growth_per_stage: float = param(1.06, "diameter factor per growth stage", lo=1.001, hi=1.5)
    steps_per_stage: int = param(400, "time steps per growth stage", lo=1, hi=1_000_000)
    damping: float = param(0.5, "Cundall damping while settling", lo=0, hi=1, hi_open=True)
    unbalanced_tol: float = param(1e-3, "settled when mean |resultant| / mean |contact force| is "
                                  "below this", lo=0, hi=1, lo_open=True)
    ke_tol: float = param(1e-8, "or when the kinetic energy is below this fraction of its peak",
                          lo=0, hi=1)
    max_relax_steps: int = param(40000, "upper bound of the relaxation steps", lo=1, hi=100_000_000)
    check_every: int = param(200, "steps between two checks of the settling criteria", lo=1,
                             hi=1_000_000)
    cache: bool = param(True, "reuse a packing cached under the same inputs ($LMPDEM_CACHE or "
                        "~/.cache/lmpdem); not part of the cache key")

    def __post_init__(self):
        check(self, "packing")


@dataclass
class Packing:
    positions: np.ndarray
    radii: np.ndarray
    unbalanced: float    # final unbalanced force ratio
    steps: int
    cached: bool = False
    bonds: np.ndarray | None = None   # (M, 2) bonds the packing brings (an imported file's), or None


def cache_dir() -> Path:
    d = memo.cache_root() / "packings"
    d.mkdir(parents=True, exist_ok=True)
    return d


def _key(outline: Outline, diameters: np.ndarray, material: Material, settings: PackingSettings) -> str:
    h = hashlib.sha256()
    recipe = {k: v for k, v in asdict(settings).items() if k != "cache"}
    h.update(json.dumps({"v": PACKING_VERSION, "outline": outline.packing_fields(), "material": asdict(material),
                         "settings": recipe}, sort_keys=True).encode())
    h.update(np.ascontiguousarray(diameters, dtype=np.float64).tobytes())
    return h.hexdigest()[:24]


def place(outline: Outline, radii: np.ndarray, rng: np.random.Generator, max_tries: int) -> np.ndarray:
    """Random sequential addition, largest first: each particle takes the first of ``max_tries``
    random spots free of overlap, else the spot of smallest overlap (settling resolves it)."""
    from scipy.spatial import cKDTree

    order = np.argsort(-radii, kind="stable")
    pos = np.zeros((len(radii), 3))
    done = np.zeros(0, dtype=int)  # placed, in the tree (an array: indexed for every candidate)
    recent: list[int] = []        # placed since the tree was built
    tree = None
    rmax = float(radii.max())
    for i in order:
        r = radii[i]
        for tries in (4, max_tries):  # most particles find a free spot among a few tries
            cand = outline.random_points(tries, r, rng)
            worst = _overlaps(cand, r, pos, radii, done, recent, tree, rmax)
            free = np.flatnonzero(worst <= 0.0)
            if free.size:
                break
        pos[i] = cand[free[0]] if free.size else cand[int(np.argmin(worst))]
        recent.append(int(i))
        if len(recent) >= 256:
            done = np.concatenate([done, recent])
            recent = []
            tree = cKDTree(pos[done])
    return pos


def _overlaps(cand, r, pos, radii, done, recent, tree, rmax) -> np.ndarray:
    """Deepest overlap of each candidate spot with placed particles, relative to the smaller radius."""
    worst = np.zeros(len(cand))
    if tree is not None:
        for t, nb in enumerate(tree.query_ball_point(cand, r + rmax)):
            if nb:
                jj = done[nb]
                gap = np.linalg.norm(pos[jj] - cand[t], axis=1) - (r + radii[jj])
                worst[t] = max(0.0, float(np.max(-gap / np.minimum(r, radii[jj]))))
    if recent:
        jj = np.asarray(recent)
        gap = np.linalg.norm(pos[jj][None, :, :] - cand[:, None, :], axis=2) - (r + radii[jj])[None, :]
        worst = np.maximum(worst, np.max(-gap / np.minimum(r, radii[jj])[None, :], axis=1))
    return worst


def pack(outline: Outline, diameters: np.ndarray, material: Material,
         settings: PackingSettings = PackingSettings(),
         workdir=None) -> Packing:
    """Pack ``diameters`` [m] into ``outline`` in this process (see module docstring; under
    mpiexec ``packing_job.pack_for_run``).  While a packing is made (not when it comes from the
    cache) logger "lmpdem.specimen.packing" says how it goes (INFO)."""
    diameters = np.asarray(diameters, dtype=float)
    hit = cached(outline, diameters, material, settings)
    if hit is not None:
        return hit
    result = _settle(outline, diameters, material, settings, workdir)
    if settings.cache:
        _write_cache(cache_path(outline, diameters, material, settings), result)
    return result


def cache_path(outline: Outline, diameters: np.ndarray, material: Material, settings: PackingSettings) -> Path:
    """The cache entry of a packing: named by a hash of every input."""
    return cache_dir() / f"{_key(outline, diameters, material, settings)}.npz"


def cached(outline: Outline, diameters: np.ndarray, material: Material, settings: PackingSettings) -> Packing | None:
    """The packing from the cache (None: not there, caching off, or the entry is corrupt)."""
    path = cache_path(outline, diameters, material, settings)
    return read_cache(path, diameters, outline) if settings.cache and path.is_file() else None


class _Monitor:
    """Settled when the unbalanced force ratio falls below ``unbalanced_tol`` or the kinetic
    energy below ``ke_tol`` of its peak (checked after the growth stages).  Says how it goes: a
    bar on a terminal or in a notebook (``progress``), else a log message now and then."""

    def __init__(self, settings: PackingSettings, n_grow: int, max_steps: int):
        self.settings, self.n_grow = settings, n_grow
        self.ke_max, self.unbalanced, self.said = 0.0, math.inf, time.perf_counter()
        self.bar = progress.bar(max_steps, unit="step", unit_scale=True,
                                bar_format="packing: {n_fmt} steps, {elapsed}{postfix}")

    def __call__(self, sim) -> bool:
        self.bar.update(sim.step - self.bar.n)
        if sim.stage_index < self.n_grow:
            return False
        eng, st = sim.engine, self.settings
        ke = eng.global_scalar(ids.KE)
        self.ke_max = max(self.ke_max, ke)
        mean_contact = eng.global_scalar(ids.FORCE_CONTACT)
        self.unbalanced = eng.global_scalar(ids.FORCE_RESULTANT) / mean_contact if mean_contact > 0 else 0.0
        self.bar.set_postfix_str(f"unbalanced force ratio {self.unbalanced:.2e} -> {st.unbalanced_tol:g}", refresh=False)
        if time.perf_counter() - self.said > PROGRESS_EVERY_S:
            self.said = time.perf_counter()
            log.log(logging.DEBUG if not self.bar.disable else logging.INFO,
                    "settling the packing: step %d, unbalanced force ratio %.2e (settled below %g)",
                    sim.step, self.unbalanced, st.unbalanced_tol)
        return self.unbalanced < st.unbalanced_tol or (self.ke_max > 0 and ke < st.ke_tol * self.ke_max)


def _settle(outline, diameters, material, settings, workdir) -> Packing:
    """Random placement of the shrunk particles, then growth and frictionless settling."""
    from ..engine.simulation import Simulation
    from .grading import measure_coeff

    dim = outline.dimension
    rng = np.random.default_rng(settings.seed)
    radii = 0.5 * diameters
    phi0 = settings.placement_ratio or (0.45 if dim == 2 else 0.30)
    c, p = measure_coeff(dim)
    vi = float(np.sum(c * portable.power(diameters, p))) / outline.measure()
    s0 = min(1.0, (phi0 / vi) ** (1.0 / dim))
    log.info("placing %d particles at random, then settling them (a packing of this size is made once "
             "and cached)", len(radii))
    pos = place(outline, s0 * radii, rng, settings.max_tries)
    n_grow = 0 if s0 >= 1.0 else int(math.ceil(math.log(1.0 / s0) / math.log(settings.growth_per_stage)))
    scene, model, stages, walls = _settling_program(outline, pos, radii, s0, n_grow, material, settings)
    monitor = _Monitor(settings, n_grow, sum(s.steps for s in stages))
    try:
        with Simulation.of(scene, model, stages, workdir=workdir, commands=walls) as sim:
            sim.observe(monitor, every=settings.check_every)
            sim.run()
            out = sim.engine.snapshot("x", "radius")
            steps = sim.step
    finally:
        monitor.bar.close()
    result = Packing(out["x"], out["radius"], monitor.unbalanced, steps)
    if dim == 2:
        result.positions[:, 2] = 0.0
    return result


def _settling_program(outline, pos, radii, s0, n_grow, material, settings):
    """(scene, model, stages, extra commands) of the settling: particles grown from s0 x radii
    in ``n_grow`` stages, then relaxed inside frictionless walls on the outline."""
    dim = outline.dimension
    g = (1.0 / s0) ** (1.0 / n_grow) if n_grow else 1.0
    # settling masses: m ~ d (uniform contact frequency); physical masses return for loading
    m_ref = 4.0 / 3.0 * math.pi * radii.max() ** 3 * material.density
    masses = m_ref * radii / radii.max()
    scene = Scene(pos, s0 * radii, (Material(material.E_c, 0.0, 0.0, 0.0, 0.0, material.density),),
                  dimension=dim, mass=masses)
    dt = settling_timestep(radii, material.E_c, dim, masses)
    model = Numerics(bond_law="bpm-python", contact_law="granular", damping=settings.damping,
                  timestep=dt, contact_classes=24, dynamic_radius=True,
                  skin=0.4 * float(radii.max()) * (g - 1) + 0.2 * float(radii.min()))
    stages = [Stage(settings.steps_per_stage, {"grow": Grow("specimen", g, settings.steps_per_stage)},
                    remove=("grow",) if k else (), name=f"grow{k}") for k in range(n_grow)]
    stages.append(Stage(settings.max_relax_steps, remove=("grow",) if n_grow else (), name="relax"))
    # wall stiffness of the smallest particle's contact: stable for every particle at this dt
    walls = outline.region_commands(ids.OUTLINE) + [
        f"fix {ids.WALLS} all wall/gran/region granular hooke {2 * material.E_c * float(radii.min())!r} 0 "
        f"tangential linear_nohistory 0 0 damping mass_velocity region {ids.OUTLINE}",
        # weak viscous drag stops rattlers, on which Cundall damping (force-proportional) cannot act
        f"fix {ids.DRAG} all viscous {float(masses.min()) / (200 * dt)!r}",
        # the unbalanced force ratio: mean |resultant| over mean |contact force| (global sums)
        f"variable {ids.FORCE_RESULTANT} atom sqrt(fx*fx+fy*fy+fz*fz)",
        f"compute {ids.FORCE_RESULTANT} all reduce ave v_{ids.FORCE_RESULTANT}",
        f"compute {ids.PAIRS} all pair/local force",
        f"compute {ids.FORCE_CONTACT} all reduce aveabs c_{ids.PAIRS} inputs local",
        f"compute {ids.KE} all ke"]
    return scene, model, stages, walls


def _digest(positions, radii) -> str:
    return hashlib.sha256(np.ascontiguousarray(positions, "<f8").tobytes()
                          + np.ascontiguousarray(radii, "<f8").tobytes()).hexdigest()


def read_cache(path: Path, diameters: np.ndarray, outline: Outline) -> Packing | None:
    """A cached packing, checked (the digest it was written with, n particles of the radii
    asked for, finite, inside the outline's box); None, with a warning naming the entry, if
    it is unreadable or wrong (it is then packed again and rewritten)."""
    n = len(diameters)
    try:
        with np.load(path, allow_pickle=False) as z:
            p = Packing(z["positions"], z["radii"], float(z["unbalanced"]), int(z["steps"]), cached=True)
            digest = str(z["digest"]) if "digest" in z else ""
        if p.positions.shape != (n, 3) or p.radii.shape != (n,):
            raise ValueError("wrong shape")
        if digest != _digest(p.positions, p.radii):
            raise ValueError("its contents do not match the digest they were written with")
        box = np.array([outline.width, outline.height, outline.depth if outline.dimension == 3 else 0.0])
        reach = float(diameters.max())
        if not (np.all(np.isfinite(p.positions)) and np.all(p.positions >= -reach)
                and np.all(p.positions <= box + reach) and np.all(p.radii > 0)):
            raise ValueError("positions outside the specimen or radii not positive")
        return p
    except Exception as exc:   # a truncated zip, a foreign file, missing arrays
        warnings.warn(f"packing cache entry {path} is corrupt ({type(exc).__name__}: {exc}); "
                      "packing again and replacing it", LmpdemWarning, stacklevel=3)
        return None


def _write_cache(path: Path, p: Packing) -> None:
    """Written to a temporary file and renamed: a kill never leaves a half-written entry."""
    memo.write_whole(path, lambda tmp: np.savez(tmp, positions=p.positions, radii=p.radii, unbalanced=p.unbalanced,
                                                steps=p.steps, digest=np.array(_digest(p.positions, p.radii))))
