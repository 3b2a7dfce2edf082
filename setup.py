"""Build hook: compiles the LAMMPS plugin (lmpdem/_plugin/*.cpp) into lmpdem/_lib/lmpdemplugin.so.

The plugin is not a Python extension; it is loaded by LAMMPS (`plugin load`).  It is compiled
against the headers shipped in the `lammps` wheel (pinned in pyproject.toml) and mpi.h from the
`mpich` wheel (docs/plugin.md has the compiler line and why it needs no link step).  Symbols resolve
at load time against the already loaded liblammps.so / libmpi.so, so nothing is linked here.
"""
import hashlib
import os
import shlex
import subprocess
import sys
from importlib import metadata
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = Path(__file__).resolve().parent
PLUGIN_SRC = sorted(str(p.relative_to(HERE)) for p in (HERE / "lmpdem" / "_plugin").glob("*.cpp"))
PLUGIN_HDR = sorted(str(p.relative_to(HERE)) for p in (HERE / "lmpdem" / "_plugin").glob("*.h"))


def _dist_file(dist: str, suffix: str) -> Path:
    for f in metadata.files(dist) or []:
        if str(f).replace("\\", "/").endswith(suffix):
            return Path(f.locate()).resolve()
    raise RuntimeError(f"cannot find '{suffix}' in the installed '{dist}' distribution")


DIGEST = ".sha256"   # beside the plugin: what lmpdem checks before loading it


def write_digest(plugin: Path) -> None:
    """The SHA-256 digest lmpdem checks before it loads the plugin (engine.runtime.plugin_path)."""
    plugin.with_name(plugin.name + DIGEST).write_text(hashlib.sha256(plugin.read_bytes()).hexdigest() + "\n")


class BuildPlugin(build_ext):
    def get_ext_filename(self, fullname):
        return os.path.join(*fullname.split(".")[:-1], fullname.split(".")[-1] + ".so")

    def get_outputs(self):   # the digest goes into wheels with the plugin
        return [o for out in super().get_outputs() for o in (out, out + DIGEST)]

    def run(self):
        super().run()
        if self.inplace:   # editable install: the plugin was copied into the source tree
            for ext in self.extensions:
                write_digest(HERE / self.get_ext_filename(ext.name))

    def build_extension(self, ext):
        lammps_inc = _dist_file("lammps", "include/lammps/lammps.h").parent
        mpi_inc = _dist_file("mpich", "include/mpi.h").parent
        out = Path(self.get_ext_fullpath(ext.name))
        out.parent.mkdir(parents=True, exist_ok=True)
        cxx = shlex.split(os.environ.get("CXX", "g++"))
        version = metadata.version("lammps")
        cmd = cxx + [
            "-std=c++17", "-O2", "-ffp-contract=off", "-fPIC", "-shared", "-DLAMMPS_SMALLBIG",
            f'-DLMPDEM_LAMMPS_WHEEL="{version}"',
            f"-I{lammps_inc}", f"-I{mpi_inc}", f"-I{HERE / 'lmpdem' / '_plugin'}",
            *[str(HERE / s) for s in ext.sources], "-o", str(out),
        ]
        print(" ".join(cmd), file=sys.stderr)
        subprocess.check_call(cmd)
        write_digest(out)


setup(
    ext_modules=[Extension("lmpdem._lib.lmpdemplugin", sources=PLUGIN_SRC, depends=PLUGIN_HDR)],
    cmdclass={"build_ext": BuildPlugin},
)
