"""Elementwise math with the same bits on every x86-64 CPU.

NumPy picks its kernels for power, exp and log by the CPU's SIMD level (AVX-512 or AVX2), and
they differ in the last bit; a radius or a mass one ulp off changes a run after its first
breaks, so the same scene gave other results on another machine.  These go through the C
library one element at a time, as NumPy's own kernels do on a CPU without AVX-512 (the same
bits as there), fast enough for per-particle inputs.
"""
from __future__ import annotations

import math

import numpy as np


def cube(x) -> np.ndarray:
    """x^3 (the C library's pow: what NumPy gives without AVX-512)."""
    return power(x, 3.0)


def power(x, y: float) -> np.ndarray:
    """x^y elementwise (y a scalar)."""
    x = np.asarray(x, dtype=float)
    return np.array([math.pow(v, y) for v in x.ravel().tolist()], dtype=float).reshape(x.shape)


def exp(x) -> np.ndarray:
    x = np.asarray(x, dtype=float)
    return np.array([math.exp(v) for v in x.ravel().tolist()], dtype=float).reshape(x.shape)


def log(x) -> np.ndarray:
    x = np.asarray(x, dtype=float)
    return np.array([math.log(v) for v in x.ravel().tolist()], dtype=float).reshape(x.shape)
