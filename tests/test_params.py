"""The parameter declaration (``params.param``): defaults, and the checks made on creation."""
import dataclasses

import pytest

from lmpdem import ParameterError
from lmpdem.params import check, param


@dataclasses.dataclass
class Inner:
    values: list = dataclasses.field(default_factory=list)


@dataclasses.dataclass
class Holder:
    table: dict = param({"a": [1]}, "a table")
    inner: Inner = param(Inner(), "a nested object")
    sizes: tuple = param([1.0, 2.0], "sizes", unit="m", lo=0)


def test_a_mutable_default_is_not_shared_between_instances():
    a, b = Holder(), Holder()
    a.table["a"].append(2)
    a.inner.values.append(1)
    assert b.table == {"a": [1]} and b.inner.values == []
    assert Holder().table == {"a": [1]}


def test_a_list_default_becomes_a_tuple_and_is_checked():
    h = Holder()
    assert h.sizes == (1.0, 2.0)
    check(h, "holder")
    with pytest.raises(ParameterError, match=r"holder.sizes = -1.0 m is outside the allowed range"):
        check(Holder(sizes=(1.0, -1.0)), "holder")
