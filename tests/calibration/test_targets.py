"""Targets and free parameters: parsing, defaults and the refusals that name the flag."""
import pytest

from lmpdem.calibration import FREE, TARGETS, parse_free, parse_targets
from lmpdem.errors import ParameterError


def test_targets_parse_si_values():
    assert parse_targets(["E=30e9", "f_c=43e6", "nu=0.2"]) == {"E": 30e9, "f_c": 43e6, "nu": 0.2}


@pytest.mark.parametrize("texts, words", [
    (["E_mod=30e9"], "unknown target 'E_mod'"),
    (["E=thirty"], "NAME=VALUE"),
    (["f_t=-1"], "outside the allowed range (0, inf)"),
    (["E=1e9", "E=2e9"], "given twice"),
    ([], "at least one --target"),
])
def test_bad_targets_are_refused(texts, words):
    with pytest.raises(ParameterError) as exc:
        parse_targets(texts)
    assert words in str(exc.value)


def test_default_free_follows_the_targets():
    assert parse_free(None, {"E": 1, "f_c": 1, "f_t": 1}) == ("E_c", "T", "C")
    assert parse_free(None, {"E": 1, "f_t": 1}) == ("E_c", "T")
    assert parse_free(None, {"f_c": 1}) == ("T",)
    assert parse_free("E_c,mu", {"E": 1, "f_c": 1}) == ("E_c", "mu")


@pytest.mark.parametrize("text, words", [
    ("E_c,T,C", "3 free parameters for 2 targets"),
    ("E_c,E_c", "twice"),
    ("youngs", "not a free parameter"),
])
def test_bad_free_is_refused(text, words):
    with pytest.raises(ParameterError) as exc:
        parse_free(text, {"E": 1, "f_t": 1})
    assert words in str(exc.value)


def test_every_free_parameter_is_a_scene_key():
    from lmpdem.io.schema import schema_markdown

    keys = schema_markdown()
    for f in FREE.values():
        assert f"`{f.key}`" in keys, f.key


def test_every_target_is_a_key_of_its_tests_summary():
    """Splitting and bending: the summaries of the committed standard-test runs; compression
    and tension: the summary of the run tests/calibration/test_search.py makes."""
    import json
    from pathlib import Path

    runs = json.loads((Path(__file__).parents[2] / "bench/results/standard_tests.json").read_text())["runs"]
    for t in TARGETS.values():
        if t.test in ("splitting", "bending"):
            assert any(name.startswith(t.test) and t.key in run for name, run in runs.items()), t.name
