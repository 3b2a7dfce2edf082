"""Writes tests/data/renovation_reference.npz: the stress-strain curves (and energies, lateral
strain) and break logs of a small 2D and a small 3D compression, the reference that
tests/run/test_reference_runs.py holds every later version to, bit for bit.  Rerun this only
when a change of the dynamics is intended, and say so in the commit.

The runs start from packings frozen in tests/data/reference_<case>.txt (x y z r, exact), not
from a packing generated at test time: the first reference, written on an Intel Xeon before the
architecture renovation (issue 10), failed on an AMD EPYC (no AVX-512) with the code unchanged,
its first difference at step 0 of the run, so in the generated packing (suspected, not
confirmed: NumPy's vectorised power/exp/log, which the grading uses, differ in the last bits
between CPU feature levels).  That was confirmed on 2026-12-21 on an AMD EPYC with AVX-512,
where this reference (written by main at 4a1b548 from those files, on an EPYC without AVX-512)
failed as well and passed with NumPy's AVX-512 kernels switched off
(NPY_DISABLE_CPU_FEATURES="X86_V4 AVX512_ICL"): the masses, r**3 through NumPy's power, differed
in the last bit.  They now go through lmpdem.portable (the C library's pow, what NumPy uses
without AVX-512), and the reference passes on both CPUs unchanged.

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
from lmpdem import Model, RunOutput, UniaxialLoading, UniaxialTest, build_specimen, read_results  # noqa: E402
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
    test = UniaxialTest(sp, UniaxialLoading("compression", 1.0, strain, 0.5), Model(damping=0.08),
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
    np.savez_compressed(HERE / "renovation_reference.npz", **out)
