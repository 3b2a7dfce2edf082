"""The two-sphere verification cases (the foundation of trust): every case's simulated number
matches its closed form within the tolerance the case states (at most 1e-3)."""
import pytest

from lmpdem.verify import case_names, run_case

LAWS = ["plugin", "bpm-python"]


@pytest.mark.parametrize("bond_law", LAWS)
@pytest.mark.parametrize("name", case_names())
def test_case(name, bond_law):
    r = run_case(name, bond_law)
    assert r.tolerance <= 1e-3, r
    assert r.rel_error <= r.tolerance, r
    assert r.passed, r


def test_required_cases_present():
    required = {"normal_stiffness_unbonded", "bond_tension_break", "bond_shear_break",
                "bond_shear_break_compressed", "bond_shear_break_tensioned", "sliding_after_break",
                "oscillation_period", "energy_conservation", "cundall_decay", "critical_timestep",
                "break_continuity", "bond_tension_break_equal_radii"}
    assert required <= set(case_names())
