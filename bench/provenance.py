"""Where a result came from: the commit (and whether the package, the scene files or the build
had uncommitted changes: '+changes'), the date, the CPU and
the versions that decide its numbers.  Every results file under bench/ carries this beside the
numbers, so a reader can tell which machine and which code made them."""
from __future__ import annotations

import datetime
import json
import subprocess
from pathlib import Path

from . import compact_json

ROOT = Path(__file__).resolve().parent.parent


def _git(*args) -> str:
    try:
        return subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return ""


def provenance() -> dict:
    import numpy

    import lmpdem
    from lmpdem.run.provenance import cpu_model

    # only what decides a result: the package, the scene files and the build
    dirty = bool(_git("status", "--porcelain", "--untracked-files=no", "--", "lmpdem", "inputs", "setup.py",
                      "pyproject.toml"))
    return {"commit": _git("rev-parse", "HEAD") + ("+changes" if dirty else ""),
            "date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
            "cpu": cpu_model(), "lmpdem": lmpdem.__version__, "numpy": numpy.__version__}


def write_result(name: str, doc: dict, folder=None) -> Path:
    """``folder``/NAME.json (default bench/results): ``doc`` with the provenance of this process
    beside it."""
    path = Path(folder or ROOT / "bench" / "results") / f"{name}.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(compact_json.dumps({**doc, "provenance": provenance()}))
    print(f"wrote {path.relative_to(ROOT) if path.is_relative_to(ROOT) else path}")
    return path


def record_beside(path: Path) -> None:
    """PATH.provenance.json: the provenance of this process, beside the results file ``path``
    that a run it starts is to write."""
    path.parent.mkdir(parents=True, exist_ok=True)
    _beside(path).write_text(compact_json.dumps(provenance()))


def recorded_beside(path: Path) -> dict | None:
    """What ``record_beside`` wrote for ``path`` (None: nothing)."""
    return json.loads(_beside(path).read_text()) if _beside(path).exists() else None


def _beside(path: Path) -> Path:
    return Path(path).with_suffix(".provenance.json")
