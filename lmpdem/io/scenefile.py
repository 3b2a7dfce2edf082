"""Scene files (TOML): every section is one or more domain classes, every key one of their
declared parameters (``params.param``: type, SI unit, default, allowed range, doc), so a scene
file and the Python API build the same objects from the same defaults.

``load(path, overrides)`` reads a file, applies ``section.key=value`` overrides and validates all
of it before anything runs; ``SceneSpec`` builds the domain objects, which ``io.compose`` (the
composition root) puts together into a test or a deck.  A file with a [pair] or [cluster] section is a
test scene; any other file describes a specimen.  ``io.schema`` renders docs/schema.md from ``SECTIONS``.
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import tomllib
from dataclasses import dataclass
from pathlib import Path

from ..engine.settings import Numerics
from ..errors import ParameterError
from ..model.material import Material
from ..model.phases import PhaseModel
from ..params import declared, param
from ..run.loading import UniaxialLoading
from ..run.output import RunOutput
from ..run.protocol import check_apparatus
from ..specimen.builder import SpecimenSpec
from ..specimen.geometry import Outline, named_outline
from ..specimen.imported import PackingSource
from ..specimen.grading import GradingCurve, Recipe
from ..specimen.packing import PackingSettings
from ..specimen.plates import Plates
from .overrides import apply_overrides, parse_values
from .testscenes import ClusterSpec, PairSpec


@dataclass(frozen=True)
class Preset:
    """Scene-file shorthand for the paper's named outlines (``specimen.geometry.named_outline``)."""

    preset: str = param("", "the paper's named specimens: 'compression' (prism 0.1 x 0.1 (x 0.1) m) "
                        "or 'tension' (dog-bone D = 0.1 m, h = 0.15 m); sets shape and sizes",
                        choices=("", "compression", "tension"))
    scale: float = param(1.0, "preset size factor (geometrically similar specimens: 0.5, 1, 2, 4 "
                         "give h = 75, 150, 300, 600 mm in tension)", lo=0, lo_open=True)


_PHASES = PhaseModel()
#: section -> (domain classes, their default instances); a section's keys are the declared
#: parameters of its classes
SECTIONS = {
    "specimen": ((Outline, SpecimenSpec, Preset), (Outline(), SpecimenSpec(), Preset())),
    "plates": ((Plates,), (Plates(),)),
    "grading": ((GradingCurve, Recipe), (GradingCurve(), Recipe())),
    "packing": ((PackingSettings,), (PackingSettings(),)),
    "import": ((PackingSource,), (PackingSource(),)),
    "phases": ((PhaseModel,), (_PHASES,)),
    "material": ((Material,), (_PHASES.concrete,)),
    "aggregate": ((Material,), (_PHASES.aggregate,)),
    "cement": ((Material,), (_PHASES.cement,)),
    "itz": ((Material,), (_PHASES.itz,)),
    "model": ((Numerics,), (Numerics(),)),
    "loading": ((UniaxialLoading,), (UniaxialLoading(),)),
    "output": ((RunOutput,), (RunOutput(),)),
    "pair": ((PairSpec,), (PairSpec(),)),
    "cluster": ((ClusterSpec,), (ClusterSpec(),)),
}
TEST_SCENES = ("pair", "cluster")


def _own(values: dict, cls) -> dict:
    """Those of ``values`` that are fields of ``cls``."""
    names = {f.name for f in dataclasses.fields(cls)}
    return {k: v for k, v in values.items() if k in names}


@dataclass
class SceneSpec:
    """A validated scene file: the keys given per section, and the domain objects they make."""

    values: dict            # section -> {key: value} of the keys the file gives
    source: str = ""

    def _get(self, section: str, cls, **parts):
        """A ``cls`` from the section's keys (and ``parts``: nested domain objects)."""
        return cls(**_own(self.values.get(section, {}), cls), **parts)

    @property
    def test_scene(self) -> str | None:
        """'pair' or 'cluster' for a test scene, None for a specimen."""
        present = [s for s in TEST_SCENES if s in self.values]
        if len(present) > 1:
            raise ParameterError("a scene file has either a [pair] or a [cluster] section, not both")
        return present[0] if present else None

    @property
    def is_specimen(self) -> bool:
        return self.test_scene is None

    def outline(self) -> Outline:
        given = self.values.get("specimen", {})
        pre = self._get("specimen", Preset)
        if pre.preset:
            clash = {"shape", "width", "height", "depth"} & set(given)
            if clash:
                raise ParameterError(f"specimen.{sorted(clash)[0]} cannot be given with "
                                     f"specimen.preset = {pre.preset!r} (use specimen.scale)")
            return named_outline(pre.preset, self._get("specimen", Outline).dimension, pre.scale)
        return self._get("specimen", Outline)

    def dimension(self) -> int:
        """2 or 3 (``specimen.dimension``: also a test scene's)."""
        return self._get("specimen", Outline).dimension

    def material(self, section: str) -> Material:
        """The section's material: its keys over the phase model's default of that phase."""
        default = SECTIONS[section][1][0]
        return dataclasses.replace(default, **_own(self.values.get(section, {}), Material))

    def phases(self) -> PhaseModel:
        return self._get("phases", PhaseModel, concrete=self.material("material"),
                         aggregate=self.material("aggregate"), cement=self.material("cement"),
                         itz=self.material("itz"))

    def packing_source(self) -> PackingSource:
        """The [import] section; a relative ``file`` is taken from the scene file's folder."""
        src = self._get("import", PackingSource)
        if src.file and self.source and not Path(src.file).is_absolute():
            src = dataclasses.replace(src, file=str(Path(self.source).parent / src.file))
        return src

    def specimen_spec(self) -> SpecimenSpec:
        return self._get("specimen", SpecimenSpec, outline=self.outline(),
                         grading=self._get("grading", GradingCurve),
                         recipe=self._get("grading", Recipe), phases=self.phases(),
                         packing=self._get("packing", PackingSettings),
                         plates=self._get("plates", Plates), source=self.packing_source())

    def model(self) -> Numerics:
        return self._get("model", Numerics)

    def loading(self) -> UniaxialLoading:
        return self._get("loading", UniaxialLoading)

    def output(self) -> RunOutput:
        return self._get("output", RunOutput)

    def test_spec(self):
        """The PairSpec or ClusterSpec of a test scene."""
        return self._get(self.test_scene, SECTIONS[self.test_scene][0][0])

    def validate(self) -> "SceneSpec":
        """Build every domain object once (cross-field checks), before anything runs."""
        self.model(), self.loading(), self.output()
        if self.is_specimen:
            spec = self.specimen_spec()
            check_apparatus(self.loading(), spec.plates.apparatus)   # before anything is packed
            spec.plates.apparatus.check_outline(spec.outline)
            if spec.source.file and not Path(spec.source.file).is_file():
                raise ParameterError(f"import.file {spec.source.file!r} does not exist")
        else:
            self.test_spec()
        return self

    def inputs(self) -> list[Path]:
        """Every file the scene's commands read: the scene file itself and ``input_files``."""
        return ([Path(self.source)] if self.source else []) + self.input_files()

    def input_digests(self) -> dict[str, str]:
        """SHA-256 of each file the scene reads (a resumed run must read the same data)."""
        return {str(f): hashlib.sha256(f.read_bytes()).hexdigest() for f in self.input_files()
                if f.is_file()}

    def input_files(self) -> list[Path]:
        """Files this scene reads besides the scene file (a run must not write over them)."""
        src = self.packing_source() if self.is_specimen else None
        return [Path(src.file)] if src is not None and src.file else []

    def full(self) -> dict:
        """Every key of every section with its value (given or default)."""
        out = {}
        for name, (classes, defaults) in SECTIONS.items():
            given = self.values.get(name, {})
            row = {}
            for cls, default in zip(classes, defaults):
                for f in declared(cls):
                    row[f.name] = given.get(f.name, getattr(default, f.name))
            out[name] = row
        return out

    def to_json(self) -> str:
        return json.dumps(self.full(), sort_keys=True)


def load(path, overrides=None) -> SceneSpec:
    """Read and validate a scene file; ``overrides`` are ``section.key=value`` strings."""
    path = Path(path)
    if not path.is_file():
        raise ParameterError(f"scene file {str(path)!r} does not exist")
    try:
        doc = tomllib.loads(path.read_text())
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise ParameterError(f"{path}: not a valid TOML scene file: {exc}") from None
    return from_dict(apply_overrides(doc, overrides), source=str(path))


#: keys a resumed run may set differently (they change nothing of the trajectory or the file)
RESUME_FREE = (("output", "progress"),)


def from_results(path, overrides=None) -> SceneSpec:
    """The scene of a results file's run (what ``lmpdem run --resume`` continues), checked
    before anything is packed: the run is not complete, has a checkpoint, ``overrides`` change
    nothing but ``RESUME_FREE`` keys, and the files the scene reads are unchanged (the deck
    itself is checked again when the run starts)."""
    from ..run.reader import read

    attrs = read(path).attrs
    if "scene_values" not in attrs:
        raise ParameterError(f"{path}: written without its scene (by the Python API, not `lmpdem "
                             "run`): resume it from Python with test.run(path, resume=True)")
    doc = attrs["scene_values"]
    if not isinstance(doc, dict):
        raise ParameterError(f"{path}: its scene record (scene_values) is damaged; cannot resume it")
    source = attrs.get("scene_source", "")
    base = from_dict(doc, source=source).full()
    spec = from_dict(apply_overrides(doc, overrides), source=source)
    changed = [f"{sec}.{k}" for sec, row in spec.full().items() for k, v in row.items()
               if v != base[sec][k] and (sec, k) not in RESUME_FREE]
    if changed:
        raise ParameterError(f"{path}: the scene changed since this run started (--set changes "
                             f"{', '.join(changed)}); a resumed run continues the same scene: start "
                             "a new run for that")
    if "checkpoint" not in attrs:
        raise ParameterError(f"{path}: no checkpoint to resume from (output.checkpoint_every "
                             "sets how often a run writes them)")
    if attrs.get("complete"):
        raise ParameterError(f"{path}: its run is complete ({attrs.get('stop_reason')}); nothing to resume")
    recorded = attrs.get("input_sha256", {})
    if not isinstance(recorded, dict):
        raise ParameterError(f"{path}: its record of the input files (input_sha256) is damaged")
    digests = spec.input_digests()
    for name, digest in recorded.items():
        now = digests.get(name)
        if now != digest:
            raise ParameterError(f"{path}: its input {name} " + ("is missing" if now is None else
                                 "changed since the run started") + "; a resumed run must read the same data")
    return spec


def from_dict(doc: dict, source: str = "") -> SceneSpec:
    for key in doc:
        if key not in SECTIONS:
            raise ParameterError(f"unknown section [{key}]; known sections: {', '.join(SECTIONS)}")
    values = {name: parse_values(SECTIONS[name][0], name, table) for name, table in doc.items()}
    return SceneSpec(values, source).validate()

