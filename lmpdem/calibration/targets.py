"""What a calibration can aim at and what it may change, each declared once.

A target is a property of the concrete that one standard test measures (its summary key); a
free parameter is a micro-parameter of the contact law (a scene key).  The model's structure
is declared with them, as exponents of a power law about the current point, because it is
exact for a quasi-static bonded assembly: every force scales with E_c at a fixed strain, every
breaking force with T and C together, so E goes as E_c, a strength as the common factor of T
and C (independent of E_c), and a fracture energy (force x displacement) as that factor
squared over E_c.  The search (``search``) takes these as known columns of its Jacobian and
measures only the rest.  SI units.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import ParameterError


@dataclass(frozen=True)
class Target:
    """A measured property: ``test`` (the run that measures it), ``key`` (its summary key),
    ``modulus``/``strength``: its exponent in E_c and in the common factor of T and C."""

    name: str
    test: str
    key: str
    unit: str
    doc: str
    modulus: float
    strength: float

    def shown(self, value: float) -> str:
        scale = {"Pa": 1e6, "GPa": 1e9}.get(self.unit, 1.0)
        unit = {"Pa": "MPa"}.get(self.unit, self.unit)
        if self.name == "E":
            scale, unit = 1e9, "GPa"
        return f"{value / scale:.4g} {unit}".strip()


TARGETS = {t.name: t for t in (
    Target("E", "compression", "young_modulus", "Pa", "Young's modulus (compression, elastic window)", 1, 0),
    Target("nu", "compression", "poisson_ratio", "", "Poisson's ratio (compression)", 0, 0),
    Target("f_c", "compression", "peak_stress", "Pa", "compressive strength (peak stress)", 0, 1),
    Target("f_t", "tension", "peak_stress", "Pa", "tensile strength (peak stress)", 0, 1),
    Target("f_sp", "splitting", "splitting_strength", "Pa", "splitting strength 2F/(pi D t)", 0, 1),
    Target("G_F", "bending", "fracture_energy", "J/m^2", "fracture energy (RILEM work of fracture)", -1, 2),
)}


@dataclass(frozen=True)
class Free:
    """A micro-parameter the calibration may change: its scene key and its role in the
    structure ('modulus': E_c; 'strength': T or C; '': none known)."""

    name: str
    key: str
    role: str = ""


FREE = {f.name: f for f in (
    Free("E_c", "material.E_c", "modulus"),
    Free("T", "material.tensile", "strength"),
    Free("C", "material.cohesion", "strength"),
    Free("nu_c", "material.nu_c"),
    Free("mu", "material.friction_deg"),
    Free("lambda", "specimen.bond_range"),
)}
#: what is free unless told: the contact modulus and the two bond strengths
DEFAULT_FREE = ("E_c", "T", "C")


def parse_targets(texts) -> dict[str, float]:
    """``["E=30e9", "f_c=43e6"]`` -> {"E": 30e9, "f_c": 43e6} (SI units)."""
    out = {}
    for text in texts or ():
        name, _, raw = (x.strip() for x in text.partition("="))
        if name not in TARGETS:
            raise ParameterError(f"--target {text!r}: unknown target {name!r}; known: "
                                 + ", ".join(f"{t.name} ({t.doc})" for t in TARGETS.values()))
        try:
            value = float(raw)
        except ValueError:
            raise ParameterError(f"--target {text!r}: expects NAME=VALUE in SI units (e.g. E=30e9)") from None
        if not (math.isfinite(value) and value > 0):
            raise ParameterError(f"--target {name} = {raw} is outside the allowed range (0, inf)")
        if name in out:
            raise ParameterError(f"--target {name} is given twice")
        out[name] = value
    if not out:
        raise ParameterError("calibrate needs at least one --target NAME=VALUE (known: "
                             + ", ".join(TARGETS) + ")")
    return out


def parse_free(text: str | None, targets) -> tuple[str, ...]:
    """``"E_c,T,C"`` -> ("E_c", "T", "C"); default: the contact modulus if E is a target, T and C
    if a strength is, in that order.  Refuses more free parameters than targets: the search
    could not tell them apart."""
    if text:
        names = tuple(n.strip() for n in text.split(",") if n.strip())
        bad = [n for n in names if n not in FREE]
        if bad:
            raise ParameterError(f"--free {bad[0]!r} is not a free parameter; known: "
                                 + ", ".join(f"{f.name} ({f.key})" for f in FREE.values()))
        if len(set(names)) != len(names):
            raise ParameterError(f"--free {text!r} names a parameter twice")
    else:
        strength = any(TARGETS[t].strength for t in targets)
        names = tuple(n for n in DEFAULT_FREE if (n == "E_c" and "E" in targets)
                      or (n != "E_c" and strength))
        names = names[: len(targets)] if len(names) > len(targets) else names
    if not names:
        raise ParameterError("--free: no parameter to change (give --free, e.g. --free E_c,T,C)")
    if len(names) > len(targets):
        raise ParameterError(f"--free {','.join(names)}: {len(names)} free parameters for "
                             f"{len(targets)} targets cannot be told apart; free at most {len(targets)}")
    return names
