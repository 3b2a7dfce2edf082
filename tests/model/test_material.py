"""Bad material parameters are refused with the parameter's name and allowed range."""
import math

import pytest

from lmpdem import CONCRETE, Material, ParameterError


@pytest.mark.parametrize("kw, name", [
    ({"E_c": -1.0}, "E_c"), ({"E_c": 0.0}, "E_c"),
    ({"nu_c": -0.1}, "nu_c"), ({"nu_c": 1.5}, "nu_c"),
    ({"friction_deg": -1.0}, "friction_deg"), ({"friction_deg": 90.0}, "friction_deg"),
    ({"cohesion": -1.0}, "cohesion"), ({"tensile": -1.0}, "tensile"),
    ({"density": 0.0}, "density"), ({"E_c": float("nan")}, "E_c"),
])
def test_bad_material_names_parameter_and_range(kw, name):
    with pytest.raises(ParameterError) as err:
        Material(**kw)
    msg = str(err.value)
    assert name in msg
    assert "allowed range" in msg or "finite" in msg


def test_paper_concrete_values():
    assert (CONCRETE.E_c, CONCRETE.nu_c, CONCRETE.cohesion, CONCRETE.tensile, CONCRETE.density) == \
        (15e9, 0.2, 140e6, 25e6, 2500.0)
    assert CONCRETE.tan_mu == pytest.approx(math.tan(math.radians(30)), rel=1e-15)
