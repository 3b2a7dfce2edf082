"""The packing cache: entries written atomically, checked when read; a corrupt entry is named
in a warning, packed again and replaced."""
import numpy as np
import pytest

from helpers import small_spec
from lmpdem import Recipe, build_specimen
from lmpdem.errors import LmpdemWarning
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
