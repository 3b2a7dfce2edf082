"""A results file's snapshots as frames in the specimen's plane, for the micro-level analyses.

``load(path)`` reads a results file (read-only) into a ``Record``: its attributes, series, breaks
and one ``Frame`` per snapshot.  A frame holds the in-plane coordinates (width axis x, loading
axis: y in 2D, z in 3D), radii, roles, orientations and the bond and contact lists as index
pairs into the frame's rows.  SI units.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import ParameterError
from ..run.reader import read

SNAPSHOT_HINT = "output.snapshots = [0.0, ...] (strain magnitudes)"
WINDOW_HINT = "output.fluctuation_window = 1000 (steps)"


@dataclass
class Frame:
    """One snapshot: ``x`` (N, 2) in-plane positions [m] (width axis, loading axis), ``depth``
    (N,) the third coordinate in 3D (None in 2D), ``radius`` [m], ``ids``, ``role`` (0 specimen,
    1 bottom plate, 2 top plate), ``quat`` (N, 4) or None, ``x_window`` (N, 2) the positions
    ``window_steps`` later (None without ``output.fluctuation_window``), ``pairs``: name
    ("bonds": intact and sliding, "intact": intact only, "contacts") -> (index pairs (M, 2), F_n
    (M,) [N], compression positive)."""

    step: int
    time: float
    strain: float
    stress: float
    ids: np.ndarray
    x: np.ndarray
    radius: np.ndarray
    role: np.ndarray
    depth: np.ndarray | None = None
    quat: np.ndarray | None = None
    x_window: np.ndarray | None = None
    window_steps: int = 0
    window_strain: float = float("nan")
    pairs: dict = field(default_factory=dict)

    @property
    def specimen(self) -> np.ndarray:
        """Mask of the specimen's grains (no plate grains)."""
        return self.role == 0

    def index(self, ids) -> np.ndarray:
        """Rows of atom ``ids`` (the frame's ids are sorted)."""
        return np.searchsorted(self.ids, np.asarray(ids))

    def interactions(self, names=("bonds", "contacts")) -> np.ndarray:
        """Number of bonds and contacts (or only those of ``names``) of every grain (N,)."""
        pairs = [self.pairs[k][0] for k in names if k in self.pairs]
        flat = np.concatenate([p.ravel() for p in pairs]) if pairs else np.zeros(0, int)
        return np.bincount(flat, minlength=len(self.ids))

    def all_pairs(self) -> tuple[np.ndarray, np.ndarray]:
        """Bonds and contacts together: index pairs (M, 2) and F_n (M,)."""
        got = [self.pairs[k] for k in ("bonds", "contacts") if k in self.pairs]
        if not got:
            return np.zeros((0, 2), int), np.zeros(0)
        return np.vstack([p for p, _ in got]), np.concatenate([f for _, f in got])


@dataclass
class Record:
    """A results file for the analyses: attributes, series, breaks, frames (one per snapshot)."""

    path: str
    attrs: dict
    series: dict
    breaks: np.ndarray
    frames: list
    dimension: int
    d50: float
    d_min: float

    @property
    def axes(self) -> tuple[int, int]:
        """Columns of (width axis, loading axis) in a 3-vector."""
        return plane_axes(self.dimension)

    @property
    def reference(self) -> Frame:
        """The frame displacements and changes are measured from: the least strained."""
        return min(self.frames, key=lambda f: abs(f.strain))

    def frame_at(self, strain: float, tol: float | None = None) -> Frame:
        """The frame whose strain magnitude is nearest ``abs(strain)``; ParameterError naming
        ``output.snapshots`` if none lies within ``tol`` (default 10 % of it, at least 1e-5)."""
        target = abs(float(strain))
        tol = max(0.1 * target, 1e-5) if tol is None else tol
        best = min(self.frames, key=lambda f: abs(abs(f.strain) - target))
        if abs(abs(best.strain) - target) > tol:
            have = ", ".join(f"{abs(f.strain):.4g}" for f in self.frames)
            raise ParameterError(f"{self.path} has no snapshot near strain {target:g} (it has "
                                 f"{have}): run it with {target:g} in output.snapshots")
        return best

    def breaks_until(self, step: int) -> np.ndarray:
        """Breaks up to and including ``step``."""
        return self.breaks[self.breaks["step"] <= step] if len(self.breaks) else self.breaks

    def break_points(self, breaks: np.ndarray) -> np.ndarray:
        """In-plane contact points (K, 2) [m] of ``breaks``."""
        cols = "xyz"
        return np.column_stack([breaks[cols[a]] for a in self.axes]) if len(breaks) else np.zeros((0, 2))

    def windowed(self) -> list:
        """The frames that carry window positions (``output.fluctuation_window``)."""
        return [f for f in self.frames if f.x_window is not None]


def plane_axes(dimension: int) -> tuple[int, int]:
    """(width axis, loading axis): x and y in 2D, x and z in 3D."""
    return (0, 1) if int(dimension) == 2 else (0, 2)


def load(path) -> Record:
    """Read results file ``path`` (never written to) for the analyses; ParameterError naming
    ``output.snapshots`` if it holds no snapshot.  d50 and d_min come from the scene's grading;
    a run made through the API records none: then the median and the smallest diameter of the
    specimen's grains (by number; close to the grading's d50, not equal to it)."""
    r = read(path).require(path, "analyze")
    if not r.snapshots:
        raise ParameterError(f"{path} holds no snapshots: the micro-level analysis needs them; "
                             f"run it with {SNAPSHOT_HINT}")
    dim = int(r.attrs.get("dimension", 2))
    grading = r.attrs.get("scene", {}).get("grading", {}) if isinstance(r.attrs.get("scene"), dict) else {}
    snaps = list(r.snapshots)   # each read from the file once
    d = 2 * snaps[0]["radius"][snaps[0]["role"] == 0]
    d50 = float(grading.get("d50", np.median(d)))
    d_min = float(grading.get("d_min", d.min()))
    frames = [frame(s, dim) for s in snaps]
    return Record(str(path), r.attrs, r.series, r.breaks, frames, dim, d50, d_min)


def frame(snap: dict, dimension: int) -> Frame:
    """A ``Frame`` from one snapshot of ``run.reader.read``."""
    a, b = plane_axes(dimension)
    ids = snap["id"]
    order = np.argsort(ids)
    ids = ids[order]
    x3 = snap["x"][order]
    at = snap["attrs"]
    out = Frame(step=int(at["step"]), time=float(at["time"]), strain=float(at["strain"]),
                stress=float(at["stress"]), ids=ids, x=x3[:, [a, b]], radius=snap["radius"][order],
                role=snap["role"][order].astype(int),
                depth=None if dimension == 2 else x3[:, 1],
                quat=snap["quat"][order] if "quat" in snap else None)
    if "x_window" in snap:
        out.x_window = snap["x_window"][order][:, [a, b]]
        out.window_steps = int(at["window_step"]) - out.step
        out.window_strain = float(at["window_strain"])
    for name, force in (("bonds", "bond_force"), ("contacts", "contact_force")):
        if name in snap and force in snap:
            out.pairs[name] = (np.searchsorted(ids, snap[name]), snap[force][:, 0])
    if "bonds" in out.pairs and "bond_state" in snap:
        intact = snap["bond_state"] == 1
        out.pairs["intact"] = (out.pairs["bonds"][0][intact], out.pairs["bonds"][1][intact])
    return out


def displacement(frame: Frame, reference: Frame) -> np.ndarray:
    """In-plane displacement (N, 2) [m] of every grain from ``reference`` to ``frame``."""
    if not np.array_equal(frame.ids, reference.ids):
        raise ParameterError("the two snapshots hold different grains")
    return frame.x - reference.x


def window_displacement(frame: Frame) -> np.ndarray:
    """Displacement (N, 2) [m] of every grain over the frame's window of k steps; ParameterError
    naming ``output.fluctuation_window`` if the snapshot has none."""
    if frame.x_window is None:
        raise ParameterError(f"the snapshot at strain {abs(frame.strain):g} holds no window "
                             f"positions: run with {WINDOW_HINT}")
    return frame.x_window - frame.x
