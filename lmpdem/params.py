"""Parameters declared once: a dataclass field with its default, unit, allowed range and doc line.

Domain classes (``Material``, ``Numerics``, ``GradingCurve``, ...) declare their fields with
``param`` and call ``check(self, prefix)`` on creation; scene files (``io.scenefile``, read
through ``io.overrides``) and their reference (docs/schema.md, ``io.schema``) are derived from
the same declarations, so the Python API and a scene file cannot disagree.
"""
from __future__ import annotations

import copy
import dataclasses
import functools
import types
import typing
from typing import Any

from .errors import ParameterError, check_range


def param(default, doc: str, unit: str = "", lo=None, hi=None, lo_open=False, hi_open=False,
          choices=None, scene: bool = True):
    """A dataclass field of a domain parameter.  ``scene=False``: set by lmpdem itself (not a
    scene-file key).  A list or tuple default is stored as a tuple (hashable, frozen); a dict,
    set or dataclass default is copied for every instance, so no two instances share it."""
    meta = {"doc": doc, "unit": unit, "lo": lo, "hi": hi, "lo_open": lo_open, "hi_open": hi_open,
            "choices": tuple(choices) if choices is not None else None, "scene": scene}
    if isinstance(default, list):
        default = tuple(default)
    if isinstance(default, (dict, set)) or dataclasses.is_dataclass(default):
        return dataclasses.field(default_factory=functools.partial(copy.deepcopy, default), metadata=meta)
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
    declared_types = hints(type(obj))
    for f in dataclasses.fields(obj):
        if "doc" not in f.metadata:
            continue
        value = getattr(obj, f.name)
        tp = members(declared_types[f.name])
        if int in tp and float not in tp and value is not None \
                and (isinstance(value, bool) or not isinstance(value, (int, float))
                     or not float(value).is_integer()):
            raise ParameterError(f"{prefix}.{f.name} must be an integer, got {value!r}")
        check_value(f"{prefix}.{f.name}", value, f.metadata)


@functools.lru_cache(maxsize=None)
def hints(cls) -> dict:
    """The type hints of a class's fields (cached: read again for every instance checked)."""
    return typing.get_type_hints(cls)


def type_ok(value, tp) -> bool:
    """Whether ``value`` (as TOML gives it) is of declared type ``tp`` (an int passes for a float)."""
    origin = typing.get_origin(tp)
    if origin in (typing.Union, types.UnionType):
        return any(type_ok(value, t) for t in members(tp))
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
        return isinstance(value, (list, tuple)) and (inner is Any or all(type_ok(v, inner) for v in value))
    return isinstance(value, tp)


def members(tp) -> tuple:
    """The types of a union (``float | None``: float, NoneType), else ``(tp,)``."""
    return typing.get_args(tp) if typing.get_origin(tp) in (typing.Union, types.UnionType) else (tp,)


def type_name(tp) -> str:
    """A declared type as the error messages and docs/schema.md write it."""
    return getattr(tp, "__name__", str(tp)).replace("typing.", "")
