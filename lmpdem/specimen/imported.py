"""A packing brought from a file instead of generated: YADE's text layout or a LAMMPS data file.

The readers live in the specimen layer because ``build_specimen`` reads the file (the specimen
layer never imports from ``io``); ``io.packing_files`` writes the same formats.

* text (YADE ``export.text`` / ``ymport.text``, or CSV): one sphere per line, the columns named
  by ``columns`` (default ``x y z r``), separated by blanks or commas, SI units; ``#`` starts a
  comment, blank lines are skipped, a first line that is not numbers is a header.
* LAMMPS data file, ``atom_style sphere`` (``id type diameter density x y z``) or
  ``bpm/sphere`` (``id mol type diameter density x y z``), optionally with image flags and a
  Bonds section; types, molecules, densities and velocities are not used (phases come from the
  diameters, plate roles from the positions, as for a generated packing).

The spheres are used as settled positions: cut to the outline if asked, bonded by
``SpecimenSpec.bond_range`` (or by the file's bonds), then checked (``check_overlaps``).  Every
error names the file and the line.  Imported packings are not cached (nothing is settled; the
file's sha256 is in the specimen's stats).  SI units.
"""
from __future__ import annotations

import hashlib
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import ParameterError
from ..params import check, param
from .geometry import Outline
from .packing import Packing

FORMATS = ("auto", "text", "lammps")
COLUMN_NAMES = ("x", "y", "z", "r", "d", "-")
ATOM_STYLES = {"sphere": (7, 10), "bpm/sphere": (8, 11)}   # columns without / with image flags
_SEPARATORS = re.compile(r"[,;\s]+")
_ATOMS_HEADER = re.compile(r"^\s*(\d+)\s+atoms\s*$")
#: most LAMMPS neighbour bins (bin ~ the largest radius, half the cutoff) the outline may span:
#: LAMMPS stops with "Domain too large for neighbor bins" beyond 2^31 per axis and allocates an
#: int per bin (1e8 bins: 0.4 GB); the paper's specimens need about 1e4, a 1 mm grain in a 0.1 m
#: cube 1e6.  Radii in mm (or 1e-30) fail here, naming the file, before LAMMPS runs
MAX_BINS = 1e8


@dataclass(frozen=True)
class PackingSource:
    """Where a specimen's packing comes from: generated (``file`` empty) or read from a file."""

    file: str = param("", "packing file to start from instead of generating one (YADE text x y z "
                      "r, CSV, or a LAMMPS data file); '' generates; relative to the scene file's "
                      "folder")
    format: str = param("auto", "text, lammps, or auto (a LAMMPS data file has an 'N atoms' "
                        "header line)", choices=FORMATS)
    columns: str = param("x y z r", "text files: what each column is (x, y, z, r radius, d "
                         "diameter, '-' ignored); without z every z is 0 (2D)")
    cut_to_outline: bool = param(False, "keep only the spheres wholly inside the specimen outline "
                                 "(YADE's predicate filter); else every centre must lie inside it")
    use_file_bonds: bool = param(False, "LAMMPS data files: bond the pairs of its Bonds section "
                                 "instead of the pairs within specimen.bond_range")
    max_overlap: float = param(0.01, "largest overlap of two unbonded spheres that interact, as a "
                               "fraction of the smaller radius (they would start with a contact "
                               "force)", lo=0, hi=1)

    def __post_init__(self):
        check(self, "import")
        self.column_index()

    def column_index(self) -> dict[str, int]:
        """{name: column} of the text columns (x, y, r or d; z if given)."""
        names = self.columns.replace(",", " ").split()
        bad = [n for n in names if n not in COLUMN_NAMES]
        if bad:
            raise ParameterError(f"import.columns = {self.columns!r}: unknown column {bad[0]!r} "
                                 f"(known: {' '.join(COLUMN_NAMES)})")
        named = [n for n in names if n != "-"]
        size = [n for n in named if n in "rd"]
        if len(set(named)) != len(named) or "x" not in named or "y" not in named or len(size) != 1:
            raise ParameterError(f"import.columns = {self.columns!r}: needs x, y, one of r or d, "
                                 "optionally z, each once")
        return {n: k for k, n in enumerate(names) if n != "-"}

    @property
    def n_columns(self) -> int:
        return len(self.columns.replace(",", " ").split())


@dataclass
class ImportedPacking(Packing):
    """Spheres read from ``path``: ``lines`` holds each sphere's line number in the file,
    ``bonds`` the file's bonds (zero-based, None: bond by range), ``sha256`` the file's hash."""

    lines: np.ndarray | None = None
    path: str = ""
    sha256: str = ""


def file_format(source: PackingSource, text: str) -> str:
    """'text' or 'lammps' (auto: a LAMMPS data file has a header line 'N atoms')."""
    if source.format != "auto":
        return source.format
    head = text.splitlines()[1:60]   # the first line of a data file is its title
    return "lammps" if any(_ATOMS_HEADER.match(ln.split("#", 1)[0]) for ln in head) else "text"


def read_packing(source: PackingSource, outline: Outline) -> ImportedPacking:
    """The spheres of ``source.file``, checked and (if asked) cut to ``outline``."""
    path = Path(source.file)
    if not path.is_file():
        raise ParameterError(f"import.file {str(path)!r} does not exist")
    raw = path.read_bytes()
    try:
        text = raw.decode()
    except UnicodeDecodeError:
        raise ParameterError(f"{path}: not a text file") from None
    fmt = file_format(source, text)
    if fmt == "text":
        if source.use_file_bonds:
            raise ParameterError(f"{path}: import.use_file_bonds needs a LAMMPS data file with a "
                                 "Bonds section (text files hold no bonds)")
        x, r, lines = read_text(path, text, source)
        bonds = None
    else:
        x, r, lines, bonds = read_lammps(path, text)
        if source.use_file_bonds and bonds is None:
            raise ParameterError(f"{path}: import.use_file_bonds is set but the file has no Bonds section")
        bonds = bonds if source.use_file_bonds else None
    _check_values(path, x, r, lines, outline.dimension)
    x, r, lines, bonds = _fit(path, x, r, lines, bonds, outline, source.cut_to_outline)
    _check_scale(path, r, lines, outline, source)
    return ImportedPacking(x, r, math.nan, 0, bonds=bonds, lines=lines, path=str(path),
                           sha256=hashlib.sha256(raw).hexdigest())


def _numbers(path, n, tokens) -> list[float]:
    try:
        return [float(t) for t in tokens]
    except ValueError:
        # the value itself is not echoed: the file may be one the user may not read (--set
        # import.file=/etc/shadow as root); its place and kind say enough
        k = next(k for k, t in enumerate(tokens) if not _is_number(t))
        raise ParameterError(f"{path}:{n}: value {k + 1} is text, not a number") from None


def _is_number(token: str) -> bool:
    try:
        float(token)
    except ValueError:
        return False
    return True


def read_text(path, text: str, source: PackingSource):
    """(positions (N,3), radii (N,), line numbers) of a text packing."""
    cols = source.column_index()
    width = source.n_columns
    rows, lines = [], []
    header = False
    for n, raw in enumerate(text.splitlines(), 1):
        body = raw.split("#", 1)[0].strip()
        if not body:
            continue
        tokens = _SEPARATORS.split(body)
        if not rows and not header and not all(_is_number(t) for t in tokens):
            _check_header(path, n, tokens, source)
            header = True   # one header only: a later word is an error
            continue
        values = _numbers(path, n, tokens)
        if len(values) != width:
            raise ParameterError(f"{path}:{n}: {len(values)} values, expected {width} "
                                 f"(import.columns = {source.columns!r})")
        rows.append(values)
        lines.append(n)
    if not rows:
        raise ParameterError(f"{path}: no spheres (one line 'x y z r' per sphere)")
    a = np.array(rows, dtype=float)
    x = np.zeros((len(a), 3))
    for k, name in enumerate("xyz"):
        if name in cols:
            x[:, k] = a[:, cols[name]]
    r = a[:, cols["r"]] if "r" in cols else 0.5 * a[:, cols["d"]]
    return x, r, np.array(lines, dtype=np.int64)


def _check_header(path, n, tokens, source: PackingSource) -> None:
    """A header that names the columns must name them as ``import.columns`` does."""
    names = [t.lower() for t in tokens]
    if all(t in COLUMN_NAMES for t in names) and names != source.columns.replace(",", " ").split():
        raise ParameterError(f"{path}:{n}: the header names the columns {' '.join(names)!r}, "
                             f"import.columns = {source.columns!r}")


def read_lammps(path, text: str):
    """(positions, radii, line numbers, bonds or None) of a LAMMPS data file (sphere or
    bpm/sphere), sorted by atom id."""
    lines = text.splitlines()
    header, sections = {}, {}
    current = None
    for n, raw in enumerate(lines[1:], 2):
        body, _, comment = raw.partition("#")
        body = body.strip()
        if not body:
            continue
        if body[0].isalpha():
            current = body
            sections[current] = {"line": n, "style": comment.strip(), "rows": []}
        elif current is None:
            words = body.split()
            header[" ".join(w for w in words if w[0].isalpha())] = (words, n)
        else:
            sections[current]["rows"].append((n, body.split()))
    if "Atoms" not in sections:
        raise ParameterError(f"{path}: a LAMMPS data file needs an Atoms section")
    x, r, atom_lines, ids = _atoms(path, sections["Atoms"], header)
    bonds = _bonds(path, sections["Bonds"], ids, header) if "Bonds" in sections else None
    return x, r, atom_lines, bonds


def _atoms(path, section, header):
    style = section["style"].split()[0] if section["style"] else None
    rows = section["rows"]
    if style is not None and style not in ATOM_STYLES:
        raise ParameterError(f"{path}:{section['line']}: the Atoms section names an atom style "
                             f"import does not read (it reads {' or '.join(ATOM_STYLES)})")
    if not rows:
        raise ParameterError(f"{path}:{section['line']}: the Atoms section is empty")
    if style is None:   # no style comment: the column count tells
        style = next((s for s, w in ATOM_STYLES.items() if len(rows[0][1]) in w), None)
    width = ATOM_STYLES.get(style, ())
    for n, words in rows:
        if len(words) not in width:
            raise ParameterError(f"{path}:{n}: {len(words)} values; atom style "
                                 f"{style or 'sphere or bpm/sphere'} has "
                                 f"{' or '.join(map(str, width or (7, 8, 10, 11)))}")
    a = np.array([_numbers(path, n, w) for n, w in rows], dtype=float)
    first = 2 if style == "sphere" else 3           # column of the diameter
    x = a[:, first + 2:first + 5].copy()
    if a.shape[1] > first + 5:                      # image flags: unwrap by the box lengths
        x += a[:, first + 5:first + 8] * _box_lengths(path, header)
    ids = a[:, 0].astype(np.int64)
    count = header.get("atoms")
    if count and int(count[0][0]) != len(ids):
        raise ParameterError(f"{path}:{count[1]}: {count[0][0]} atoms declared, the Atoms "
                             f"section has {len(ids)}")
    order = np.argsort(ids, kind="stable")
    dup = np.flatnonzero(np.diff(ids[order]) == 0)
    if dup.size:
        raise ParameterError(f"{path}:{rows[order[dup[0] + 1]][0]}: atom id {ids[order[dup[0]]]} "
                             "appears twice")
    lines = np.array([n for n, _ in rows], dtype=np.int64)
    return x[order], 0.5 * a[order, first], lines[order], ids[order]


def _box_lengths(path, header) -> np.ndarray:
    out = np.zeros(3)
    for k, key in enumerate(("xlo xhi", "ylo yhi", "zlo zhi")):
        if key not in header:
            raise ParameterError(f"{path}: image flags need the header line '{key}'")
        words, n = header[key]
        lo, hi = _numbers(path, n, words[:2])
        out[k] = hi - lo
    return out


def _bonds(path, section, ids, header) -> np.ndarray:
    """Bonds as zero-based indices into the id-sorted atoms."""
    rows = section["rows"]
    count = header.get("bonds")
    if count and int(count[0][0]) != len(rows):
        raise ParameterError(f"{path}:{count[1]}: {count[0][0]} bonds declared, the Bonds "
                             f"section has {len(rows)}")
    out = np.zeros((len(rows), 2), dtype=np.int64)
    for k, (n, words) in enumerate(rows):
        if len(words) != 4:
            raise ParameterError(f"{path}:{n}: a bond is 'id type atom1 atom2', got {len(words)} values")
        pair = np.array([int(v) for v in _numbers(path, n, words[2:])], dtype=np.int64)
        at = np.searchsorted(ids, pair)
        if np.any(at >= len(ids)) or np.any(ids[np.minimum(at, len(ids) - 1)] != pair):
            raise ParameterError(f"{path}:{n}: bond between atoms {pair[0]} and {pair[1]}: no such atom")
        if pair[0] == pair[1]:
            raise ParameterError(f"{path}:{n}: atom {pair[0]} bonded to itself")
        out[k] = np.sort(at)
    return out


def _check_values(path, x, r, lines, dimension: int) -> None:
    bad = np.flatnonzero(~np.all(np.isfinite(x), axis=1) | ~np.isfinite(r))
    if bad.size:
        raise ParameterError(f"{path}:{lines[bad[0]]}: not a finite number (NaN or inf)")
    bad = np.flatnonzero(r <= 0)
    if bad.size:
        raise ParameterError(f"{path}:{lines[bad[0]]}: radius {float(r[bad[0]])!r} m must be positive")
    bad = np.flatnonzero(x[:, 2] != 0) if dimension == 2 else np.zeros(0, int)
    if bad.size:
        raise ParameterError(f"{path}:{lines[bad[0]]}: z = {float(x[bad[0], 2])!r} m, but a 2D specimen "
                             "(specimen.dimension = 2) needs every z = 0")


def _check_scale(path, r, lines, outline: Outline, source: PackingSource) -> None:
    """The largest sphere must not be so small against the outline that LAMMPS' neighbour bins
    (about one per largest radius along every axis) cannot be made (``MAX_BINS``)."""
    k = int(np.argmax(r))
    sizes = [outline.width, outline.height] + ([outline.depth] if outline.dimension == 3 else [])
    bins = math.prod(max(1.0, s / float(r[k])) for s in sizes)
    if not bins <= MAX_BINS:
        raise ParameterError(
            f"{path}:{lines[k]}: the largest radius {float(r[k]):.3g} m is too small for the "
            f"{' x '.join(f'{s:g}' for s in sizes)} m specimen (about {bins:.3g} LAMMPS neighbour "
            f"bins, at most {MAX_BINS:.0e}): check the radius column (import.columns = "
            f"{source.columns!r}; r is the radius, d the diameter) and the units (SI: m)")


def _fit(path, x, r, lines, bonds, outline: Outline, cut: bool):
    """Cut to the outline (spheres wholly inside), or require every centre inside it."""
    if cut:
        keep = outline.contains(x, r)
        if not keep.any():
            raise ParameterError(f"{path}: no sphere lies wholly inside the specimen outline "
                                 f"({outline.width} x {outline.height} m from the origin)")
        index = np.cumsum(keep) - 1
        if bonds is not None:
            bonds = index[bonds[keep[bonds].all(axis=1)]]
        return x[keep], r[keep], lines[keep], bonds
    out = np.flatnonzero(~outline.contains(x))
    if out.size:
        raise ParameterError(f"{path}:{lines[out[0]]}: the centre {x[out[0]].tolist()} m lies "
                             f"outside the specimen outline ({outline.shape}, {outline.width} x "
                             f"{outline.height} m from the origin); set import.cut_to_outline")
    return x, r, lines, bonds


def check_overlaps(pk: ImportedPacking, radii, bonds, role, max_overlap: float) -> None:
    """Refuse what would not start stress-free: unbonded interacting spheres (not two grains of
    one plate, which never interact) overlapping by more than ``max_overlap`` x R_min, and any
    pair where a centre lies inside the other sphere (a duplicated line)."""
    from scipy.spatial import cKDTree

    x = pk.positions
    pairs = cKDTree(x).query_pairs(2.0 * float(radii.max()), output_type="ndarray")
    if pairs.size == 0:
        return
    pairs = np.sort(pairs, axis=1)
    i, j = pairs[:, 0], pairs[:, 1]
    d = np.linalg.norm(x[i] - x[j], axis=1)
    overlap = (radii[i] + radii[j] - d) / np.minimum(radii[i], radii[j])
    nested = d <= np.maximum(radii[i], radii[j])
    bonded = np.isin(i * len(x) + j, np.sort(bonds, axis=1) @ np.array([len(x), 1]))
    same_plate = (role[i] == role[j]) & (role[i] > 0)
    loose = ~bonded & ~same_plate & (overlap > max_overlap)
    where = lambda k: f"{pk.path}:{pk.lines[i[k]]} and line {pk.lines[j[k]]}: "
    if nested.any():
        k = int(np.argmax(nested))
        raise ParameterError(where(k) + "one centre lies inside the other sphere (a duplicated line?)")
    if loose.any():
        k = int(np.argmax(loose))
        raise ParameterError(where(k) + f"the spheres overlap by {overlap[k]:.3g} of the smaller "
                             f"radius without a bond (import.max_overlap = {max_overlap:g}): they "
                             "would start with a contact force")
