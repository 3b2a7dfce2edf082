"""The paper's parametric studies (section 3, Figs. 3-12) as named sweeps, each in a full version
(the paper's specimens) and a quick one (small specimens that run in seconds, for the tests).

A study is a list of points; a point is one of the paper's scene files (``inputs/``) plus
``section.key=value`` overrides, run once per packing seed (``packing.seed``).  Every setting
that is not the studied one is the paper's: 2D one-phase, d_min 1 mm, d50 2 mm, d_max 12 mm,
V_I 90 %, E_c 15 GPa, Cundall damping 0.08 (0.1 in tension), the default plate grains (free
horizontally), at the strain rates of ``RATE``.  SI units.
"""
from __future__ import annotations

from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from ..errors import ParameterError

#: the folder of the paper's scene files: package data (lmpdem/inputs links to the checkout's
#: inputs/, whose files a wheel carries), resolved so that commands name the checkout's inputs/
INPUTS = Path(str(resources.files("lmpdem") / "inputs")).resolve()

#: strain rate [1/s] of every point but the strain-rate study's own.  Against the converged
#: references at the paper's counts (bench/report.md, speed against error): tension at 0.03 /s
#: keeps E and the peak within the benchmark's 2 %; compression at 0.3 /s keeps E, its peak
#: does not (the peak of one packing moves by several % from rate to rate without a trend: the
#: strain-rate study) but stays within the spread over packings
RATE = {"compression": 0.3, "tension": 0.03}
#: the paper's grain counts (docs/specimens.md): sphere volume over a 3.2 mm layer, stresses
#: over the same depth
LAYER = ("specimen.measure_2d=layer", "specimen.layer_depth=0.0032", "output.depth_2d=0.0032")
#: quick versions: 30 % of the paper's specimens (a 30 mm prism, a 45 mm dog-bone), grains of
#: 1-4 mm (a couple of hundred), plates 2 mm thick, loaded at 1 /s, area convention; tension
#: runs to its final strain (0.06 %, cheap at this size): on such small specimens the stop rule
#: can fire on the plates' start-up ringing (a three-phase dog-bone stopped after 54 steps)
QUICK_RATE = 1.0
QUICK = ("specimen.scale=0.3", "grading.d_max=0.004", "plates.thickness=0.002")
QUICK_TENSION = ("loading.stop_fraction=0",)
MODES = ("compression", "tension")
SCENES = {"compression": "compression_2d.toml", "tension": "tension_2d.toml"}


@dataclass(frozen=True)
class Point:
    """One curve of a study: ``scene`` (a file name in ``inputs/`` or a path) with ``sets``;
    ``value`` is the studied quantity (in the unit of the study's axis), ``label`` its legend."""

    mode: str
    value: float
    label: str
    scene: str
    sets: tuple[str, ...] = ()

    @property
    def scene_path(self) -> Path:
        p = Path(self.scene)
        return p if p.is_absolute() else INPUTS / p


@dataclass(frozen=True)
class Study:
    """A named sweep: its points, the paper's figure and statement, how to plot it.

    ``axis``: the studied quantity and its unit (the metric panel's x axis); ``metric``: the
    summary key drawn against it; ``log``: logarithmic x axis; ``kind``: 'stress' (stress-strain
    curves, one panel per mode) or 'energies' (the energy terms of each mode, Fig. 12); ``curve``:
    the name of the curves' stress (``metrics.curves``)."""

    name: str
    figure: str
    claim: str
    axis: str
    points: tuple[Point, ...]
    metric: str = "peak_stress"
    log: bool = False
    kind: str = "stress"
    numeric: bool = True
    notes: tuple[str, ...] = ()
    curve: str = "stress"   # what the curves panel draws against the strain (its y axis)

    @property
    def modes(self) -> list[str]:
        return [m for m in MODES if any(p.mode == m for p in self.points)]

    def only(self, values) -> "Study":
        """The study restricted to the points whose value is one of ``values``."""
        if not values:
            return self
        known = sorted({p.value for p in self.points})
        bad = [v for v in values if not any(abs(v - k) <= 1e-9 * max(1.0, abs(k)) for k in known)]
        if bad:
            raise ParameterError(f"--values {bad[0]:g} is not a point of study {self.name!r}; its "
                                 f"values: {', '.join(f'{k:g}' for k in known)}")
        keep = tuple(p for p in self.points if any(abs(p.value - v) <= 1e-9 * max(1.0, abs(v)) for v in values))
        return Study(**{**self.__dict__, "points": keep})


def base(mode: str, quick: bool, rate: float | None = None) -> tuple[str, tuple[str, ...]]:
    """(scene file, overrides) of the paper's 2D one-phase specimen of ``mode``: full (the
    paper's counts) or quick; loaded at ``rate`` (default ``RATE`` / ``QUICK_RATE``)."""
    if rate is None:
        rate = QUICK_RATE if quick else RATE[mode]
    sets = (QUICK + (QUICK_TENSION if mode == "tension" else ())) if quick else LAYER
    return SCENES[mode], sets + (f"loading.strain_rate={rate:g}",)


def sweep(key: str, values, label, quick: bool, unit: float = 1.0, extra=lambda v, mode: ()) -> tuple[Point, ...]:
    """Points setting ``key`` to each value on the base specimen of both modes: ``label``
    (value -> legend), ``unit`` (the point's value is value x unit: the study's axis) and
    ``extra`` ((value, mode) -> further overrides)."""
    out = []
    for mode in MODES:
        scene, sets = base(mode, quick)
        for v in values:
            value = float(f"{v * unit:.12g}")   # 15e9 x 1e-9 is 15, not 15.000000000000002
            out.append(Point(mode, value, label(v), scene, sets + (f"{key}={v:g}", *extra(v, mode))))
    return tuple(out)


def density(quick: bool) -> Study:
    values = (0.9, 1.0, 1.25) if quick else (0.75, 0.80, 0.85, 0.90, 0.95, 1.00, 1.25)
    return Study("density", "Fig. 3", "the denser the specimen, the higher the initial stiffness and "
                 "strength and the smaller the ductility; V_I = 90 %: E = 30 GPa, f_c = 43 MPa, "
                 "f_t = 4.5 MPa; 3 617-11 168 grains in compression, 4 537-13 193 in tension",
                 "V_I [%]", sweep("grading.volume_ratio", values, lambda v: f"V_I = {v * 100:g} %",
                                  quick, unit=100))


def contact_modulus(quick: bool) -> Study:
    values = (1.5e9, 5e9, 15e9) if quick else (1.5e9, 15e9, 30e9, 150e9)
    paper = 15e9   # the paper's E_c, at which the scene files' final strains apply

    def longer(v, mode):   # a softer contact peaks at a proportionally larger strain
        from ..io import scenefile

        final = scenefile.load(INPUTS / SCENES[mode]).loading().strain_limit
        return (f"loading.final_strain={final * max(1.0, paper / v):g}",)

    pts = sweep("material.E_c", values, lambda v: f"E_c = {v / 1e9:g} GPa", quick, unit=1e-9, extra=longer)
    return Study("contact-modulus", "Fig. 4", "E grows with E_c, E ≅ 2 E_c (E = 30 GPa at "
                 "E_c = 15 GPa)", "E_c [GPa]", pts, metric="young_modulus", log=True)


def strain_rate(quick: bool) -> Study:
    # the other studies' compression rate is one of the points (their shared run)
    values = (1.0, 5.0) if quick else tuple(sorted({1e-2, 2e-2, 1e-1, 2e-1, RATE["compression"]}))
    pts = []
    for v in values:
        scene, sets = base("compression", quick, rate=v)
        pts.append(Point("compression", v, f"rate {v:g} /s", scene, sets))
    return Study("strain-rate", "Fig. 5A", "below 1e-2 /s the response is the same (quasi-static); "
                 "the paper ran 1e-5 ... 2e-1 /s", "strain rate [1/s]", tuple(pts), log=True,
                 notes=("the paper's 1e-3 /s and slower are left out: each is 10 times the steps of "
                        "the next faster rate",))


def damping(quick: bool) -> Study:
    values = (0.0, 0.08, 0.2) if quick else (0.0, 0.01, 0.05, 0.08, 0.1, 0.2)
    return Study("damping", "Fig. 5B", "alpha < 0.08 gave too much kinetic energy in fracture; the "
                 "tension test could not run without damping; for alpha >= 0.08 the effect on the "
                 "curve is small", "alpha", sweep("model.damping", values, lambda v: f"alpha = {v:g}", quick))


def min_size(quick: bool) -> Study:
    values = (1e-3, 0.5e-3) if quick else (1e-3, 0.5e-3, 0.25e-3)
    pts = sweep("grading.d_min", values, lambda v: f"d_min = {v * 1e3:g} mm", quick, unit=1e3)
    return Study("min-size", "Fig. 6", "the smaller d_min, the higher f_t and the more ductile in "
                 "compression (section 6; section 3 says f_t grew with d_min); f_c unchanged; "
                 "3 992 / 8 791 / 23 488 grains in compression", "d_min [mm]", pts, log=True)


def size_effect(quick: bool) -> Study:
    scales = (0.3, 0.45, 0.6) if quick else (0.5, 1.0, 2.0, 4.0)
    pts = []
    for s in scales:
        scene, sets = base("tension", quick)
        sets = tuple(x for x in sets if not x.startswith("specimen.scale=")) + (f"specimen.scale={s:g}",)
        pts.append(Point("tension", 150 * s, f"h = {150 * s:g} mm", scene, sets))
    return Study("size-effect", "Fig. 8", "f_t increases with decreasing height: the smallest "
                 "(h = 75 mm) about 60 % above the biggest (h = 600 mm; experiment 50 %)",
                 "h [mm]", tuple(pts), log=True)


def dimension(quick: bool) -> Study:
    """2D (one layer, the paper's counts) against 3D, on the same 30 mm specimen and grading."""
    size = (("specimen.scale=0.15", "grading.d_min=0.0015", "grading.d_max=0.004",
             "plates.thickness=0.002") if quick else ())
    pts = []
    for mode in MODES:
        rate = QUICK_RATE if quick else RATE[mode]
        sets = size + (f"loading.strain_rate={rate:g}",)
        if mode == "tension":
            sets += ("loading.mode=tension", "loading.final_strain=0.002", "model.damping=0.1") + \
                (QUICK_TENSION if quick else ())
        pts.append(Point(mode, 2, "2D (one layer)", "cube_3d_30mm.toml",
                         sets + ("specimen.dimension=2",) + LAYER))
        pts.append(Point(mode, 3, "3D", "cube_3d_30mm.toml", sets))
    return Study("dimension", "Fig. 9", "3D is more ductile than 2D, with smaller stress "
                 "fluctuations (higher coordination number)", "dimension", tuple(pts), numeric=False,
                 notes=("a 30 mm prism (d_max 10 mm) in both: the paper's 0.1 m cube of 291 577 "
                        "spheres ran 30 days",))


def phases(quick: bool) -> Study:
    pts = []
    for mode in MODES:
        scene, sets = base(mode, quick)
        sets += ("grading.d_min=0.0005",)
        pts.append(Point(mode, 1, "one phase", scene, sets))
        pts.append(Point(mode, 3, "three phases (ITZ)", f"{mode}_2d_three_phase.toml", sets))
    return Study("phases", "Figs. 10, 11", "three phases (aggregate, cement matrix, ITZ) raise "
                 "the fracture energy after the peak: lower strength, more ductile", "phases",
                 tuple(pts), numeric=False)


def energies(quick: bool) -> Study:
    pts = []
    for mode in MODES:
        scene, sets = base(mode, quick)
        pts.append(Point(mode, 0, mode, scene, sets + (() if quick else ("grading.d_min=0.0005",))))
    return Study("energies", "Fig. 12", "compression at the peak: elastic 60 %, plastic 3 %, "
                 "damping 15 % of the total energy (0.20 %: plastic 15 %, damping 70 %); tension at "
                 "the peak: elastic 40 %, plastic negligible; the total energy in compression about "
                 "50 times that in tension", "", tuple(pts), kind="energies", numeric=False)


def platen_friction(quick: bool) -> Study:
    """Frictional platens (plates.model wall) against smooth ones, in 2D compression: the end
    faces held by friction cannot spread.  The runs may go on to twice the scene's final strain:
    friction delays the peak (and the stop rule's end after it)."""
    values = (0.0, 0.2, 0.5) if quick else (0.0, 0.1, 0.2, 0.3, 0.5)
    scene, sets = base("compression", quick)
    sets += ("plates.model=wall", "loading.final_strain=0.008")
    pts = tuple(Point("compression", v, f"mu_p = {v:g}", scene, sets + (f"plates.friction={v:g}",))
                for v in values)
    return Study("platen-friction", "", "platen friction has a big impact on the results; the paper "
                 "left it out (smooth boundaries: its plate grains are free horizontally)", "mu_p",
                 pts, notes=("f_c is the peak, the strain at the peak the table's 'at'; the crack "
                             "pattern: lmpdem plot OUT/points/POINT.h5 -o DIR (the broken bonds "
                             "at the peak and at the end)",
                             "mu_p = 0 is the frictionless platen, not the paper's plate grains "
                             "(lmpdem study density --values 90)"))


#: the unconfined strengths [Pa] the confinement study's sigma_3 are fractions of: the study's
#: 2D specimens between frictionless platens (quick: 12.2 MPa, tests/apparatus/test_confined.py's
#: uniaxial run; full: 13.06 MPa at the paper's counts, docs/validation.md, compression_2dL_wall)
CONFINED_FC = {True: 12e6, False: 13e6}


def confinement(quick: bool) -> Study:
    """Confined compression (plates.model confined) over sigma_3 = 0 ... 0.5 f_c: the failure
    envelope (peak sigma_1 against sigma_3, Mohr-Coulomb c and phi) and the post-peak drop of
    the deviator, which shrinks from brittle to ductile.  The runs go on to 2 % strain: a
    confined specimen peaks late, or hardens to the end."""
    fractions = (0.0, 0.1, 0.25, 0.5) if quick else (0.0, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5)
    scene, sets = base("compression", quick)
    sets += ("plates.model=confined", "loading.final_strain=0.02")
    pts = []
    for f in fractions:
        sigma = float(f"{f * CONFINED_FC[quick]:.6g}")
        pts.append(Point("compression", sigma / 1e6, f"sigma_3 = {f:g} f_c ({sigma / 1e6:g} MPa)", scene,
                         sets + (f"plates.confinement={sigma:g}",)))
    return Study("confinement", "", "concrete's friction angle is about 30-40 deg (issue 27: the "
                 "envelope's expected range); confinement turns the brittle failure ductile",
                 "sigma_3 [MPa]", tuple(pts), metric="sigma_1_at_peak", curve="deviator sigma_1 - sigma_3",
                 notes=("curves: the deviator sigma_1 - sigma_3 against the axial strain of the drive "
                        "(from the confined state); the envelope figure NAME_envelope.png",
                        f"f_c = {CONFINED_FC[quick] / 1e6:g} MPa: the unconfined strength between the "
                        "same frictionless platens"))


STUDIES = {"density": density, "contact-modulus": contact_modulus, "strain-rate": strain_rate,
           "damping": damping, "min-size": min_size, "size-effect": size_effect,
           "dimension": dimension, "phases": phases, "energies": energies,
           "platen-friction": platen_friction, "confinement": confinement}


def study(name: str, quick: bool = False) -> Study:
    """The named study (full or quick); a ParameterError names the known ones."""
    if name not in STUDIES:
        raise ParameterError(f"unknown study {name!r}; known studies: {', '.join(STUDIES)}")
    return STUDIES[name](quick)


def parse_vary(text: str) -> tuple[str, list]:
    """``section.key=v1,v2,...`` -> (key, values); values in TOML syntax (bare words are strings)."""
    from ..io.overrides import parse_override

    key, _, raw = (x.strip() for x in text.partition("="))
    parts = key.split(".")
    if len(parts) != 2 or not all(parts) or not raw.strip(", "):
        raise ParameterError(f"--vary expects section.key=v1,v2,... (e.g. "
                             f"grading.volume_ratio=0.8,0.9), got {text!r}")
    return key, [parse_override(f"{key}={v}")[1] for v in raw.split(",") if v.strip()]


def custom(scene: str, vary: str, sets=()) -> Study:
    """A user's sweep: ``scene`` (a scene file) with ``--vary section.key=v1,v2,...``; every
    value is checked against the key's declaration before anything runs."""
    from ..io import scenefile

    key, values = parse_vary(vary)
    pts = []
    for v in values:
        text = f"{key}={toml_value(v)}"
        spec = scenefile.load(scene, [*sets, text])   # unknown keys and bad values fail here
        mode = spec.loading().mode if spec.is_specimen else ""
        numeric = isinstance(v, (int, float)) and not isinstance(v, bool)
        pts.append(Point(mode, float(v) if numeric else float(len(pts)), f"{key} = {v}",
                         str(Path(scene).resolve()), (*sets, text)))
    if not pts[0].mode:
        raise ParameterError(f"{scene}: a study needs a concrete specimen, not a test scene")
    return Study(f"vary-{key}", "", "", key, tuple(pts), numeric=all(
        isinstance(v, (int, float)) and not isinstance(v, bool) for v in values))


def toml_value(v) -> str:
    """``v`` as a TOML value (an override's right-hand side)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return f'"{v}"'
    return repr(v)
