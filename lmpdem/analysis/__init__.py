"""Figures and micro-level analyses of results files (docs/analysis.md).

Functions on plain arrays (SI units): ``void_ratio``, ``local_void_ratio``,
``rotation_angle``, ``displacement_fluctuations``, ``vortices``, ``force_chains``,
``crack_faces``, ``damage_zone_width``, ``localization_width``; readers of a results file's
snapshots (``load``) and MDAnalysis universes (``snapshot_universe``, ``dump_universe``);
``analyze``: all of them into figures and numbers (``lmpdem analyze``).
"""
from .damage import crack_faces, damage_zone_width, damaged
from .fluctuations import affine_part, displacement_fluctuations, vortices
from .forces import chain_series, extremes, force_chains, network
from .localization import cell_profile, crack_sections, grain_profile, localization_width
from .readers import Frame, Record, load
from .report import analyze
from .rotations import rotation_angle, rotation_series
from .universe import dump_universe, snapshot_universe
from .voids import local_void_ratio, rasterise, void_ratio

__all__ = ["Frame", "Record", "affine_part", "analyze", "cell_profile", "chain_series",
           "crack_faces", "crack_sections", "damage_zone_width", "damaged",
           "displacement_fluctuations", "dump_universe", "extremes", "force_chains", "grain_profile", "load",
           "local_void_ratio", "localization_width", "network", "rasterise", "rotation_angle",
           "rotation_series", "snapshot_universe", "vortices", "void_ratio"]
