"""JSON for the benchmark's result files: objects indented, lists of plain values on one line
each, so a file stays short and diffs stay readable.  NaN becomes null (standard JSON)."""
import json
import math


def _clean(v):
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if hasattr(v, "item"):          # numpy scalars
        return _clean(v.item())
    return v


def _render(obj, indent: int) -> str:
    pad, inner = " " * indent, " " * (indent + 1)
    if isinstance(obj, dict):
        if not obj:
            return "{}"
        items = [f"{inner}{json.dumps(str(k))}: {_render(v, indent + 1)}" for k, v in obj.items()]
        return "{\n" + ",\n".join(items) + "\n" + pad + "}"
    if isinstance(obj, (list, tuple)):
        if all(not isinstance(v, (dict, list, tuple)) for v in obj):
            return json.dumps([_clean(v) for v in obj])
        return "[\n" + ",\n".join(inner + _render(v, indent + 1) for v in obj) + "\n" + pad + "]"
    return json.dumps(_clean(obj))


def dumps(obj) -> str:
    return _render(obj, 0) + "\n"
