"""Grading curves and the paper's filling recipe: which sphere diameters a specimen gets.

A grading curve is piecewise linear through (d_min, 0), (d50, 50 %), (d_max, 100 %) of the
cumulative sphere volume (basis "volume", the paper's) or count (basis "number", YADE makeCloud's
default), on a linear or logarithmic diameter axis.  Diameters are drawn *stratified* in the
expected count: the k-th largest particle takes the diameter at expected count k + u_k, u_k
uniform in (0, 1), so the sampled cumulative curve follows the target to within about one
particle at every size, and the same seed gives the same diameters.

The recipe (section 3): first ``aggregate_fraction`` (75 %) of the specimen measure is filled with
diameters d >= d_aggregate (the curve between d50 and d_max), then finer diameters (the curve
between d_min and d50) until the total sphere measure ratio V_I is reached.  The measure is
volume in 3D and disc area in 2D.  SI units (m).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .. import portable
from ..errors import ParameterError, check_range
from ..params import check, param

BASES = ("volume", "number")
CLASS_ANCHOR = 1e-3  # size classes are CLASS_ANCHOR * ratio^k
AXES = ("linear", "log")
#: most particles a specimen can hold: LAMMPS' atom IDs are 32-bit (its default "smallbig" build);
#: a curve that asks for more (a tiny grading.d_min) is refused before any array is made
MAX_PARTICLES = 2**31 - 1


def measure_coeff(dimension: int) -> tuple[float, int]:
    """(c, p) with the measure of one particle = c d^p: pi/6 d^3 (3D), pi/4 d^2 (2D)."""
    return (math.pi / 6, 3) if dimension == 3 else (math.pi / 4, 2)


def _pint(q: float, a: float, b: float) -> float:
    """Integral of s^q over [a, b]."""
    if abs(q + 1) < 1e-12:
        return math.log(b / a)
    return (b ** (q + 1) - a ** (q + 1)) / (q + 1)


def _pint_inv(q: float, b: float, value: np.ndarray) -> np.ndarray:
    """d such that the integral of s^q over [d, b] equals value (decreasing in d)."""
    if abs(q + 1) < 1e-12:
        return b * portable.exp(-value)
    return portable.power(b ** (q + 1) - (q + 1) * value, 1.0 / (q + 1))


@dataclass(frozen=True)
class GradingCurve:
    """The three points of the curve [m]; basis and diameter axis of linearity."""

    d_min: float = param(1e-3, "smallest diameter (0 % point of the curve)", "m", lo=0, lo_open=True)
    d50: float = param(2e-3, "50 % point of the curve", "m", lo=0, lo_open=True)
    d_max: float = param(12e-3, "largest diameter (100 % point)", "m", lo=0, lo_open=True)
    basis: str = param("volume", "the curve is cumulative volume (the paper) or number (YADE "
                       "makeCloud's default)", choices=BASES)
    axis: str = param("linear", "diameter axis on which the curve is piecewise linear", choices=AXES)

    def __post_init__(self):
        check(self, "grading")
        if not self.d_min < self.d50:
            raise ParameterError(f"grading.d_min = {self.d_min} m must be smaller than grading.d50 = {self.d50} m")
        if not self.d50 < self.d_max:
            raise ParameterError(f"grading.d50 = {self.d50} m must be smaller than grading.d_max = {self.d_max} m")

    # -- the curve itself ----------------------------------------------------------------------
    def cdf(self, d) -> np.ndarray:
        """Cumulative fraction (of volume or number, per basis) of diameters below d."""
        d = np.clip(np.asarray(d, dtype=float), self.d_min, self.d_max)
        if self.axis == "linear":
            lo = 0.5 * (d - self.d_min) / (self.d50 - self.d_min)
            hi = 0.5 + 0.5 * (d - self.d50) / (self.d_max - self.d50)
        else:
            lo = 0.5 * portable.log(d / self.d_min) / math.log(self.d50 / self.d_min)
            hi = 0.5 + 0.5 * portable.log(d / self.d50) / math.log(self.d_max / self.d50)
        return np.where(d <= self.d50, lo, hi)

    def _exponent(self, dimension: int) -> float:
        """Count density n(d) ~ d^q inside one linear section of the curve."""
        _, p = measure_coeff(dimension)
        q = 0.0 if self.basis == "number" else -float(p)
        return q - 1.0 if self.axis == "log" else q

    # -- sampling ---------------------------------------------------------------------------------
    def expected_count(self, measure: float, lo: float, hi: float, dimension: int) -> float:
        """Expected number of particles filling ``measure`` [m^3 or m^2] with diameters from the
        section [lo, hi] of the curve (lo, hi within one linear section)."""
        c, p = measure_coeff(dimension)
        q = self._exponent(dimension)
        return measure / (c * _pint(q + p, lo, hi)) * _pint(q, lo, hi)

    def sample_section(self, measure: float, lo: float, hi: float, dimension: int,
                       rng: np.random.Generator) -> np.ndarray:
        """Diameters, largest first, whose measures add up to ``measure`` within one particle,
        following the curve on [lo, hi] (one linear section), stratified in expected count."""
        if measure <= 0:
            return np.zeros(0)
        c, p = measure_coeff(dimension)
        q = self._exponent(dimension)
        norm = measure / (c * _pint(q + p, lo, hi))  # count density = norm * d^q
        n_exp = norm * _pint(q, lo, hi)
        if not n_exp <= MAX_PARTICLES:
            raise ParameterError(
                f"the grading curve gives {n_exp:.3g} particles of {lo:.3g}-{hi:.3g} m in this "
                f"specimen, more than LAMMPS can hold ({MAX_PARTICLES:.3g}): raise grading.d_min "
                "(and d50, d_max) or make the specimen smaller (specimen.width, height, depth)")
        k = np.arange(int(math.ceil(n_exp)))
        pos = np.minimum(k + rng.random(len(k)), n_exp)
        d = np.clip(_pint_inv(q, hi, pos / norm), lo, hi)
        # the last stratum is partial: keep the total measure closest to the target
        total = np.cumsum(c * portable.power(d, p))
        keep = int(np.argmin(np.abs(total - measure))) + 1
        return d[:keep]

    def sample(self, measure: float, dimension: int, rng: np.random.Generator) -> np.ndarray:
        """Diameters following the whole curve (50 % of the basis below d50), for ``measure``."""
        if self.basis == "volume":
            m_lo = m_hi = 0.5 * measure
        else:  # half the count in each section: split the measure by the mean particle measure
            c, p = measure_coeff(dimension)
            q = self._exponent(dimension)
            mean_lo = c * _pint(q + p, self.d_min, self.d50) / _pint(q, self.d_min, self.d50)
            mean_hi = c * _pint(q + p, self.d50, self.d_max) / _pint(q, self.d50, self.d_max)
            m_lo = measure * mean_lo / (mean_lo + mean_hi)
            m_hi = measure - m_lo
        return np.concatenate([self.sample_section(m_hi, self.d50, self.d_max, dimension, rng),
                               self.sample_section(m_lo, self.d_min, self.d50, dimension, rng)])


@dataclass(frozen=True)
class Recipe:
    """The paper's filling recipe: aggregate first, then fines up to the volume ratio V_I."""

    volume_ratio: float = param(0.90, "V_I = V_s/V (2D: disc area ratio); > 1 means overlaps",
                                lo=0, hi=1.5, lo_open=True)
    aggregate_fraction: float = param(0.75, "specimen fraction filled first with d >= d_aggregate",
                                      lo=0, hi=1.5)
    d_aggregate: float | None = param(None, "aggregate/fines boundary; default d50", "m", lo=0,
                                      lo_open=True)

    def __post_init__(self):
        check(self, "grading")

    def split(self, curve: GradingCurve) -> tuple[float, float]:
        """(aggregate, fines) fractions of the specimen measure."""
        agg = min(self.aggregate_fraction, self.volume_ratio)
        return agg, self.volume_ratio - agg

    def boundary(self, curve: GradingCurve) -> float:
        d = curve.d50 if self.d_aggregate is None else self.d_aggregate
        if not curve.d_min < d < curve.d_max:
            raise ParameterError(f"grading.d_aggregate = {d} m must lie in (d_min, d_max)")
        return d

    def diameters(self, curve: GradingCurve, measure: float, dimension: int,
                  rng: np.random.Generator) -> np.ndarray:
        """Diameters (largest first) for a specimen of ``measure`` [m^3, 2D: m^2]."""
        agg, fines = self.split(curve)
        da = self.boundary(curve)
        return np.concatenate([
            _sample_range(curve, agg * measure, da, curve.d_max, dimension, rng),
            _sample_range(curve, fines * measure, curve.d_min, da, dimension, rng)])

    def expected_count(self, curve: GradingCurve, measure: float, dimension: int) -> float:
        agg, fines = self.split(curve)
        da = self.boundary(curve)
        return sum(_count_range(curve, m * measure, lo, hi, dimension)
                   for m, lo, hi in ((agg, da, curve.d_max), (fines, curve.d_min, da)))


def _pieces(curve: GradingCurve, lo: float, hi: float, dimension: int):
    """Split [lo, hi] at d50 into linear pieces with their share of the range's measure."""
    cuts = [lo] + [x for x in (curve.d50,) if lo < x < hi] + [hi]
    pieces = list(zip(cuts[:-1], cuts[1:]))
    if curve.basis == "volume":
        w = [float(curve.cdf(b) - curve.cdf(a)) for a, b in pieces]
    else:  # number basis: weight by count share times mean measure
        w = []
        for a, b in pieces:
            frac = float(curve.cdf(b) - curve.cdf(a))
            w.append(frac / curve.expected_count(1.0, a, b, dimension) if frac > 0 else 0.0)
    tot = sum(w)
    return [(a, b, x / tot) for (a, b), x in zip(pieces, w)]


def _sample_range(curve, measure, lo, hi, dimension, rng):
    if measure <= 0:
        return np.zeros(0)
    return np.concatenate([curve.sample_section(measure * w, a, b, dimension, rng)
                           for a, b, w in _pieces(curve, lo, hi, dimension)])


def _count_range(curve, measure, lo, hi, dimension):
    if measure <= 0:
        return 0.0
    return sum(curve.expected_count(measure * w, a, b, dimension)
               for a, b, w in _pieces(curve, lo, hi, dimension))


def cumulative_volume(diameters, sizes, dimension: int) -> np.ndarray:
    """Cumulative measure fraction of the sample below each of ``sizes``."""
    c, p = measure_coeff(dimension)
    d = np.sort(np.asarray(diameters, float))
    m = np.cumsum(c * portable.power(d, p))
    idx = np.searchsorted(d, sizes, side="right")
    return np.where(idx > 0, m[np.maximum(idx - 1, 0)], 0.0) / m[-1]


def snap_to_classes(diameters, ratio: float) -> np.ndarray:
    """Round diameters to size classes spaced geometrically by ``ratio`` (e.g. 1.02): needed by the
    granular contact law (one atom type per distinct radius).  ratio = 1: unchanged."""
    d = np.asarray(diameters, dtype=float)
    if ratio == 1.0:
        return d.copy()
    check_range("size_class_ratio", ratio, 1.0, 2.0, lo_open=True)
    step = math.log(ratio)
    return CLASS_ANCHOR * portable.exp(np.round(portable.log(d / CLASS_ANCHOR) / step) * step)
