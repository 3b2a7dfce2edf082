"""Error types and parameter checks shared by every module.

Every check names the parameter and the allowed range, so a bad scene fails before anything runs.
"""
from __future__ import annotations

import math


class LmpdemError(Exception):
    """Base class of lmpdem's own errors."""


class ParameterError(LmpdemError, ValueError):
    """A parameter is outside its allowed range (the message names both)."""


class DiskFull(LmpdemError):
    """The disk of a results file has no room for the next output: the run ends, its file
    readable up to its last output (resumable from its last checkpoint once space is freed)."""


class StabilityError(LmpdemError):
    """A time step above the stability limit of the scene."""


class Interrupted(BaseException):
    """SIGTERM (or another handled signal) arrived during a run; like KeyboardInterrupt it is no
    ``Exception``, so nothing on the way mistakes it for an error of the run."""


class LmpdemWarning(UserWarning):
    """Something a user should know before trusting a run (the CLI prints it as one line;
    ``lmpdem run --strict`` refuses to run)."""


def _finite(name: str, value) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(v):
        raise ParameterError(f"{name} must be finite, got {value!r}")
    return v


def check_range(name: str, value, lo: float | None = None, hi: float | None = None,
                lo_open: bool = False, hi_open: bool = False, unit: str = "") -> float:
    """Return ``float(value)`` if it lies in the interval, else raise ParameterError.

    ``lo_open``/``hi_open`` exclude the bound; None means unbounded on that side."""
    v = _finite(name, value)
    bad = (lo is not None and (v < lo or (lo_open and v == lo))) or \
          (hi is not None and (v > hi or (hi_open and v == hi)))
    if bad:
        left = "(-inf" if lo is None else ("(" if lo_open else "[") + f"{lo:g}"
        right = "inf)" if hi is None else f"{hi:g}" + (")" if hi_open else "]")
        u = f" {unit}" if unit else ""
        raise ParameterError(f"{name} = {value!r}{u} is outside the allowed range {left}, {right}{u}")
    return v


def check_positive(name: str, value, unit: str = "") -> float:
    return check_range(name, value, lo=0.0, lo_open=True, unit=unit)


def check_int(name: str, value, lo: int | None = None, hi: int | None = None) -> int:
    if isinstance(value, bool) or not isinstance(value, (int,)) and not (
            isinstance(value, float) and value.is_integer()):
        raise ParameterError(f"{name} must be an integer, got {value!r}")
    check_range(name, value, lo, hi)
    return int(value)


def check_choice(name: str, value, choices) -> str:
    if value not in choices:
        raise ParameterError(f"{name} = {value!r} is not one of {sorted(choices)}")
    return value
