"""Shared fixtures (helper functions live in tests/helpers.py; the two-sphere pair in
lmpdem.verify)."""
import os
import sys
from pathlib import Path

import pytest

@pytest.fixture(autouse=True, scope="session")
def packing_cache(tmp_path_factory):
    """Packings cached per test session, never in the user's cache."""
    os.environ["LMPDEM_CACHE"] = str(tmp_path_factory.mktemp("lmpdem-cache"))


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
