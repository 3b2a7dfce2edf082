"""Writes tests/data/reference_curves.npz: the stress-strain curves (and energies, lateral
strain) and break logs of a small 2D and a small 3D compression, the reference that
tests/run/test_reference_runs.py holds every later version to, bit for bit.  Rerun this only
when a change of the dynamics is intended, and say so in the commit message.

The runs start from packings frozen in tests/data/reference_<case>.txt (x y z r, exact), not
from a packing generated at test time, so that the reference holds the dynamics alone: a
generated packing follows the last bits of the math behind the grading and the masses, which
NumPy's kernels compute differently on different CPUs (docs/reliability.md, "The same bits on
every CPU"; lmpdem.portable and tests/test_portable.py keep packings the same everywhere).

    .venv/bin/python tests/data/make_reference.py [--freeze]   (--freeze: new packings first)
"""
import os
import sys
import tempfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
os.environ["LMPDEM_CACHE"] = tempfile.mkdtemp()

from helpers import small_spec  # noqa: E402
from lmpdem import Numerics, RunOutput, UniaxialLoading, UniaxialTest, build_specimen, read_results  # noqa: E402
from lmpdem.io.packing_files import export_packing  # noqa: E402
from lmpdem.specimen.imported import PackingSource  # noqa: E402

CASES = {"c2d": (2, 0.012), "c3d": (3, 0.004)}
KEYS = ("step", "strain", "stress", "W", "E_elastic", "D_damping", "balance_error", "lateral_strain")


def packing_file(name) -> Path:
    return HERE / f"reference_{name}.txt"


def run_case(name, workdir):
    dim, strain = CASES[name]
    sp = build_specimen(small_spec("compression", dimension=dim,
                                   source=PackingSource(file=str(packing_file(name)))))
    test = UniaxialTest(sp, UniaxialLoading("compression", 1.0, strain, 0.5), Numerics(damping=0.08),
                        RunOutput(progress=False, every=200))
    path = Path(workdir) / f"{name}.h5"
    test.run(path)
    return read_results(path)


if __name__ == "__main__":
    if "--freeze" in sys.argv:
        for name, (dim, _) in CASES.items():
            export_packing(build_specimen(small_spec("compression", dimension=dim)), packing_file(name), "text")
    out = {}
    with tempfile.TemporaryDirectory() as wd:
        for name in CASES:
            r = run_case(name, wd)
            out.update({f"{name}_{k}": r.series[k] for k in KEYS})
            out[f"{name}_breaks"] = r.breaks
    np.savez_compressed(HERE / "reference_curves.npz", **out)
