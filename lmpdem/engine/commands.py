"""A deck line with its tags: which phase of the deck it belongs to and what a run resumed from
a LAMMPS restart file does with it.

A ``Command`` is the line itself (a ``str``: it is executed and exported as it is) carrying its
tags, so that a resumed deck is a selection by tag: a line whose state the restart file holds
(``restored``: the system definition, a velocity set) is left out, a line the resumed run says
differently (``resumed``: the data file's ``read_data``, a log opened for appending) is
replaced.  Parts (laws, apparatus, protocol, observables, reporters) may return plain strings;
the deck tags them with the phase of the part they came from.
"""
from __future__ import annotations

#: the deck's phases, in the order they appear in it
PHASES = ("system", "styles", "data", "coefficients", "computes", "forces", "output",
          "integration", "program")


class Command(str):
    """A LAMMPS input line tagged with its ``phase`` (``PHASES``); ``restored``: a restart file
    restores what it sets, so a resumed deck leaves it out; ``resumed``: the line a resumed deck
    says instead (``{restart}`` stands for the restart file's name)."""

    phase: str
    restored: bool
    resumed: str | None

    def __new__(cls, text: str, phase: str, restored: bool = False, resumed: str | None = None):
        if phase not in PHASES:
            raise ValueError(f"deck phase {phase!r} is not one of {PHASES}")
        line = super().__new__(cls, text)
        line.phase, line.restored, line.resumed = phase, restored, resumed
        return line

    def on_resume(self, restart: str) -> "Command | None":
        """This line in the deck of a run resumed from restart file ``restart`` (None: left out)."""
        if self.resumed is not None:
            return Command(self.resumed.format(restart=restart), self.phase)
        return None if self.restored else self


def num(x) -> str:
    """A number as LAMMPS (and any reader of Python floats) reads it back to the same double;
    None is LAMMPS' NULL (a component left free)."""
    return "NULL" if x is None else repr(float(x))


def tagged(lines, phase: str) -> list[Command]:
    """``lines`` as Commands: the tags of those that have them kept, ``phase`` for the rest."""
    return [line if isinstance(line, Command) else Command(line, phase) for line in lines]
