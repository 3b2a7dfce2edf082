"""``confined``: confined (triaxial) compression of a prism between frictionless platens on every
face.  The axial platens are the wall apparatus' (``platens``: fix lmpdem/platen, K_n = 2 E_c R,
no glue); the lateral ones, at x = 0 and x = W (3D also y = 0 and y = t), are the same fix in its
servo mode: each moves by SERVO_GAIN x (its force - sigma_3 A) / (the stiffness of the grains
touching it) per step, as YADE's TriaxialStressController moves its walls, with A its face's
current area (the other platens' spans: 2D the gauge height x depth_2d).  The protocol
(``run.protocol.Confined``) first applies sigma_3 on every face, the top platen servoed too
(``pressure``), until every servo platen has settled (``settled``), then drives the top platen at
the loading speed (``operations``) while the lateral ones hold sigma_3.  Every platen's work and
stored energy join the balance (``work``, ``energies``); ``stresses`` reads sigma_1, sigma_3 and
the specimen's size from the platens' positions.  At plates.confinement = 0 the lateral platens
only give way to grains that push them (none pushes back): their positions then follow the
specimen's widest extent (a grain thrown out at a break moves them for good), not its mean
width, so the unconfined volumetric strain is the grains' (``LateralStrain``).  Compression
only.  SI units.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..engine import ids
from ..engine.commands import num
from ..engine.operations import Operation
from ..errors import ParameterError
from .base import ROLES, Apparatus
from .platens import Platens

#: a servo platen's correction per step as a fraction of (force error) / (stiffness of the grains
#: touching it), YADE's TriaxialStressController.wallDamping (0.25 there: our platen also moves
#: with the grains it touches, so the correction only cancels the error; 0.25, 0.5 and 1 held
#: sigma_3 within 0.4 % over the small 2D prism's run at 1 /s)
SERVO_GAIN = 0.5
#: a servo platen's correction (and its approach while nothing touches it) moves it at most at
#: this many times the loading's strain rate over its span: the pressure comes on without a blow
SERVO_RATE = 10.0
#: the confining pressure is applied once every servo platen's force is within this fraction of
#: its target and it moves at less than SETTLED_SPEED x the loading's strain rate over its span
SETTLED_ERROR = 0.005
SETTLED_SPEED = 0.1

_V = ids.PLATEN_VECTOR


@dataclass(frozen=True)
class PlatenMode(Operation):
    """A platen fix's mode during a stage: ``fix_modify`` of fix ``fix`` with ``mode`` (``servo
    ...`` or ``velocity V``).  Never released: the next stage's of the same name replaces it, and
    a run resumed in a stage says its mode again (the fix is defined in its first mode)."""

    fix: str = ""
    mode: str = ""

    def commands(self, fix_id, step0):
        return [f"fix_modify {self.fix} {self.mode}"]

    def release(self, fix_id):
        return []


@dataclass(frozen=True)
class Face:
    """A lateral platen: its fix, axis (0: x, 1: y), side and position [m]."""

    fix: str
    axis: int
    side: str
    position: float


class ConfinedPlatens(Platens):
    name = "confined"
    description = ("frictionless platens on every face, the lateral ones servo-controlled at "
                   "plates.confinement (confined/triaxial compression)")
    frictional = False
    confining = True
    yade = Apparatus.yade   # YADE's triaxial cell is not exported: export-yade refuses it

    def check_outline(self, outline):
        if outline.shape != "prism":
            raise ParameterError(f"plates.model = 'confined' needs specimen.shape = 'prism' (flat sides "
                                 f"for its lateral platens), got {outline.shape!r}")

    def mount(self, outline, depth_2d):
        super().mount(outline, depth_2d)
        self.outline, self.depth_2d = outline, depth_2d

    def faces(self) -> list[Face]:
        o, w = self.outline, ids.WALL_FIXES
        out = [Face(w["left"], 0, "lower", 0.0), Face(w["right"], 0, "upper", o.width)]
        if o.dimension == 3:
            out += [Face(w["front"], 1, "lower", 0.0), Face(w["back"], 1, "upper", o.depth)]
        return out

    def _span(self, axis: int | None) -> str:
        """The current span [m] across ``axis`` (None: the axial height), as a LAMMPS formula."""
        o, f = self.outline, ids.WALL_FIXES
        lo, hi, size = {None: (ids.PLATE_FIXES["bottom"], ids.PLATE_FIXES["top"], o.height),
                        0: (f["left"], f["right"], o.width), 1: (f["front"], f["back"], o.depth)}[axis]
        return f"({size!r}+{_V.ref(hi, 'displacement')}-{_V.ref(lo, 'displacement')})"

    def _areas(self) -> dict[str, str]:
        """The faces' current areas [m^2] as LAMMPS formulas, by ``ids.FACE_AREAS`` key."""
        depth = self._span(1) if self.outline.dimension == 3 else repr(float(self.depth_2d))
        out = {"x": f"{self._span(None)}*{depth}", "axial": f"{self._span(0)}*{depth}"}
        if self.outline.dimension == 3:
            out["y"] = f"{self._span(None)}*{self._span(0)}"
        return out

    def _vmax(self, velocity: float, axis: int | None) -> float:
        o = self.outline
        span = {None: o.height, 0: o.width, 1: o.depth}[axis]
        return SERVO_RATE * abs(velocity) * span / o.height

    def _servo(self, area: str, vmax: float) -> str:
        return f"servo {num(self.confinement)} v_{ids.FACE_AREAS[area]} {SERVO_GAIN!r} {num(vmax)}"

    def fixes(self, axis, height, velocity, wall_moduli):
        moduli = " ".join(num(e) for e, _ in wall_moduli)
        out = super().fixes(axis, height, velocity, wall_moduli)
        out += [f"variable {ids.FACE_AREAS[k]} equal {v}" for k, v in self._areas().items()]
        for f in self.faces():
            servo = self._servo("xy"[f.axis], self._vmax(velocity, f.axis))
            out.append(f"fix {f.fix} specimen lmpdem/platen {'xy'[f.axis]} {f.side} {num(f.position)} 0.0 "
                       f"{moduli} {servo}")
        return out

    def operations(self, velocity, axis, dimension, damping, adaptive_velocity=None):
        return {ids.TOP_MODE: PlatenMode(ROLES[0], ids.PLATE_FIXES["top"], f"velocity {num(velocity)}")}

    def pressure(self, velocity: float) -> dict:
        """The operations of the stage that applies the confining pressure: the top platen
        servoed at sigma_3 too (the bottom one stays)."""
        return {ids.TOP_MODE: PlatenMode(ROLES[0], ids.PLATE_FIXES["top"],
                                         self._servo("axial", self._vmax(velocity, None)))}

    def settled(self, velocity: float) -> str:
        """The LAMMPS formula true once every servo platen holds its target (``SETTLED_*``)."""
        servos = [(f.fix, self._vmax(velocity, f.axis)) for f in self.faces()]
        servos.append((ids.PLATE_FIXES["top"], self._vmax(velocity, None)))
        rules = []
        for fid, vmax in servos:
            force, target, speed = (_V.ref(fid, k) for k in ("force", "target", "velocity"))
            rules.append(f"(abs({force}-{target})<={SETTLED_ERROR!r}*abs({target}))"
                         f"&&(abs({speed})<={SETTLED_SPEED * vmax / SERVO_RATE!r})")
        return "&&".join(rules)

    def wall_springs(self, axis, height, positions, radii, moduli):
        touch, k, _ = super().wall_springs(axis, height, positions, radii, moduli)
        x, r = np.asarray(positions), np.asarray(radii)
        idx, ks, axes = [touch], [k], [np.full(len(touch), axis)]
        for f in self.faces():
            on = np.flatnonzero(x[:, f.axis] - r <= f.position if f.side == "lower" else
                                x[:, f.axis] + r >= f.position)
            idx.append(on)
            ks.append(2.0 * np.asarray(moduli)[on] * r[on])
            axes.append(np.full(len(on), f.axis))
        return np.concatenate(idx), np.concatenate(ks), np.concatenate(axes)

    def _fixes(self) -> list[str]:
        return list(ids.PLATE_FIXES.values()) + [f.fix for f in self.faces()]

    def work(self, engine):
        return sum(engine.fix_scalar(fid) for fid in self._fixes())

    def energies(self, engine, damping):
        n = _V.upto("wall_energy")
        return {"E_wall": sum(float(engine.fix_vector(fid, n)[-1]) for fid in self._fixes())}

    def impulses(self, engine) -> dict[str, float]:
        """The time integral of each platen's force [N s], by fix."""
        n = _V.upto("impulse")
        return {fid: float(engine.fix_vector(fid, n)[-1]) for fid in self._fixes()}

    def stresses(self, engine, pushes: dict | None = None) -> dict[str, float]:
        """sigma_1 (the axial platens' mean push over the current section) and sigma_3 (the
        lateral platens' mean push over their current faces) [Pa, compression positive], and
        the specimen's size from the platens' positions: axial, lateral and volumetric strain
        (tension positive, from the start).  ``pushes``: each platen's push [N] by fix (default:
        the forces now)."""
        o, n = self.outline, _V.upto("displacement")
        at = {fid: engine.fix_vector(fid, n) for fid in self._fixes()}
        u = {fid: float(v[_V.index("displacement")]) for fid, v in at.items()}
        push = pushes or {fid: abs(float(v[_V.index("force")])) for fid, v in at.items()}
        top, bottom = ids.PLATE_FIXES["top"], ids.PLATE_FIXES["bottom"]
        spans = {None: o.height + u[top] - u[bottom]}
        for a, (lo, hi) in enumerate(zip(self.faces()[::2], self.faces()[1::2])):   # (left, right), (front, back)
            spans[a] = {0: o.width, 1: o.depth}[a] + u[hi.fix] - u[lo.fix]
        depth = spans.get(1, self.depth_2d)
        faces = {0: spans[None] * depth, 1: spans[None] * spans[0]}
        sigma_3 = np.mean([push[f.fix] / faces[f.axis] for f in self.faces()])
        size0 = o.height * o.width * (o.depth if o.dimension == 3 else 1.0)
        size = spans[None] * spans[0] * (spans[1] if o.dimension == 3 else 1.0)
        return {"sigma_1": 0.5 * (push[top] + push[bottom]) / (spans[0] * depth), "sigma_3": float(sigma_3),
                "axial_strain_walls": spans[None] / o.height - 1.0,
                "lateral_strain_walls": spans[0] / o.width - 1.0,
                "volumetric_strain_walls": size / size0 - 1.0}
