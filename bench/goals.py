"""bench/results/goals.json: one record per goal of the benchmark (issues 11 and 12), written by
the part that measures it, so that anyone can rerun the exact command.

A record: name, measured value, unit, goal, whether it is reached, the command that reproduces
it (relative to the repository root), when and on which commit it was measured, and a note
(what limits it where it is missed)."""
from __future__ import annotations

import json
from pathlib import Path

from . import compact_json
from .provenance import provenance

HERE = Path(__file__).resolve().parent
GOALS = HERE / "results" / "goals.json"


def load() -> dict:
    return json.loads(GOALS.read_text()) if GOALS.exists() else {}


def record(name: str, value: float, unit: str, goal: str, reached: bool, command: str, note: str = "",
           **extra) -> dict:
    """Add or replace goal ``name`` in goals.json (``goal``: the target as text, e.g. "< 60")."""
    goals = load()
    goals[name] = {"value": value, "unit": unit, "goal": goal, "reached": bool(reached), "command": command,
                   "note": note, **extra, "provenance": provenance()}
    GOALS.parent.mkdir(exist_ok=True)
    GOALS.write_text(compact_json.dumps(goals))
    return goals[name]
