"""The packing cache: entries written atomically, checked when read; a corrupt entry is named
in a warning, packed again and replaced."""
import numpy as np
import pytest

from helpers import small_spec
from lmpdem import Recipe, build_specimen
from lmpdem.errors import LmpdemWarning
from lmpdem.specimen import packing
from lmpdem.specimen.packing import cache_dir


def test_a_corrupt_cache_entry_is_reported_by_name_and_rebuilt():
    before = set(cache_dir().glob("*.npz"))
    first = build_specimen(small_spec(dimension=2, recipe=Recipe(0.88)))
    (entry,) = set(cache_dir().glob("*.npz")) - before
    assert not list(cache_dir().glob("*.tmp.npz"))          # written through a temporary file
    size = entry.stat().st_size
    entry.write_bytes(entry.read_bytes()[: size // 2])     # a kill in the middle of a write
    with pytest.warns(LmpdemWarning, match=str(entry)):
        again = build_specimen(small_spec(dimension=2, recipe=Recipe(0.88)))
    assert not again.packing.cached
    assert np.array_equal(first.scene.positions, again.scene.positions)
    assert entry.stat().st_size == size                       # replaced by a good entry
    third = build_specimen(small_spec(dimension=2, recipe=Recipe(0.88)))
    assert third.packing.cached


@pytest.mark.parametrize("damage, ratio", [("moved", 0.87), ("outside", 0.86)])
def test_a_cache_entry_of_the_right_shape_with_wrong_positions_is_refused(damage, ratio):
    before = set(cache_dir().glob("*.npz"))
    first = build_specimen(small_spec(dimension=2, recipe=Recipe(ratio)))
    (entry,) = set(cache_dir().glob("*.npz")) - before
    with np.load(entry) as z:
        arrays = dict(z)
    x = arrays["positions"].copy()
    if damage == "moved":
        x[0, 0] += 1e-4          # a plausible position, not the packing's
    else:
        x[:, 1] += 1.0           # a metre away: LAMMPS would fail on it
        arrays["digest"] = np.array(packing._digest(x, arrays["radii"]))   # consistent, still wrong
    np.savez(entry, **{**arrays, "positions": x})
    with pytest.warns(LmpdemWarning, match="digest" if damage == "moved" else "outside the specimen"):
        again = build_specimen(small_spec(dimension=2, recipe=Recipe(ratio)))
    assert not again.packing.cached and np.array_equal(first.scene.positions, again.scene.positions)


def test_the_mpi_packing_job_is_data_not_a_pickle(tmp_path):
    """The job a rank hands to the single-rank packing process: read back equal, and loading
    it never unpickles (a pickle planted there would run code)."""
    import pickle

    from lmpdem import Material, Outline
    from lmpdem.specimen.packing import PackingSettings
    from lmpdem.specimen.packing_job import read_job, write_job

    job = (Outline("prism", 0.03, 0.03, 0.02, 2), np.array([1e-3, 2e-3, 3.3e-3]), Material(E_c=2e10),
           PackingSettings(seed=5, cache=True))
    path = tmp_path / "j.npz"
    with open(path, "wb") as f:
        write_job(f, *job)
    back = read_job(path)
    assert back[0] == job[0] and back[2] == job[2] and back[3] == job[3]
    assert np.array_equal(back[1], job[1])
    path.write_bytes(pickle.dumps(job))
    with pytest.raises(Exception) as err:
        read_job(path)
    assert not isinstance(err.value, pickle.UnpicklingError) or "allow_pickle" in str(err.value)
