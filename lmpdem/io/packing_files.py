"""Packing files written from lmpdem (``lmpdem export-packing``): the formats that
``specimen.imported`` reads, so a packing made here runs in YADE or plain LAMMPS.

* text: YADE's ``export.text`` layout (``#format x_y_z_r`` first, then ``x y z r`` per sphere,
  SI units), readable by ``ymport.text``; a ``.csv`` file gets commas and the header ``x,y,z,r``.
* lammps: a LAMMPS data file, ``atom_style bpm/sphere`` (``id mol type diameter density x y z``;
  mol = role: 0 specimen, 1 bottom plate, 2 top plate; type = phase + 1) with the specimen's
  bonds, or ``atom_style sphere`` (``id type diameter density x y z``) without them.
Numbers are written with ``repr``: reading a file back gives the same doubles.  SI units.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..engine.commands import num
from ..errors import ParameterError
from ..model.scene import sphere_volume

FORMATS = ("text", "lammps")
LAMMPS_SUFFIXES = (".data", ".lmp", ".lammps")
STYLES = ("bpm/sphere", "sphere")


def format_for(path, fmt: str | None) -> str:
    """``fmt``, or from the suffix: .data/.lmp/.lammps a LAMMPS data file, anything else text."""
    if fmt is not None:
        if fmt not in FORMATS:
            raise ParameterError(f"packing format {fmt!r} is not one of {list(FORMATS)}")
        return fmt
    return "lammps" if Path(path).suffix.lower() in LAMMPS_SUFFIXES else "text"


def write_text(path, positions, radii, note: str = "") -> Path:
    """x y z r per sphere (YADE's export.text layout; CSV with a header for a .csv file)."""
    path = Path(path)
    x = np.asarray(positions, dtype=float)
    r = np.asarray(radii, dtype=float)
    csv = path.suffix.lower() == ".csv"
    sep = "," if csv else " "
    head = ["x,y,z,r"] if csv else ["#format x_y_z_r",
                                    "# lmpdem packing, x y z r [m]" + (f": {note}" if note else "")]
    rows = (sep.join(num(v) for v in (*x[k], r[k])) for k in range(len(r)))
    path.write_text("\n".join([*head, *rows]) + "\n")
    return path


def write_lammps(path, scene, style: str = "bpm/sphere", note: str = "") -> Path:
    """A LAMMPS data file of ``scene`` (``model.scene.Scene``): bpm/sphere with its bonds, or
    sphere without them.  The density column gives each sphere its mass (LAMMPS:
    density x 4/3 pi r^3, also in 2D)."""
    if style not in STYLES:
        raise ParameterError(f"atom style {style!r} is not one of {list(STYLES)}")
    path = Path(path)
    x, r = scene.positions, scene.radii
    n = len(r)
    bonds = scene.bonds if style == "bpm/sphere" else np.zeros((0, 2), dtype=np.int64)
    rho = scene.masses() / sphere_volume(r)
    margin = 2.0 * float(r.max())
    lo, hi = x.min(axis=0) - margin, x.max(axis=0) + margin
    lines = [f"lmpdem packing (units si){': ' + note if note else ''}", "", f"{n} atoms",
             f"{len(scene.phases)} atom types"]
    if len(bonds):
        lines += [f"{len(bonds)} bonds", "1 bond types"]
    lines += [""] + [f"{num(lo[k])} {num(hi[k])} {a}lo {a}hi" for k, a in enumerate("xyz")]
    lines += ["", f"Atoms # {style}", ""]
    for k in range(n):
        mol = f"{int(scene.role[k])} " if style == "bpm/sphere" else ""
        lines.append(f"{k + 1} {mol}{int(scene.phase[k]) + 1} {num(2 * r[k])} {num(rho[k])} "
                     f"{num(x[k, 0])} {num(x[k, 1])} {num(x[k, 2])}")
    if len(bonds):
        lines += ["", "Bonds", ""]
        lines += [f"{b + 1} 1 {int(i) + 1} {int(j) + 1}" for b, (i, j) in enumerate(bonds)]
    path.write_text("\n".join(lines) + "\n")
    return path


def export_packing(specimen, path, fmt: str | None = None) -> Path:
    """Write the spheres of ``specimen`` (``specimen.builder.Specimen``) to ``path``: text, or a
    LAMMPS data file with its bonds (``fmt`` None: from the suffix)."""
    sc = specimen.scene
    note = f"{sc.n_particles} spheres, dimension {sc.dimension}"
    if format_for(path, fmt) == "text":
        return write_text(path, sc.positions, sc.radii, note)
    return write_lammps(path, sc, "bpm/sphere", f"{note}, {sc.n_bonds} bonds")
