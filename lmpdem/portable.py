"""Elementwise math with the same bits on every x86-64 CPU.

NumPy picks its kernels for power, exp and log (and so geomspace) by the CPU's SIMD level
(AVX-512 or AVX2), and they differ in the last bit; a radius or a mass one ulp off changes a run after its first
breaks, so the same scene gave other results on another machine.  These go through the C
library one element at a time, as NumPy's own kernels do on a CPU without AVX-512 (the same
bits as there), fast enough for per-particle inputs.
"""
from __future__ import annotations

import math

import numpy as np


def _each(f, x) -> np.ndarray:
    """f applied to every element of x (same shape)."""
    x = np.asarray(x, dtype=float)
    return np.array([f(v) for v in x.ravel().tolist()], dtype=float).reshape(x.shape)


def cube(x) -> np.ndarray:
    """x^3 (the C library's pow: what NumPy gives without AVX-512)."""
    return power(x, 3.0)


def power(x, y) -> np.ndarray:
    """x^y elementwise, x and y broadcast against each other (either may be a scalar)."""
    x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
    return np.array([math.pow(a, b) for a, b in zip(x.ravel().tolist(), y.ravel().tolist())],
                    dtype=float).reshape(x.shape)


def exp(x) -> np.ndarray:
    return _each(math.exp, x)


def log(x) -> np.ndarray:
    return _each(math.log, x)


def geomspace(start: float, stop: float, num: int) -> np.ndarray:
    """``num`` points from ``start`` to ``stop`` (both > 0) spaced evenly in log space, as
    np.geomspace computes them (10 to the power of a linspace of log10s, ends set exactly)."""
    out = power(10.0, np.linspace(math.log10(start), math.log10(stop), num))
    out[0], out[-1] = start, stop
    return out
