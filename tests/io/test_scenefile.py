"""Scene files: unknown keys, wrong types and out-of-range values are refused, naming the key."""
import re

import pytest
from helpers import ROOT

from lmpdem import ParameterError
from lmpdem.io import compose, scenefile, schema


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
    p.write_text('[pair]\nsteps = 10\n')
    spec = scenefile.load(p, ["pair.steps=20", "model.bond_law=bpm-python", "pair.radius_b=3e-3"])
    assert spec.test_spec().steps == 20 and spec.test_spec().radius_b == 3e-3
    assert spec.model().bond_law == "bpm-python" and spec.model().contact_law == "plugin"
    with pytest.raises(ParameterError, match="unknown key 'pair.stpes'"):
        scenefile.load(p, ["pair.stpes=20"])


def test_docs_schema_is_current():
    doc = ROOT / "docs" / "schema.md"
    assert doc.read_text() == schema.schema_markdown(), "regenerate: lmpdem schema > docs/schema.md"
    # every table row has its six cells: a '|' inside one (float | None) is escaped
    rows = [ln for ln in doc.read_text().splitlines() if ln.startswith("| `")]
    assert rows and all(len(re.split(r"(?<!\\)\|", ln)) == 8 for ln in rows), \
        [ln for ln in rows if len(re.split(r"(?<!\\)\|", ln)) != 8][:3]


def test_a_scene_file_and_the_python_api_build_the_same_deck(tmp_path):
    """One definition per parameter: the same case written both ways, defaults left out on
    both sides, gives the same deck and data file."""
    from lmpdem import (GradingCurve, Numerics, Outline, Plates, RunOutput, SpecimenSpec, UniaxialLoading,
                        UniaxialTest, build_specimen)

    p = tmp_path / "s.toml"
    p.write_text('[specimen]\nwidth = 0.03\nheight = 0.03\n[grading]\nd_max = 4e-3\n'
                 '[loading]\nstrain_rate = 1.0\nfinal_strain = 0.001\n[output]\nprogress = false\n')
    from_file = compose.uniaxial_test(scenefile.load(p))
    spec = SpecimenSpec(outline=Outline(width=0.03, height=0.03), grading=GradingCurve(d_max=4e-3))
    api = UniaxialTest(build_specimen(spec), UniaxialLoading(strain_rate=1.0, final_strain=0.001),
                       Numerics(), RunOutput(progress=False))
    assert from_file.specimen.spec == spec and from_file.specimen.spec.plates == Plates()
    a, b = from_file.deck(), api.deck()
    assert a.commands == b.commands and a.data == b.data


def test_no_scene_key_is_declared_twice():
    """Every scene-file key is a parameter of exactly one domain class of its section."""
    from lmpdem import params

    for name, (classes, _) in scenefile.SECTIONS.items():
        keys = [f.name for cls in classes for f in params.declared(cls)]
        assert len(keys) == len(set(keys)), name


def test_a_cluster_beyond_plan_s_particle_limit_is_refused_by_its_keys(tmp_path):
    from lmpdem.io.plan import MAX_PARTICLES

    scene = tmp_path / "c.toml"
    scene.write_text("[cluster]\nnx = 1000\nny = 1000\nnz = 1000\n")
    with pytest.raises(ParameterError, match=r"cluster.nx x cluster.ny x cluster.nz = 1e\+09"):
        scenefile.load(scene)
    scene.write_text(f"[cluster]\nnx = 100\nny = 10\nnz = {MAX_PARTICLES // 1000}\n")
    scenefile.load(scene)
