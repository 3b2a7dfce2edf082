"""lmpdem.portable: the per-particle inputs of a run (grading, packing scale, masses) have the
same bits with and without NumPy's AVX-512 kernels.  With them, a generated packing's radii
and the data file's densities differed in the last bits on an AVX-512 CPU, and the reference
runs failed there.  On a CPU without AVX-512 both processes below use the same kernels and the
test checks only the values against the C library (which NumPy's kernels there are)."""
import math
import os
import subprocess
import sys

import numpy as np

from lmpdem import portable

INPUTS = ("import sys, numpy as np; from lmpdem.model.scene import element_mass; "
          "from lmpdem.specimen.grading import GradingCurve; "
          "r = np.random.default_rng(3).uniform(5e-4, 6e-3, 4096); "
          "d = GradingCurve(1e-3, 2e-3, 12e-3).sample(1e-4, 3, np.random.default_rng(5)); "
          "sys.stdout.write(element_mass(r, 2500.0, 3).tobytes().hex() + ' ' + d.tobytes().hex())")


def both_ways(code: str) -> tuple[str, str]:
    """What ``code`` prints in a fresh interpreter, with NumPy's native kernels and with its
    AVX-512 ones switched off."""
    return tuple(subprocess.run([sys.executable, "-c", code], env=dict(os.environ, **env), capture_output=True,
                                text=True, check=True).stdout
                 for env in ({}, {"NPY_DISABLE_CPU_FEATURES": "X86_V4 AVX512_ICL"}))


def test_the_same_bits_with_and_without_numpys_avx512_kernels():
    native, no_avx512 = both_ways(INPUTS)
    assert native == no_avx512
    masses, diameters = (bytes.fromhex(h) for h in native.split())
    r = np.random.default_rng(3).uniform(5e-4, 6e-3, 4096)
    assert masses == (4.0 / 3.0 * np.pi * np.array([math.pow(v, 3) for v in r]) * 2500.0).tobytes()
    assert len(diameters) > 8 * 100


def test_values_are_the_c_librarys():
    x = np.array([[1e-3, 2.5e-3], [0.7, 3.0]])
    assert portable.power(x, 1 / 3).shape == x.shape
    assert portable.power(x, 1 / 3)[1, 1] == math.pow(3.0, 1 / 3)
    assert portable.exp(-x)[0, 1] == math.exp(-2.5e-3)
    assert portable.log(x)[1, 0] == math.log(0.7)
    assert portable.cube(x)[0, 1] == math.pow(2.5e-3, 3)


PACKING = ("import hashlib, os, sys, tempfile; os.environ['LMPDEM_CACHE'] = tempfile.mkdtemp(); "
           "sys.path.insert(0, {tests!r}); from helpers import small_spec; from lmpdem import build_specimen; "
           "sc = build_specimen(small_spec('tension', dimension=2)).scene; "
           "sys.stdout.write(hashlib.sha256(sc.positions.tobytes() + sc.radii.tobytes()).hexdigest())")


def test_a_generated_packing_is_the_same_with_and_without_numpys_avx512_kernels():
    from helpers import ROOT
    native, no_avx512 = both_ways(PACKING.format(tests=str(ROOT / "tests")))
    assert len(native) == 64 and native == no_avx512


#: the settling's inputs computed from the radii: granular contact classes (geomspace edges, each
#: class's log-mean radius) and the neighbour collections' bounds; with NumPy's own log/exp and
#: power, the paper's 4 894-grain dog-bone settled into another packing on an AVX-512 CPU
#: (12 886 bonds against 12 887 without AVX-512; bench/results/cpu_dependence.json)
SETTLING = ("import sys, numpy as np; from lmpdem.engine import ghosts; from lmpdem.engine.laws.contacts import "
            "GranularContact; from lmpdem.engine.settings import Numerics; from lmpdem.model.scene import Scene; "
            "from lmpdem.model.material import Material; "
            "r = np.random.default_rng(7).uniform(5e-4, 6e-3, 4096); x = np.zeros((4096, 3)); "
            "sc = Scene(x, r, (Material(15e9, 0.0, 0.0, 0.0, 0.0, 2500.0),), dimension=2); "
            "t = GranularContact(sc, Numerics(contact_law='granular', contact_classes=24)).types(); "
            "sys.stdout.write(np.asarray(t.radius).tobytes().hex() + ' ' + ghosts.collection_bounds(r).tobytes().hex())")


def test_settling_inputs_are_the_same_with_and_without_numpys_avx512_kernels():
    native, no_avx512 = both_ways(SETTLING)
    assert native == no_avx512
    radii, bounds = (np.frombuffer(bytes.fromhex(h)) for h in native.split())
    assert len(radii) == 24 and np.all(np.diff(bounds) > 0)


#: SHA-256 of positions and radii of three small packings (tests/data/packing_hashes.json);
#: written once, so a packing that changes on any machine, or with any code change, fails here
HASHES = ("import hashlib, json, os, sys, tempfile; os.environ['LMPDEM_CACHE'] = tempfile.mkdtemp(); "
          "sys.path.insert(0, {tests!r}); from helpers import small_spec; from lmpdem import build_specimen; "
          "specs = {{'prism_2d': small_spec('compression', dimension=2), "
          "'dogbone_2d': small_spec('tension', dimension=2), 'cube_3d': small_spec('compression', dimension=3)}}; "
          "out = {{}}\n"
          "for name, spec in specs.items():\n"
          "    sc = build_specimen(spec).scene\n"
          "    out[name] = hashlib.sha256(sc.positions.tobytes() + sc.radii.tobytes()).hexdigest()\n"
          "sys.stdout.write(json.dumps(out, sort_keys=True))")


def optional_cpu_features() -> list[str]:
    """Every optional (dispatched, not baseline) CPU feature NumPy finds on this machine."""
    from numpy._core import _multiarray_umath as m

    return [f for f in m.__cpu_dispatch__ if m.__cpu_features__.get(f)]


def test_packings_are_the_committed_ones_with_and_without_numpys_optional_kernels():
    """A 2D prism, a 2D dog-bone and a 3D cube, packed in fresh interpreters with NumPy's
    kernels as the CPU chooses them and with every optional one switched off: the same bits,
    and the bits committed in tests/data/packing_hashes.json (made on an AMD EPYC with AVX-512;
    a machine or a change that gives other packings makes every documented number another)."""
    import json

    from helpers import ROOT

    code = HASHES.format(tests=str(ROOT / "tests"))
    off = " ".join(optional_cpu_features())
    native, baseline = (subprocess.run([sys.executable, "-c", code], env=dict(os.environ, **env),
                                       capture_output=True, text=True, check=True).stdout
                        for env in ({}, {"NPY_DISABLE_CPU_FEATURES": off} if off else {}))
    assert native == baseline
    committed = json.loads((ROOT / "tests" / "data" / "packing_hashes.json").read_text())
    assert json.loads(native) == committed
