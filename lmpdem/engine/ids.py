"""Every LAMMPS id lmpdem defines (fixes, computes, variables, groups, dumps), named once.

The code that writes a command and the code that reads its result both take the id from here,
so renaming one cannot leave the other behind (tests/test_structure.py refuses an ``lmpdem_``
id written as a literal anywhere else but in ``bondcheck``, which an exported deck runs without
the package and which names its own two computes).  A fix's global vector is indexed from 1 in LAMMPS
input (``f_ID[k]``) and from 0 in Python: ``Vector`` is the one place that translates.
"""
from __future__ import annotations

from dataclasses import dataclass

# the run loop: time integration, damping, the engine's own helpers
MOBILE = "lmpdem_mobile"            # group: the grains time integration moves
NVE = "lmpdem_nve"
ENFORCE_2D = "lmpdem_2d"
DAMP = "lmpdem_damp"                # fix lmpdem/damping; scalar: its dissipation
BARRIER = "lmpdem_barrier"
GATHER = "lmpdem_gather_"           # prefix of the files a gathered local array goes through

# the laws (engine.laws)
BOND_TALLY = "lmpdem_bond_tally"         # compute lmpdem/bond
CONTACT_TALLY = "lmpdem_contact_tally"   # compute lmpdem/contact
SNAP_BONDS = ("lmpdem_snap_bond", "lmpdem_snap_bprop")
SNAP_CONTACTS = "lmpdem_snap_contact"
GRANULAR_PAIRS = "lmpdem_gpairs"
GRANULAR_TYPES = "lmpdem_gtypes"
BPM_BUILTIN = "lmpdem_bpm_builtin"       # index variable: an exported deck's BPM criterion switch

# energies
KE = "lmpdem_ke"                    # compute ke
EROT = "lmpdem_erot"                # compute reduce of the rotational energy
EROT_OMEGA = "lmpdem_erot_w"        # compute property/atom omegax omegay omegaz
EROT_ATOM = "lmpdem_erot_a"         # atom variable: each grain's rotational energy

# the apparatus: plates and platens
PLATE_FIXES = {"bottom": "lmpdem_plate_bottom", "top": "lmpdem_plate_top"}
ADAPT = "lmpdem_adapt"              # fix lmpdem/adaptive; scalar: the top plate's speed
ADAPT_VELOCITY = "lmpdem_vtop"      # variable of that speed
# confined compression (apparatus.confined): the servo-controlled lateral platens, the
# variables of the faces' current areas, the operation that switches the top platen's mode
WALL_FIXES = {"left": "lmpdem_wall_left", "right": "lmpdem_wall_right",
              "front": "lmpdem_wall_front", "back": "lmpdem_wall_back"}
FACE_AREAS = {"x": "lmpdem_area_x", "y": "lmpdem_area_y", "axial": "lmpdem_area_axial"}
TOP_MODE = "lmpdem_top_mode"

# observables
PEAKS = "lmpdem_peaks"              # fix lmpdem/peaks
STRESS_NOW = "lmpdem_stress_now"    # variable: the stress of the current step
STRAIN_NOW = "lmpdem_strain_now"    # variable: the strain of the current step
EDGE_GROUPS = ("lmpdem_edge_lo", "lmpdem_edge_hi")
MOUTH_GROUPS = ("lmpdem_mouth_lo", "lmpdem_mouth_hi")   # a notched beam's crack mouth

# reporters
STOP = "lmpdem_stop"                # fix lmpdem/peakstop
STOP_STRESS = "lmpdem_stress"       # the stress the stop rule watches (armed after a break)
HALT = "lmpdem_halt"
FINAL_STRAIN = "lmpdem_final_strain"
STRAIN_REACHED = "lmpdem_strain_reached"
DUMP = "lmpdem_dump"
DUMP_QUAT = "lmpdem_dump_quat"
KE_NONAFFINE = "lmpdem_ke_nonaffine"
KE_SPECIMEN = "lmpdem_ke_specimen"
KINETIC_RATIO = "lmpdem_kinetic_ratio"

# the packing's settling
OUTLINE = "lmpdem_outline"          # region of the specimen's outline
WALLS = "lmpdem_walls"
DRAG = "lmpdem_drag"
FORCE_RESULTANT = "lmpdem_fres"
PAIRS = "lmpdem_pairs"
FORCE_CONTACT = "lmpdem_fcontact"

# test scenes (pairs and clusters)
FORCES_DUMP = "lmpdem_forces"


@dataclass(frozen=True)
class Vector:
    """The names of a fix's global vector, in order: ``ref`` is the input-deck reference
    (1-based), ``index`` the position in the array the Engine returns (0-based)."""

    names: tuple[str, ...]

    def index(self, name: str) -> int:
        return self.names.index(name)

    def ref(self, fix_id: str, name: str) -> str:
        return f"f_{fix_id}[{self.index(name) + 1}]"

    def upto(self, name: str) -> int:
        """How many elements to read to get ``name`` (a fix may define fewer than ``names``)."""
        return self.index(name) + 1


#: fix lmpdem/work (grain plates) and lmpdem/platen (walls; its fifth: the platen's elastic energy)
PLATE_VECTOR = Vector(("work", "force", "velocity", "displacement", "wall_energy"))
#: fix lmpdem/damping (J): translational, rotational and the dissipation as YADE books it
DAMP_VECTOR = Vector(("translational", "rotational", "yade"))
#: fix lmpdem/peaks
PEAKS_VECTOR = Vector(("peak", "peak_step", "first_peak", "first_peak_step"))


def tally(fix_id: str) -> str:
    """The damping fix of a driven role's operation ``fix_id`` (its dissipation)."""
    return f"{fix_id}_damp"

#: fix lmpdem/platen's whole vector: PLATE_VECTOR, the touching grains, the tangential elastic
#: energy and frictional dissipation (J) of plates.friction, the grains' force on the platen
#: along x, y, z (N; 0 along its axis), the servo's target force (N, in the sign of the force),
#: the time integral of the force (N s)
PLATEN_VECTOR = Vector(PLATE_VECTOR.names + ("touching", "shear_energy", "friction", "lateral_x",
                                             "lateral_y", "lateral_z", "target", "impulse"))


# cyclic loading (run.protocol.Cyclic, run.reporters.StageEnd)
CYCLE_HALT = "lmpdem_cycle_halt"    # fix halt (an operation of each stage of a cyclic program)
CYCLE_END = "lmpdem_cycle_end"      # variable: the stage's target is reached (and the gate open)
CYCLE_GATE = "lmpdem_cycle_gate"    # variable: 0 at a checkpoint's steps (no stage ends there)
