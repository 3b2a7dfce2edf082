"""Snapshots of a results file for viewers (``lmpdem export-vtk OUT.h5 -o DIR``).

* ``NAME_NNNNN.vtu`` (one per snapshot, written with meshio): the spheres are the points, each
  also a vertex cell, with point data ``radius`` [m], ``velocity`` [m/s], ``angular_velocity``
  [rad/s] (LAMMPS' omega: atom_style sphere keeps no orientation), ``phase``, ``role`` (0
  specimen, 1 bottom plate, 2 top plate), ``id`` and ``broken_bonds`` (bonds of the sphere broken
  up to the snapshot).  The bonds, contacts and broken bonds are line cells between the sphere
  centres; cell data ``kind`` (KIND), ``F_n`` [N] (compression positive) and ``F_s`` [N] (|F_s|)
  of the snapshot (at the break for a broken bond; NaN where the law records none),
  ``bond_state`` (1 intact, 2 sliding), ``mode`` (1 tension, 2 shear) and ``break_step``.
  ParaView: Glyph (sphere, scale by radius, factor 2) for the spheres; Threshold on ``kind``
  for the lines.
* ``NAME.pvd``: the time series (time [s] of every snapshot), ParaView opens it directly.
* ``NAME.lammpstrj``: the same snapshots as a LAMMPS dump (OVITO, MDAnalysis ``LAMMPSDUMP``):
  ``id type mol x y z radius vx vy vz omegax omegay omegaz phase broken_bonds`` (mol: the role;
  phase -1 and no ``phase`` point data for results files older than the snapshots' phases).
SI units.
"""
from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from ..errors import ParameterError

#: ``kind`` cell data: what a cell is
KIND = {"sphere": 0, "bond": 1, "contact": 2, "broken": 3}
DUMP_COLUMNS = "id type mol x y z radius vx vy vz omegax omegay omegaz phase broken_bonds"


def _lines(snap: dict, breaks: np.ndarray, row_of) -> dict:
    """Line cells (point indices) and their cell data, bonds then contacts then broken bonds."""
    parts = []
    for kind, ids, force, state in (("bond", "bonds", "bond_force", "bond_state"),
                                    ("contact", "contacts", "contact_force", None)):
        if ids not in snap or not len(snap[ids]):
            continue
        m = len(snap[ids])
        f = snap[force] if force in snap else np.full((m, 2), np.nan)
        parts.append({"cells": row_of(snap[ids]), "kind": np.full(m, KIND[kind]), "F_n": f[:, 0],
                      "F_s": f[:, 1], "bond_state": snap[state] if state else np.zeros(m),
                      "mode": np.zeros(m), "break_step": np.full(m, -1)})
    if len(breaks):
        m = len(breaks)
        parts.append({"cells": row_of(np.stack([breaks["id_a"], breaks["id_b"]], axis=1)),
                      "kind": np.full(m, KIND["broken"]), "F_n": breaks["F_n"],
                      "F_s": breaks["F_s"], "bond_state": np.zeros(m), "mode": breaks["mode"],
                      "break_step": breaks["step"]})
    if not parts:
        return {}
    return {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}


def snapshot_mesh(snap: dict, breaks: np.ndarray):
    """The meshio Mesh of one snapshot (``breaks``: the break records up to its step)."""
    import meshio

    ids = snap["id"]
    order = np.argsort(ids)

    def row_of(pairs):
        return order[np.searchsorted(ids, pairs, sorter=order)].astype(np.int64)

    n = len(ids)
    broken = np.zeros(n, dtype=np.int64)
    if len(breaks):
        np.add.at(broken, row_of(breaks["id_a"]), 1)
        np.add.at(broken, row_of(breaks["id_b"]), 1)
    point_data = {"radius": snap["radius"], "velocity": snap["v"],
                  "angular_velocity": snap["omega"], "role": snap["role"], "id": ids,
                  "broken_bonds": broken}
    if "phase" in snap:   # older results files hold no phases
        point_data["phase"] = snap["phase"]
    lines = _lines(snap, breaks, row_of)
    cells = [("vertex", np.arange(n, dtype=np.int64)[:, None])]
    names = ("kind", "F_n", "F_s", "bond_state", "mode", "break_step")
    vertex = {"kind": np.full(n, KIND["sphere"]), "F_n": np.full(n, np.nan),
              "F_s": np.full(n, np.nan), "bond_state": np.zeros(n), "mode": np.zeros(n),
              "break_step": np.full(n, -1)}
    cell_data = {k: [vertex[k].astype(np.float64 if k[0] == "F" else np.int64)] for k in names}
    if lines:
        cells.append(("line", lines["cells"]))
        for k in names:
            cell_data[k].append(lines[k].astype(cell_data[k][0].dtype))
    return meshio.Mesh(snap["x"], cells, point_data=point_data, cell_data=cell_data)


def write_pvd(path, entries) -> Path:
    """A ParaView collection: ``entries`` (time [s], file name relative to the .pvd)."""
    root = ET.Element("VTKFile", type="Collection", version="0.1", byte_order="LittleEndian")
    coll = ET.SubElement(root, "Collection")
    for time, name in entries:
        ET.SubElement(coll, "DataSet", timestep=repr(float(time)), group="", part="0", file=name)
    ET.indent(root)
    ET.ElementTree(root).write(path, xml_declaration=True, encoding="utf-8")
    return Path(path)


def write_dump(path, snapshots, broken_counts) -> Path:
    """The snapshots as one LAMMPS dump (box: the spheres' extent)."""
    with open(path, "w") as f:
        for snap, broken in zip(snapshots, broken_counts):
            x, r = snap["x"], snap["radius"]
            lo, hi = (x - r[:, None]).min(axis=0), (x + r[:, None]).max(axis=0)
            f.write(f"ITEM: TIMESTEP\n{int(snap['attrs']['step'])}\nITEM: NUMBER OF ATOMS\n{len(r)}\n"
                    "ITEM: BOX BOUNDS mm mm mm\n")
            f.write("".join(f"{float(lo[k])!r} {float(hi[k])!r}\n" for k in range(3)))
            f.write(f"ITEM: ATOMS {DUMP_COLUMNS}\n")
            phase = snap.get("phase", np.full(len(r), -1))   # -1: an older file, no phases
            cols = np.column_stack([snap["id"], snap["type"], snap["role"], x, r, snap["v"],
                                    snap["omega"], phase, broken])
            ints = {0, 1, 2, 13, 14}
            np.savetxt(f, cols, fmt=["%d" if k in ints else "%.17g" for k in range(cols.shape[1])])
    return Path(path)


def export_vtk(results_path, directory) -> list[Path]:
    """Write every snapshot of ``results_path`` into ``directory``: the .vtu files, then the
    .pvd and the LAMMPS dump (the last two entries of the returned list)."""
    from ..run.reader import read

    res = read(results_path)
    if not res.snapshots:
        raise ParameterError(f"{results_path}: no snapshots (give [output] snapshots = [strains])")
    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    stem = Path(results_path).stem
    written, entries, counts = [], [], []
    for k, snap in enumerate(res.snapshots):
        breaks = res.breaks[res.breaks["step"] <= snap["attrs"]["step"]] if len(res.breaks) else res.breaks
        mesh = snapshot_mesh(snap, breaks)
        name = f"{stem}_{k:05d}.vtu"
        mesh.write(out / name)
        written.append(out / name)
        entries.append((snap["attrs"]["time"], name))
        counts.append(mesh.point_data["broken_bonds"])
    written.append(write_pvd(out / f"{stem}.pvd", entries))
    written.append(write_dump(out / f"{stem}.lammpstrj", res.snapshots, counts))
    return written
