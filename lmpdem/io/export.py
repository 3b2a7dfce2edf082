"""Export a Deck as an input deck for command-line LAMMPS (``lmp -in in.lmpdem``).

The deck is the Deck's command list, verbatim, with its data file, included files and a copy of
lmpdem's plugin.  What else a deck needs comes from its bond law (``engine.laws``): the plugin law
needs nothing (``lmp -in in.lmpdem`` reproduces the API run); bpm-python's exact criterion lives in
Python, so the export adds ``run_exact.py`` (needing only the lammps module), which executes the
same in.lmpdem with the exact criterion, while plain ``lmp`` breaks no bond (``-var
lmpdem_bpm_builtin 1``: BPM's own, approximate, sum criterion).
"""
from __future__ import annotations

import datetime
from pathlib import Path

from .._version import __version__
from ..engine.deck import DATA_NAME, Deck
from ..engine.runtime import PLUGIN_NAME, lmp_executable, plugin_path
from ..engine.simulation import replace_file, write_files

DECK_NAME = "in.lmpdem"


def export_deck(deck: Deck, directory, inputs=()) -> tuple[Path, str]:
    """Write ``in.lmpdem`` and everything it needs into ``directory`` (never over one of
    ``inputs``, the files the export read); returns the deck's path and the law's note on how
    to run it (empty if ``lmp -in in.lmpdem`` is all)."""
    from .outputs import check_file_target, check_folder_target

    out = check_folder_target(directory, inputs)
    for name in (DECK_NAME, PLUGIN_NAME, DATA_NAME, *deck.files):
        check_file_target(out / name, inputs)
    write_files(deck, out)
    replace_file(out / PLUGIN_NAME, plugin_path().read_bytes())
    text = deck.text()
    path = replace_file(out / DECK_NAME, (header(deck, text, inputs) + text).encode())
    return path, deck.meta.laws.bond.export(out)


def header(deck: Deck, text: str, inputs=()) -> str:
    """The comment lines above the commands: where the deck came from, what its thermo columns
    are (when ``text``, the deck's commands, has them), and which ``lmp`` runs it (only the lammps
    wheel's, the one the plugin was built for)."""
    from ..run.reporters import ThermoLog

    made = datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")
    lines = [f"# lmpdem {__version__} deck, written {made}" + (f" from {inputs[0]}" if inputs else ""),
             f"# {deck.meta.n_particles} particles, {deck.meta.n_bonds} bonds; SI units (m, kg, s, N, Pa, J)"]
    if ThermoLog.STRESS in text:
        lines += [f"# thermo columns: {ThermoLog.STRESS} = the axial stress [Pa], the mean of the two plates'",
                  "#   reactions over the gauge area (tension positive); "
                  f"{ThermoLog.STRAIN} = the plates' relative",
                  "#   displacement over the gauge length (docs/results.md, 'gauge_length', 'area')"]
    lines += ["# run it with the lmp of lmpdem's own Python environment (the LAMMPS build the plugin",
              f"#   lmpdemplugin.so was compiled against; another lmp cannot load it): {lmp_executable()} -in {DECK_NAME}"]
    return "\n".join(lines) + "\n"
