"""What a run records and how often (``[output]`` of a scene file); SI units."""
from __future__ import annotations

from dataclasses import dataclass

from ..params import check, param

LONG_RUN = 1_000_000   # planned steps above which a run writes checkpoints by default
STRESS_AREAS = ("neck", "end")   # output.stress_area
STRAIN_LENGTHS = ("between_plates", "height")   # output.strain_length


@dataclass(frozen=True)
class RunOutput:
    """What a run records and how often (SI units)."""

    every: int | None = param(None, "steps between outputs (default: about 400 over a compression run, 4000 over a tension run, whose brittle failure takes about a thousand steps)", lo=1)
    snapshots: tuple[float, ...] = param((), "strains (magnitudes) at which full snapshots are stored", lo=0)
    dump_every: int = param(0, "also write a LAMMPS dump (dump.lammpstrj for MDAnalysis/OVITO; "
                            "pair/cluster scenes: forces.dump) every N steps (0: none)", lo=0)
    fluctuation_window: int = param(0, "steps k after each snapshot at which the grains' positions "
                                    "are stored too (x_window: displacement fluctuations and "
                                    "vortices, lmpdem analyze; the paper's k = 1000); 0: none", lo=0)
    progress: bool = param(True, "progress bar on stderr")
    checkpoint_every: int | None = param(None, "steps between checkpoints (LAMMPS restart files "
                                         "for `lmpdem run --resume`; rounded up to a multiple of "
                                         "output.every); default: a tenth of runs of more than "
                                         f"{LONG_RUN:.0e} planned steps, none for shorter ones; 0: none",
                                         lo=0)
    stress_area: str = param("neck", "the section the stress is taken over: neck (the narrowest, "
                             "default) or end (the end width D: the paper's 'vertical normal stress "
                             "along the top edge' of its dog-bones); the same for a prism; the "
                             "summary gives the peak over both", choices=STRESS_AREAS)
    strain_length: str = param("between_plates", "the length the strain is taken over (and the "
                               "strain rate of): between_plates (height - 2 x plate thickness, the "
                               "concrete the plates grip, default) or height (the specimen's whole "
                               "height H)", choices=STRAIN_LENGTHS)
    depth_2d: float | None = param(None, "2D stress depth: stress = force / (width x depth_2d); "
                                   "default d50 (docs/conventions.md)", "m", lo=0, lo_open=True)

    def __post_init__(self):
        check(self, "output")
