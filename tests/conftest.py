"""Shared fixtures: small scenes built on demand (the two-sphere pair lives in lmpdem.verify)."""
import os
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture
def venv_bin():
    """Folder of the running interpreter's scripts (lmp, mpiexec, lmpdem)."""
    return Path(sys.executable).parent


@pytest.fixture
def clean_env():
    """Environment with nothing lmpdem-specific set (LD_LIBRARY_PATH, LMPDEM_*, PYTHONPATH)."""
    env = {k: v for k, v in os.environ.items()
           if not k.startswith(("LMPDEM", "LD_LIBRARY", "PYTHONPATH"))}
    return env
