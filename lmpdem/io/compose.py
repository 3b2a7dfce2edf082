"""The composition root: a scene file's domain objects (``scenefile.SceneSpec``) put together
into what runs, a uniaxial test of a specimen or the program of a test scene, and its deck."""
from __future__ import annotations

import json

from ..engine.deck import Deck, build
from ..errors import ParameterError
from .testscenes import drive_program


def uniaxial_test(spec):
    """The UniaxialTest of scene ``spec`` (packs the specimen, or takes it from the cache)."""
    from ..run.uniaxial import UniaxialTest
    from ..specimen.builder import build_specimen

    if not spec.is_specimen:
        raise ParameterError(f"[{spec.test_scene}] is a test scene: `run` needs a concrete "
                             "specimen (specimen.shape prism or dogbone, or specimen.preset)")
    spec.validate()   # before anything is packed
    specimen = build_specimen(spec.specimen_spec())
    return UniaxialTest(specimen, spec.loading(), spec.model(), spec.output(),
                        attrs={"scene": spec.to_json(), "scene_source": spec.source,
                               "scene_values": json.dumps(spec.values, sort_keys=True),
                               "input_sha256": json.dumps(spec.input_digests())})


def program(spec):
    """(scene, model, stages, commands) of test scene ``spec``."""
    scene, stages, commands = drive_program(
        spec.test_spec(), spec.material("material"), spec.dimension(),
        spec.loading().mode, spec.output().dump_every)
    return scene, spec.model(), stages, commands


def deck(spec) -> Deck:
    """The deck of scene ``spec``: a specimen's uniaxial test, or the program of a test scene."""
    if spec.is_specimen:
        return uniaxial_test(spec).deck()
    return build(*program(spec))
