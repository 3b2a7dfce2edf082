"""Scene files: unknown keys, wrong types and out-of-range values are refused, naming the key."""
import pytest

from lmpdem import scenefile
from lmpdem.errors import ParameterError


def test_unknown_key_wrong_type_out_of_range(tmp_path):
    with pytest.raises(ParameterError, match="unknown key 'material.youngs'"):
        scenefile.from_dict({"material": {"youngs": 1.0}})
    with pytest.raises(ParameterError, match="unknown section \\[materail\\]"):
        scenefile.from_dict({"materail": {}})
    with pytest.raises(ParameterError, match="model.damping must be of type float"):
        scenefile.from_dict({"model": {"damping": "high"}})
    with pytest.raises(ParameterError, match=r"model.damping = 1.5 is outside the allowed range \[0, 1\)"):
        scenefile.from_dict({"model": {"damping": 1.5}})
    with pytest.raises(ParameterError, match="material.friction_deg"):
        scenefile.from_dict({"material": {"friction_deg": 95.0}})


def test_overrides(tmp_path):
    p = tmp_path / "s.toml"
    p.write_text('[specimen]\nshape = "pair"\n[loading]\nsteps = 10\n')
    spec = scenefile.load(p, ["loading.steps=20", "model.bond_law=bpm-python", "pair.radius_b=3e-3"])
    assert spec.loading.steps == 20 and spec.pair.radius_b == 3e-3
    with pytest.raises(ParameterError, match="unknown key 'loading.stpes'"):
        scenefile.load(p, ["loading.stpes=20"])


def test_docs_schema_is_current():
    from pathlib import Path

    doc = Path(__file__).resolve().parent.parent / "docs" / "schema.md"
    assert doc.read_text() == scenefile.schema_markdown(), "regenerate: lmpdem schema > docs/schema.md"
