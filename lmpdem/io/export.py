"""Export a Deck as an input deck for command-line LAMMPS (``lmp -in in.lmpdem``).

The deck is the Deck's command list, verbatim, with its data file, included files and a copy of
lmpdem's plugin.  What else a deck needs comes from its bond law (``engine.laws``): the plugin law
needs nothing (``lmp -in in.lmpdem`` reproduces the API run); bpm-python's exact criterion lives in
Python, so the export adds ``run_exact.py`` (needing only the lammps module), which executes the
same in.lmpdem with the exact criterion, while plain ``lmp`` breaks no bond (``-var
lmpdem_bpm_builtin 1``: BPM's own, approximate, sum criterion).
"""
from __future__ import annotations

from pathlib import Path

from ..engine.deck import DATA_NAME, PLUGIN_FILE, Deck
from ..engine.runtime import plugin_path
from ..engine.simulation import replace_file, write_files

DECK_NAME = "in.lmpdem"


def export_deck(deck: Deck, directory, inputs=()) -> tuple[Path, str]:
    """Write ``in.lmpdem`` and everything it needs into ``directory`` (never over one of
    ``inputs``, the files the export read); returns the deck's path and the law's note on how
    to run it (empty if ``lmp -in in.lmpdem`` is all)."""
    from .outputs import check_file_target, check_folder_target

    out = check_folder_target(directory, inputs)
    for name in (DECK_NAME, PLUGIN_FILE, DATA_NAME, *deck.files):
        check_file_target(out / name, inputs)
    write_files(deck, out)
    replace_file(out / PLUGIN_FILE, plugin_path().read_bytes())
    path = replace_file(out / DECK_NAME, deck.text().encode())
    return path, deck.meta.laws.bond.export(out)
