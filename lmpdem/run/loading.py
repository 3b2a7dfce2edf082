"""The loading of a uniaxial test (``[loading]``) and how plate motion becomes strain and stress.

Strain = (axial displacement of the top plate - of the bottom plate) / L0, L0 = height - 2 x
plate thickness (plates of grains: the concrete between the plates) or the height (platens);
positive in tension.  Stress = mean axial reaction of the two plates / A, A = the narrowest
cross-section (prism: width x depth; dog-bone: 0.6 D x depth; disc: pi D t / 2, so that the
stress is Hondros' splitting stress 2F/(pi D t) at the centre; beam: 2 t (H - a)^2 / (3 S), the
nominal flexural stress of the net section), positive in tension.  In 2D the
depth is ``depth_2d`` (see docs/conventions.md).  The plates themselves are the apparatus'
(``lmpdem.apparatus``); the program that drives them is the protocol's (``run.protocol``).
SI units.
"""
from __future__ import annotations

from dataclasses import dataclass

from ..apparatus import MODES
from ..errors import ParameterError
from ..params import check, param
from ..specimen.geometry import Outline


@dataclass(frozen=True)
class UniaxialLoading:
    """How the top plate is driven (SI units)."""

    mode: str = param("compression", "uniaxial compression or tension (pair/cluster scenes: the "
                      "direction the driven particles move)", choices=MODES)
    strain_rate: float = param(1e-3, "strain rate of the gauge length (paper: 1e-3)", "1/s", lo=0,
                               hi=10, lo_open=True)
    final_strain: float | None = param(None, "stop at this strain magnitude; default 0.4 % "
                                       "(compression), 0.06 % (tension)", lo=0, hi=0.5, lo_open=True)
    stop_fraction: float = param(0.0, "stop when |stress| falls below this fraction of the peak "
                                 "after the peak (0: never)", lo=0, hi=1, hi_open=True)
    adaptive_rate: float | None = param(None, "adaptive loading (plates.model grains): the strain "
                                        "rate while the specimen stays quasi-static; the plate "
                                        "slows down to loading.strain_rate when the kinetic energy "
                                        "of the specimen passes adaptive_target x its elastic "
                                        "energy (None: constant rate)", "1/s", lo=0, hi=10,
                                        lo_open=True)
    adaptive_target: float = param(1e-3, "adaptive loading: the kinetic/elastic energy ratio of "
                                   "the specimen above which the plate slows down", lo=0, hi=1,
                                   lo_open=True)
    cycle_strains: tuple[float, ...] = param((), "cyclic loading: the strain magnitudes the top plate "
                                             "loads to, in order, unloading after each (empty: "
                                             "monotonic loading)", lo=0, hi=0.5, lo_open=True)
    cycle_stresses: tuple[float, ...] = param((), "cyclic loading to stress targets: the stress "
                                              "magnitudes each loading ends at (one that is not "
                                              "reached ends at the final strain); instead of "
                                              "cycle_strains", "Pa", lo=0, lo_open=True)
    cycle_repeats: int = param(1, "cyclic loading: loops to each target (1: each once)", lo=1, hi=1000)
    unload_strain: float | None = param(None, "cyclic loading: the strain magnitude each unloading "
                                        "ends at (None: at unload_stress)", lo=0, hi=0.5)
    unload_stress: float = param(0.0, "cyclic loading: the stress magnitude each unloading ends at "
                                 "when unload_strain is None (0: zero stress, where the plastic "
                                 "strain is read)", "Pa", lo=0)

    def __post_init__(self):
        check(self, "loading")
        if self.adaptive_rate is not None and self.adaptive_rate < self.strain_rate:
            raise ParameterError(f"loading.adaptive_rate = {self.adaptive_rate:g} /s must be at least "
                                 f"loading.strain_rate = {self.strain_rate:g} /s (the slowest rate)")
        _check_cycles(self)

    @property
    def cyclic(self) -> bool:
        return bool(self.cycle_strains or self.cycle_stresses)

    @property
    def sign(self) -> int:
        return 1 if self.mode == "tension" else -1

    @property
    def strain_limit(self) -> float:
        """The final strain (cyclic loading to strain targets: the largest target by default)."""
        if self.final_strain is not None:
            return self.final_strain
        if self.cycle_strains:
            return max(self.cycle_strains)
        return 4e-3 if self.mode == "compression" else 6e-4


def _check_cycles(lo: UniaxialLoading) -> None:
    """The cyclic keys agree with each other and with the monotonic ones (one line naming the key)."""
    if not lo.cyclic:
        given = [k for k in ("unload_strain", "unload_stress", "cycle_repeats")
                 if getattr(lo, k) != getattr(UniaxialLoading, k)]
        if given:
            raise ParameterError(f"loading.{given[0]} is a key of cyclic loading: give "
                                 "loading.cycle_strains or loading.cycle_stresses")
        return
    if lo.cycle_strains and lo.cycle_stresses:
        raise ParameterError("loading.cycle_strains and loading.cycle_stresses: give one of them")
    if lo.stop_fraction > 0:
        raise ParameterError(f"loading.stop_fraction = {lo.stop_fraction:g} would end a cyclic run at its "
                             "first unloading: set it to 0")
    if lo.adaptive_rate is not None:
        raise ParameterError("loading.adaptive_rate: cyclic loading runs at loading.strain_rate (remove one)")
    if lo.cycle_strains and max(lo.cycle_strains) > lo.strain_limit:
        raise ParameterError(f"loading.cycle_strains: target {max(lo.cycle_strains):g} above "
                             f"loading.final_strain = {lo.strain_limit:g}")
    if lo.unload_strain is not None and lo.unload_stress > 0:
        raise ParameterError("loading.unload_strain and loading.unload_stress: give one of them")
    if lo.unload_strain is not None:
        top = min(lo.cycle_strains) if lo.cycle_strains else lo.strain_limit
        if lo.unload_strain >= top:
            raise ParameterError(f"loading.unload_strain = {lo.unload_strain:g} must be below every loading "
                                 f"target (the smallest: {top:g}): an unloading target above its loading target")
    elif lo.cycle_stresses and lo.unload_stress >= min(lo.cycle_stresses):
        raise ParameterError(f"loading.unload_stress = {lo.unload_stress:g} Pa must be below every loading "
                             f"target (the smallest: {min(lo.cycle_stresses):g} Pa): an unloading target "
                             "above its loading target")


@dataclass(frozen=True)
class Gauge:
    """How plate motion and reaction become strain and stress."""

    length: float   # L0 [m]
    area: float     # A [m^2]
    axis: int       # loading axis index

    @classmethod
    def of(cls, outline: Outline, layer: float, depth_2d: float | None = None,
           stress_area: str = "neck", strain_length: str = "between_plates") -> "Gauge":
        """``layer``: thickness of each plate's grain layer [m] (0: walls at the faces);
        ``stress_area``: the stress over the narrowest section ("neck") or over the end width
        ("end"; the same for a prism); ``strain_length``: the strain over the concrete between
        the plate layers ("between_plates", H - 2 layer) or over the whole height ("height")."""
        length = outline.height - (2 * layer if strain_length == "between_plates" else 0.0)
        return cls(length, cls.section(outline, depth_2d, stress_area), outline.axis)

    @staticmethod
    def section(outline: Outline, depth_2d: float | None, stress_area: str) -> float:
        """The area [m^2] a force is divided by (``of``)."""
        depth = outline.depth if outline.dimension == 3 else depth_2d
        if depth is None:
            raise ValueError("a 2D gauge needs depth_2d")
        return outline.kind.section(outline, depth, stress_area)


def plate_velocity(loading: UniaxialLoading, gauge: Gauge, rate: float | None = None) -> float:
    """Top plate velocity [m/s] along the loading axis at ``rate`` (default the strain rate)
    (positive: away from the bottom plate)."""
    return loading.sign * (loading.strain_rate if rate is None else rate) * gauge.length
