"""Parameters declared once: a dataclass field with its default, unit, allowed range and doc line.

Domain classes (``Material``, ``Model``, ``GradingCurve``, ...) declare their fields with
``param`` and call ``check(self, prefix)`` on creation; scene files (``io.scenefile``) and their
reference (docs/schema.md) are derived from the same declarations, so the Python API and a scene
file cannot disagree.  ``parse`` builds a domain object from a TOML table, refusing unknown keys,
wrong types and values out of range, naming ``section.key``.
"""
from __future__ import annotations

import dataclasses
import functools
import tomllib
import types
import typing
from typing import Any

from .errors import ParameterError, check_range


def param(default, doc: str, unit: str = "", lo=None, hi=None, lo_open=False, hi_open=False,
          choices=None, scene: bool = True):
    """A dataclass field of a domain parameter.  ``scene=False``: set by lmpdem itself (not a
    scene-file key).  A list or tuple default is stored as a tuple (hashable, frozen)."""
    meta = {"doc": doc, "unit": unit, "lo": lo, "hi": hi, "lo_open": lo_open, "hi_open": hi_open,
            "choices": tuple(choices) if choices is not None else None, "scene": scene}
    if isinstance(default, list):
        default = tuple(default)
    if isinstance(default, dict) or dataclasses.is_dataclass(default):
        return dataclasses.field(default_factory=lambda: default, metadata=meta)
    return dataclasses.field(default=default, metadata=meta)


def declared(cls) -> list[dataclasses.Field]:
    """The fields of ``cls`` declared with ``param`` (the ones a scene file may set)."""
    return [f for f in dataclasses.fields(cls) if "doc" in f.metadata and f.metadata["scene"]]


def check_value(name: str, value, meta: dict):
    """Validate one value against its declaration (None passes: an optional default)."""
    if value is None:
        return value
    if meta.get("choices") is not None and value not in meta["choices"]:
        raise ParameterError(f"{name} = {value!r} is not one of {list(meta['choices'])}")
    if (meta.get("lo") is not None or meta.get("hi") is not None) and not isinstance(value, (str, bool)):
        values = value if isinstance(value, (tuple, list)) else (value,)
        for v in values:
            check_range(name, v, meta["lo"], meta["hi"], meta["lo_open"], meta["hi_open"], meta["unit"])
    return value


def check(obj, prefix: str) -> None:
    """Validate every ``param`` field of dataclass instance ``obj`` (names ``prefix.field``):
    declared range or choices, and integers where an int is declared."""
    hints = _hints(type(obj))
    for f in dataclasses.fields(obj):
        if "doc" not in f.metadata:
            continue
        value = getattr(obj, f.name)
        if int in _members(hints[f.name]) and float not in _members(hints[f.name]) and value is not None \
                and (isinstance(value, bool) or not isinstance(value, (int, float))
                     or not float(value).is_integer()):
            raise ParameterError(f"{prefix}.{f.name} must be an integer, got {value!r}")
        check_value(f"{prefix}.{f.name}", value, f.metadata)


@functools.lru_cache(maxsize=None)
def _hints(cls) -> dict:
    return typing.get_type_hints(cls)


def _type_ok(value, tp) -> bool:
    origin = typing.get_origin(tp)
    if origin in (typing.Union, types.UnionType):
        return any(_type_ok(value, t) for t in _members(tp))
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
    if origin in (list, tuple) or tp in (list, tuple):
        inner = typing.get_args(tp)[0] if typing.get_args(tp) else Any
        return isinstance(value, (list, tuple)) and (inner is Any or all(_type_ok(v, inner) for v in value))
    return isinstance(value, tp)


def _members(tp) -> tuple:
    return typing.get_args(tp) if typing.get_origin(tp) in (typing.Union, types.UnionType) else (tp,)


def _convert(value, tp):
    """TOML value to the field's Python type (an int where a float is declared, list -> tuple)."""
    if isinstance(value, list):
        return tuple(value)
    members = _members(tp)
    if isinstance(value, int) and not isinstance(value, bool) and float in members and int not in members:
        return float(value)
    return value


def _type_name(tp) -> str:
    return getattr(tp, "__name__", str(tp)).replace("typing.", "")


def parse_values(classes, section: str, table: dict) -> dict:
    """{field: value} for the keys of a TOML table, validated against the declarations of the
    fields of ``classes`` (one section may feed several domain classes)."""
    if not isinstance(table, dict):
        raise ParameterError(f"[{section}] must be a table, got {type(table).__name__}")
    known = {}
    for cls in classes:
        hints = typing.get_type_hints(cls)
        for f in declared(cls):
            known[f.name] = (f, hints[f.name])
    for key in table:
        if key not in known:
            raise ParameterError(f"unknown key '{section}.{key}'; known keys: {', '.join(known)}")
    values = {}
    for name, v in table.items():
        f, tp = known[name]
        if not _type_ok(v, tp):
            raise ParameterError(f"{section}.{name} must be of type {_type_name(tp)}, got {v!r}")
        values[name] = check_value(f"{section}.{name}", _convert(v, tp), f.metadata)
    return values


def build(cls, section: str, table: dict, default=None):
    """Instance of ``cls`` from a TOML table: ``default`` (an instance) with the table's keys."""
    values = parse_values((cls,), section, table)
    if default is not None:
        return dataclasses.replace(default, **values)
    return cls(**values)


#: the --set value that unsets a key (it takes its default again)
UNSET = "none"


def parse_override(text: str) -> tuple[list[str], Any]:
    """``section.key=value`` (value in TOML syntax; bare words are strings; ``none`` (any case):
    the key's default, ``UNSET``)."""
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
        if isinstance(value, str) and value.lower() == UNSET:
            node.pop(keys[-1], None)
        else:
            node[keys[-1]] = value
    return doc


def describe(section: str, classes, defaults=None) -> list[str]:
    """Rows (key, type, unit, default, range, meaning) of a section, for docs/schema.md;
    ``defaults``: instances whose values are the section's defaults (else the declared ones)."""
    out = []
    for k, cls in enumerate(classes):
        hints = typing.get_type_hints(cls)
        base = defaults[k] if defaults else None
        for f in declared(cls):
            m = f.metadata
            if base is not None:
                default = getattr(base, f.name)
            elif f.default is not dataclasses.MISSING:
                default = f.default
            else:
                default = f.default_factory()
            if isinstance(default, tuple):
                default = list(default)
            rng = ""
            if m.get("choices"):
                rng = " or ".join(repr(c) for c in m["choices"])
            elif m.get("lo") is not None or m.get("hi") is not None:
                lo = "-inf" if m["lo"] is None else f"{m['lo']:g}"
                hi = "inf" if m["hi"] is None else f"{m['hi']:g}"
                rng = ("(" if m["lo_open"] or m["lo"] is None else "[") + f"{lo}, {hi}" + \
                      (")" if m["hi_open"] or m["hi"] is None else "]")
            cells = [f"`{section}.{f.name}`", _type_name(hints[f.name]), m.get("unit", ""), f"`{default!r}`", rng,
                     m.get("doc", "")]
            # a '|' inside a cell (float | None) would end it: Markdown tables take it escaped
            out.append("| " + " | ".join(str(c).replace("|", "\\|") for c in cells) + " |")
    return out
