"""The apparatus of a test (lmpdem.apparatus): one strategy object per boundary, registered by
name; a new one composes into a uniaxial test without touching the run layer."""
import numpy as np
import pytest

from helpers import small_spec
from lmpdem import Numerics, ParameterError, Plates, RunOutput, UniaxialLoading, UniaxialTest, build_specimen
from lmpdem.apparatus import APPARATUS, PLATE_ROLES, GrainPlates, Platens, RigidGrainPlates
from lmpdem.engine.operations import PlateGrains
from lmpdem.run import reader
from lmpdem.specimen.plates import PLATE_MODELS


def test_the_registry_is_what_plates_model_accepts():
    assert PLATE_MODELS == tuple(APPARATUS)
    for name, cls in APPARATUS.items():
        assert cls.name == name and cls.description
        assert isinstance(Plates(name).apparatus, cls)
    with pytest.raises(ParameterError, match="plates.model = 'glass' is not one of"):
        Plates("glass")


def test_each_apparatus_refuses_what_it_cannot_load():
    with pytest.raises(ParameterError, match="'wall' only loads in compression; a tension test "
                                             "needs plates.model = 'grains' or 'rigid'"):
        Platens().check("tension")
    with pytest.raises(ParameterError, match="adaptive_rate needs plates.model = 'grains' "):
        RigidGrainPlates().check("compression", adaptive=True)
    GrainPlates().check("tension", adaptive=True)
    with pytest.raises(ParameterError, match="'rigid' has no YADE counterpart in export-yade: use "
                                             "'grains' or 'wall'"):
        RigidGrainPlates().yade()
    assert Platens().layer(4e-3) == 0.0 and GrainPlates().layer(4e-3) == 2e-3
    assert GrainPlates(1e-3).layer(4e-3) == 1e-3


class SymmetricPlates(GrainPlates):
    """Both plates driven, towards each other at half the speed each (a new apparatus: one
    class; its fixes, energy terms and checks are GrainPlates')."""

    name = "symmetric"

    def operations(self, velocity, axis, dimension, damping, adaptive_velocity=None):
        bottom, top = PLATE_ROLES["bottom"], PLATE_ROLES["top"]
        return {bottom: PlateGrains(bottom, -0.5 * velocity, axis, damping),
                top: PlateGrains(top, 0.5 * velocity, axis, damping)}


def test_a_new_apparatus_composes_into_a_uniaxial_test(tmp_path):
    sp = build_specimen(small_spec())
    loading = UniaxialLoading("compression", 1.0, 2e-4)
    test = UniaxialTest(sp, loading, Numerics(damping=0.08), RunOutput(progress=False), apparatus=SymmetricPlates())
    test.run(tmp_path / "s.h5")
    r = reader.read(tmp_path / "s.h5")
    s = r.series
    assert r.attrs["plates"] == "symmetric"
    # each plate moved half the way: the strain is the plates' relative displacement
    assert s["strain"][-1] < -1.9e-4
    assert s["strain"] == pytest.approx(-loading.strain_rate * s["time"], rel=1e-9, abs=1e-12)
    assert s["velocity_top"][-1] == pytest.approx(-0.5 * loading.strain_rate * test.gauge.length)
    assert np.all(s["force_bottom"][1:] < 0) and np.all(s["force_top"][1:] > 0)   # both pushed back
    # its energy terms (GrainPlates'): the balance closes once the work is more than round-off
    assert np.nanmax(s["balance_error"][len(s["step"]) // 2:]) < 1e-5
