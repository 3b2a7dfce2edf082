"""Every script in examples/ and the README's API example run as a user runs them (small
settings: --quick), each in a fresh folder, and assert what they claim."""
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = sorted((ROOT / "examples").glob("*.py"))
#: arguments that make an example small (each script's --quick is documented in its docstring)
QUICK = {"two_spheres_shear.py": []}


def run(args, cwd):
    out = subprocess.run([sys.executable, *map(str, args)], cwd=cwd, capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stdout[-2000:] + out.stderr[-3000:]
    return out.stdout


def test_every_example_has_quick_settings_documented():
    for path in EXAMPLES:
        if path.name not in QUICK:
            assert "--quick" in path.read_text().split('"""')[1], f"{path.name}: no --quick in its docstring"


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_example_runs_and_asserts_its_claims(path, tmp_path):
    run([path, *QUICK.get(path.name, ["--quick"])], tmp_path)


def test_the_readmes_api_example_runs_to_its_stop_rule(tmp_path):
    readme = (ROOT / "README.md").read_text()
    code = re.search(r"## Python API\n+```python\n(.*?)```", readme, re.S).group(1)
    script = tmp_path / "readme_example.py"
    script.write_text(code + "\nassert summary['stop_reason'].startswith('stress below'), summary['status_line']\n")
    run([script], tmp_path)
    assert (tmp_path / "out" / "compression.h5").is_file()
