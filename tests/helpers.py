"""Helpers of the test suite (importable from every test folder: pytest's pythonpath has tests/):
the repository root, small specimens built on demand, a LAMMPS log's thermo table."""
from pathlib import Path

import numpy as np

from lmpdem import GradingCurve, Outline, PhaseModel, Plates, SpecimenSpec

ROOT = Path(__file__).resolve().parent.parent


def small_spec(mode="compression", dimension=2, phases="one", plate_model="grains", **kw):
    """A specimen of a couple of hundred grains (2D; about 1 600 in 3D): 30 mm prism / 45 mm
    dog-bone, d 1-4 mm (3D: 1.5-4 mm), plates of ``plate_model`` 2 mm thick."""
    shape = "prism" if mode == "compression" else "dogbone"
    o = Outline(shape, 0.03, 0.03 if shape == "prism" else 0.045, 0.02, dimension)
    g = GradingCurve(1e-3, 2e-3, 4e-3) if dimension == 2 else GradingCurve(1.5e-3, 2.5e-3, 4e-3)
    kw = {"outline": o, "grading": g, "plates": Plates(plate_model, 2e-3),
          "phases": phases if isinstance(phases, PhaseModel) else PhaseModel(phases), **kw}
    return SpecimenSpec(**kw)


def compression_sampling(sp, loading, model, out):
    """``out`` with a tension run sampled as a compression run is by default (DEFAULT_ROWS
    outputs over the run instead of ten times more), for the tests written against that
    sampling: at the finer default the stop rule, checked at every output, ends a small fast
    pull at its first fall, and the first outputs fall into the start-up, where W is nanojoules
    and the elastic waves of a 1 /s start are resolved."""
    import dataclasses

    from lmpdem import UniaxialTest
    from lmpdem.run.uniaxial import DEFAULT_ROWS

    if loading.mode != "tension" or out.every is not None:
        return out
    steps = UniaxialTest(sp, loading, model, out).total_steps
    return dataclasses.replace(out, every=steps // DEFAULT_ROWS["compression"])


def thermo(log):
    """Thermo table of a LAMMPS log: header names and rows (last run only)."""
    lines = log.read_text().splitlines()
    start = max(i for i, ln in enumerate(lines) if ln.split()[:1] == ["Step"])
    names = lines[start].split()
    rows = []
    for ln in lines[start + 1:]:
        if ln.startswith("Loop time"):
            break
        rows.append([float(v) for v in ln.split()])
    return names, np.array(rows)


def interrupt(every, step):
    """A reporter that raises Ctrl-C at the first output at or past ``step`` (outputs every
    ``every`` steps): a run cut off there, to be resumed."""
    from lmpdem.engine.triggers import Periodic
    from lmpdem.run.reporters import Reporter

    class Interrupt(Reporter):
        def __init__(self):
            self.trigger = Periodic(every)

        def report(self, run, row):
            if row["step"] >= step:
                raise KeyboardInterrupt

    return Interrupt()


def lmp_reproduces(test, scene, folder, series) -> dict:
    """Export ``test``'s deck (scene file ``scene``) into ``folder``, run it with lmp and assert
    that its thermo columns of stress and strain are ``series`` (the API run's) at the same
    steps; returns the thermo table (columns by name) with ``log``, the log's path."""
    import subprocess

    import numpy as np

    from lmpdem.engine.runtime import lmp_executable
    from lmpdem.io.export import DECK_NAME, export_deck

    path, _ = export_deck(test.deck(), folder, [scene])
    subprocess.run([str(lmp_executable()), "-in", DECK_NAME, "-log", "log.lammps", "-screen", "none"],
                   cwd=path.parent, check=True)
    names, rows = thermo(path.parent / "log.lammps")
    table = dict(zip(names, rows.T))
    at, keep = np.isin(table["Step"], series["step"]), np.isin(series["step"], table["Step"])
    assert at.sum() > 10 and at.sum() == keep.sum()
    np.testing.assert_allclose(table["v_lmpdem_stress_now"][at], series["stress"][keep], rtol=1e-12, atol=1e-6)
    np.testing.assert_allclose(table["v_lmpdem_strain_now"][at], series["strain"][keep], rtol=1e-12, atol=1e-18)
    return {**table, "log": path.parent / "log.lammps"}
