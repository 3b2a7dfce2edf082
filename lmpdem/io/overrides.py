"""Scene-file values from TOML: a section's table checked against the ``param`` declarations of
its domain classes, and the command line's ``section.key=value`` overrides applied to a document
before it is checked (``lmpdem run/export --set``, the studies' sweeps)."""
from __future__ import annotations

import tomllib
from typing import Any

from ..errors import ParameterError
from ..params import check_value, declared, hints, members, type_name, type_ok

#: the --set value that unsets a key (it takes its default again)
UNSET = "none"


def _convert(value, tp):
    """TOML value to the field's Python type (an int where a float is declared, list -> tuple)."""
    if isinstance(value, list):
        return tuple(value)
    types = members(tp)
    if isinstance(value, int) and not isinstance(value, bool) and float in types and int not in types:
        return float(value)
    return value


def parse_values(classes, section: str, table: dict) -> dict:
    """{field: value} for the keys of a TOML table, validated against the declarations of the
    fields of ``classes`` (one section may feed several domain classes)."""
    if not isinstance(table, dict):
        raise ParameterError(f"[{section}] must be a table, got {type(table).__name__}")
    known = {}
    for cls in classes:
        for f in declared(cls):
            known[f.name] = (f, hints(cls)[f.name])
    for key in table:
        if key not in known:
            raise ParameterError(f"unknown key '{section}.{key}'; known keys: {', '.join(known)}")
    values = {}
    for name, v in table.items():
        f, tp = known[name]
        if not type_ok(v, tp):
            raise ParameterError(f"{section}.{name} must be of type {type_name(tp)}, got {v!r}")
        values[name] = check_value(f"{section}.{name}", _convert(v, tp), f.metadata)
    return values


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
    """``doc`` (a scene file's TOML document) with each ``section.key=value`` of ``overrides``
    set, or removed where the value is ``UNSET``; changed in place and returned."""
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
