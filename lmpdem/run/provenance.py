"""Where a results file came from, beside the software versions: when, by which command, on which
host and CPU, from which packing (attributes of the file's root; docs/results.md)."""
from __future__ import annotations

import datetime
import hashlib
import platform
import sys
from pathlib import Path


def cpu_model() -> str:
    """The CPU's model name and whether it has AVX-512 (NumPy's kernels differed there: a
    packing is the same on every CPU since lmpdem.portable, docs/validation.md)."""
    try:
        text = Path("/proc/cpuinfo").read_text()
    except OSError:
        return platform.processor() or platform.machine()
    name = next((line.split(":", 1)[1].strip() for line in text.splitlines() if line.startswith("model name")),
                platform.machine())
    flags = next((line for line in text.splitlines() if line.startswith("flags")), "")
    return f"{name} ({'AVX-512' if ' avx512f' in flags else 'no AVX-512'})"


def packing_sha256(scene) -> str:
    """SHA-256 of the positions and radii of ``scene`` (the packing's identity: tests/data/packing_hashes.json)."""
    return hashlib.sha256(scene.positions.tobytes() + scene.radii.tobytes()).hexdigest()


def provenance(scene) -> dict:
    return {"created": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
            "command_line": " ".join(sys.argv), "host": platform.node(), "cpu": cpu_model(),
            "packing_sha256": packing_sha256(scene)}
