"""Typed, documented sections of a scene file (TOML), validated before anything runs.

A section is a dataclass whose fields carry ``meta(unit, doc, lo, hi, choices)``.  ``parse``
refuses unknown keys, wrong types and values out of range, naming ``section.key``.
"""
from __future__ import annotations

import dataclasses
import tomllib
import typing
from typing import Any

from .errors import ParameterError, check_range


def meta(doc: str, unit: str = "", lo=None, hi=None, lo_open=False, hi_open=False, choices=None):
    return {"doc": doc, "unit": unit, "lo": lo, "hi": hi, "lo_open": lo_open, "hi_open": hi_open,
            "choices": choices}


def field(default, doc: str, **kw):
    m = meta(doc, **kw)
    if isinstance(default, (list, dict)):
        return dataclasses.field(default_factory=lambda: type(default)(default), metadata=m)
    return dataclasses.field(default=default, metadata=m)


def _type_ok(value, tp) -> bool:
    origin = typing.get_origin(tp)
    if origin is typing.Union or str(origin) == "<class 'types.UnionType'>":
        return any(_type_ok(value, t) for t in typing.get_args(tp))
    if tp is type(None):
        return value is None
    if tp is float:
        return isinstance(value, (int, float)) and not isinstance(value, bool)
    if tp is int:
        return isinstance(value, int) and not isinstance(value, bool)
    if tp is bool:
        return isinstance(value, bool)
    if tp is str:
        return isinstance(value, str)
    if origin is list:
        (inner,) = typing.get_args(tp)
        return isinstance(value, list) and all(_type_ok(v, inner) for v in value)
    return isinstance(value, tp)


def _type_name(tp) -> str:
    return getattr(tp, "__name__", str(tp)).replace("typing.", "")


def parse(cls, section: str, table: dict):
    """Instantiate section dataclass ``cls`` from a TOML table, validating every key."""
    if not isinstance(table, dict):
        raise ParameterError(f"[{section}] must be a table, got {type(table).__name__}")
    hints = typing.get_type_hints(cls)
    known = {f.name: f for f in dataclasses.fields(cls)}
    for key in table:
        if key not in known:
            raise ParameterError(f"unknown key '{section}.{key}'; known keys: {', '.join(known)}")
    values = {}
    for name, f in known.items():
        if name not in table:
            continue
        v = table[name]
        tp = hints[name]
        if not _type_ok(v, tp):
            raise ParameterError(f"{section}.{name} must be of type {_type_name(tp)}, got {v!r}")
        m = f.metadata
        if m.get("choices") and v not in m["choices"]:
            raise ParameterError(f"{section}.{name} = {v!r} is not one of {list(m['choices'])}")
        if isinstance(v, (int, float)) and not isinstance(v, bool) and (m.get("lo") is not None or m.get("hi") is not None):
            check_range(f"{section}.{name}", v, m["lo"], m["hi"], m["lo_open"], m["hi_open"], m["unit"])
        if isinstance(v, float) and tp is int:
            v = int(v)
        if tp is float and isinstance(v, int):
            v = float(v)
        values[name] = v
    return cls(**values)


def parse_override(text: str) -> tuple[list[str], Any]:
    """``section.key=value`` (value in TOML syntax; bare words are strings)."""
    if "=" not in text:
        raise ParameterError(f"--set expects section.key=value, got {text!r}")
    path, raw = text.split("=", 1)
    keys = path.strip().split(".")
    if len(keys) < 2 or not all(k.strip() for k in keys):
        raise ParameterError(f"--set expects section.key=value, got {text!r}")
    try:
        value = tomllib.loads(f"v = {raw.strip()}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw.strip()
    return [k.strip() for k in keys], value


def apply_overrides(doc: dict, overrides) -> dict:
    for text in overrides or []:
        keys, value = parse_override(text)
        node = doc
        for k in keys[:-1]:
            node = node.setdefault(k, {})
            if not isinstance(node, dict):
                raise ParameterError(f"--set {text!r}: '{k}' is not a section")
        node[keys[-1]] = value
    return doc


def describe(cls, section: str) -> list[str]:
    """Documentation lines (key, type, unit, default, range) of a section, for docs/schema.md."""
    hints = typing.get_type_hints(cls)
    out = []
    for f in dataclasses.fields(cls):
        m = f.metadata
        default = f.default if f.default is not dataclasses.MISSING else (
            f.default_factory() if f.default_factory is not dataclasses.MISSING else "required")
        rng = ""
        if m.get("choices"):
            rng = " or ".join(repr(c) for c in m["choices"])
        elif m.get("lo") is not None or m.get("hi") is not None:
            lo = "-inf" if m["lo"] is None else f"{m['lo']:g}"
            hi = "inf" if m["hi"] is None else f"{m['hi']:g}"
            rng = ("(" if m["lo_open"] or m["lo"] is None else "[") + f"{lo}, {hi}" + \
                  (")" if m["hi_open"] or m["hi"] is None else "]")
        out.append(f"| `{section}.{f.name}` | {_type_name(hints[f.name])} | {m.get('unit', '')} | "
                   f"`{default!r}` | {rng} | {m.get('doc', '')} |")
    return out
