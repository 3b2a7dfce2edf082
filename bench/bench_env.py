"""The environment of every benchmark process (lmpdem or lmp): the repository's packing cache
(out/cache: a packing is made once and shared by the parts) and one OpenMP thread (a run per
core)."""
import os
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SETTINGS = {"LMPDEM_CACHE": str(ROOT / "out" / "cache"), "OMP_NUM_THREADS": "1"}
ENV = dict(os.environ, **SETTINGS)
