"""Derived arrays kept on disk (lmpdem.model.memo): a kept value is the computed one, bit for bit;
any change of an input or of the code computes it again; a broken entry or cache costs only time."""
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from lmpdem.model import memo
from lmpdem.model.scene import pairs_in_range, touching_pairs


@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv("LMPDEM_CACHE", str(tmp_path))
    return tmp_path


def counted(value):
    calls = []

    def compute():
        calls.append(1)
        return value
    return compute, calls


def test_a_kept_value_is_the_computed_one_and_is_not_computed_again(cache):
    x = np.random.default_rng(1).random((50, 3))
    compute, calls = counted(x * np.pi)
    a = memo.array("t", (x, 2.5, None), compute, (memo.__file__,))
    b = memo.array("t", (x, 2.5, None), compute, (memo.__file__,))
    assert len(calls) == 1
    assert a.dtype == b.dtype and a.tobytes() == b.tobytes()


@pytest.mark.parametrize("change", ["one bit of an array", "a scalar", "the kind", "the dtype", "the code"])
def test_any_change_of_an_input_computes_again(cache, tmp_path, change):
    x = np.linspace(0.0, 1.0, 20)
    src = tmp_path / "code.py"
    src.write_text("a = 1\n")
    compute, calls = counted(x)
    memo.array("t", (x, 1.0), compute, (src,))
    kind, parts = "t", (x, 1.0)
    if change == "one bit of an array":
        y = x.copy()
        y[7] = np.nextafter(y[7], 2.0)
        parts = (y, 1.0)
    elif change == "a scalar":
        parts = (x, 1.0000001)
    elif change == "the kind":
        kind = "u"
    elif change == "the dtype":
        parts = (x.astype(np.float32), 1.0)
    else:
        src.write_text("a = 2\n")
    memo.array(kind, parts, compute, (src,))
    assert len(calls) == 2


def test_a_broken_entry_is_computed_again(cache):
    x = np.arange(6.0)
    memo.array("t", (x,), lambda: x, (memo.__file__,))
    entry, = (cache / "derived").glob("t-*.npy")
    entry.write_bytes(b"not an array")
    compute, calls = counted(x + 1)
    assert memo.array("t", (x,), compute, (memo.__file__,)).tolist() == (x + 1).tolist()
    assert len(calls) == 1
    assert np.load(entry).tolist() == (x + 1).tolist()   # and kept again, whole


def test_a_cache_that_cannot_be_written_still_gives_the_value(tmp_path, monkeypatch):
    blocker = tmp_path / "file"
    blocker.write_text("a file where the cache folder would be")
    monkeypatch.setenv("LMPDEM_CACHE", str(blocker))
    x = np.arange(4.0)
    assert memo.array("t", (x,), lambda: x * 2, (memo.__file__,)).tolist() == [0.0, 2.0, 4.0, 6.0]


def test_pair_searches_kept_equal_the_searches(cache):
    rng = np.random.default_rng(5)
    x = rng.random((300, 3)) * 0.02
    r = rng.uniform(0.0008, 0.0015, 300)
    first = (touching_pairs(x, r), touching_pairs(x, r, 0.05), pairs_in_range(x, r, 1.2))
    assert len(list((cache / "derived").glob("*.npy"))) == 3
    again = (touching_pairs(x, r), touching_pairs(x, r, 0.05), pairs_in_range(x, r, 1.2))
    for a, b in zip(first, again):
        assert a.dtype == b.dtype == np.int64 and a.tobytes() == b.tobytes()
    assert len(first[1]) > len(first[0]) > 0 and len(first[2]) > len(first[0])


def test_a_run_of_a_kept_scene_imports_no_scipy(cache):
    """The start-up of a run of a cached packing: its bonds, contacts and time step come from the
    cache, without scipy's k-d tree, sparse matrices or eigensolver (or their imports)."""
    script = textwrap.dedent("""
        import sys
        import numpy as np
        from lmpdem.model.material import Material
        from lmpdem.model.scene import Scene, pairs_in_range, touching_pairs
        from lmpdem.model.timestep import network_limit
        g = np.array([[i, j, k] for i in range(6) for j in range(6) for k in range(6)], float) * 2e-3
        r = np.full(len(g), 1.0e-3)
        bonds = pairs_in_range(g, r, 1.0)
        touching_pairs(g, r, 0.1)
        print(network_limit(Scene(g, r, (Material(),), bonds=bonds)).omega_max)
        print(sorted(m for m in sys.modules if m.startswith("scipy"))[:3])
    """)
    env = {**os.environ, "LMPDEM_CACHE": str(cache)}
    cold, warm = (subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, text=True,
                                 check=True).stdout.splitlines() for _ in range(2))
    assert cold[1] != "[]"        # the first computes (scipy)
    assert warm == [cold[0], "[]"]  # the second reads the same omega_max back, with no scipy


def test_code_without_its_source_computes_every_time(cache, tmp_path):
    compute, calls = counted(np.ones(3))
    for _ in range(2):
        memo.array("t", (1.0,), compute, (tmp_path / "no-such-module.py",))
    assert len(calls) == 2 and not (cache / "derived").exists()
