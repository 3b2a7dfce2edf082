"""Export a Deck as an input deck for command-line LAMMPS (``lmp -in in.lmpdem``).

The deck is the Deck's command list, verbatim.  What the pure-``lmp`` deck does depends on the
bond law:

* plugin: the exact law runs inside LAMMPS (``plugin load``); ``lmp -in in.lmpdem`` reproduces
  the API run.
* bpm-python: the exact criterion lives in Python.  ``lmp -in in.lmpdem`` runs bpm/rotational
  with BPM's criterion disabled (bonds never break); ``lmp -var lmpdem_bpm_builtin 1 -in
  in.lmpdem`` uses BPM's own sum criterion F_r/(T R^2) + |F_s|/(C R^2) >= 1 instead (exact in pure
  tension, too strong in compression, too weak in shear under tension).  ``python run_exact.py``
  (needs only the lammps module) executes the same in.lmpdem with the exact criterion and
  reproduces the API run.
"""
from __future__ import annotations

import json
import shutil
from pathlib import Path

from .deck import Deck
from .simulation import checker_arrays, write_files

DECK_NAME = "in.lmpdem"


def export_deck(deck: Deck, directory, scene=None, model=None) -> Path:
    """Write ``in.lmpdem``, the data file and included files; for bpm-python with bonds also
    ``run_exact.py``, ``bondcheck.py`` and ``bondcheck.json``.  Returns the deck path."""
    out = Path(directory)
    write_files(deck, out)
    path = out / DECK_NAME
    path.write_text(deck.text())
    if model is not None and model.bond_law == "bpm-python" and scene is not None and scene.n_bonds:
        here = Path(__file__).resolve().parent
        shutil.copyfile(here / "bondcheck.py", out / "bondcheck.py")
        shutil.copyfile(here / "deck_runner.py", out / "run_exact.py")
        cfg = {"check_every": model.check_every, "arrays": checker_arrays(scene)}
        (out / "bondcheck.json").write_text(json.dumps(cfg))
    return path
