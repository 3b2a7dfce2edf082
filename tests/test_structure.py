"""The house rules the code keeps (docs/architecture.md): only the law objects know the laws'
names and only the apparatus theirs, every LAMMPS id is named once, modules stay small, long
functions say why."""
import ast
import re

from helpers import ROOT

PACKAGE = ROOT / "lmpdem"
LAWS = PACKAGE / "engine" / "laws"
NAMES = "plugin|bpm-python|granular"
BRANCH = re.compile(rf"""(==|!=|\bin\b\s*[(\[{{])\s*["']({NAMES})["']|["']({NAMES})["']\s*(==|!=)""")
MAX_MODULE_LINES = 400
MAX_FUNCTION_LINES = 80


def sources():
    return sorted(p for p in PACKAGE.rglob("*.py"))


def branches_outside(home, *patterns) -> list[str]:
    """Lines of modules outside the folder ``home`` that match one of ``patterns``."""
    return [f"{p.relative_to(ROOT)}:{n}: {line.strip()}"
            for p in sources() if home not in p.parents
            for n, line in enumerate(p.read_text().splitlines(), 1)
            if any(re.search(pattern, line) for pattern in patterns)]


def test_no_code_outside_the_law_objects_branches_on_a_law_name():
    offenders = branches_outside(LAWS, BRANCH, r"\b(bond|contact)_law\s*(==|!=)")
    assert not offenders, "\n".join(offenders)


def test_modules_are_small_and_long_functions_say_why():
    long_modules = [f"{p.relative_to(ROOT)}: {n}" for p in sources()
                    if (n := len(p.read_text().splitlines())) > MAX_MODULE_LINES]
    assert not long_modules, long_modules
    long_functions = []
    for p in sources():
        for node in ast.walk(ast.parse(p.read_text())):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                size = node.end_lineno - node.lineno + 1
                doc = ast.get_docstring(node) or ""
                if size > MAX_FUNCTION_LINES and "Long:" not in doc:
                    long_functions.append(f"{p.relative_to(ROOT)}:{node.lineno} {node.name} ({size} lines)")
    assert not long_functions, long_functions


APPARATUS = PACKAGE / "apparatus"
PLATE_NAMES = "grains|rigid|wall"
PLATE_BRANCH = re.compile(rf"""(==|!=)\s*["']({PLATE_NAMES})["']|["']({PLATE_NAMES})["']\s*(==|!=)""")


def test_no_code_outside_an_apparatus_branches_on_its_name():
    offenders = branches_outside(APPARATUS, PLATE_BRANCH, r"\bmodel\s*(==|!=|in\b)", r"\[\"plates\"\]\s*(==|!=)")
    assert not offenders, "\n".join(offenders)


#: strings that start like a LAMMPS id but are not one
NOT_IDS = {"lmpdem_version"}
LAMMPS_ID = re.compile(r"\blmpdem_[a-z0-9_]+")


def _string_parts(tree):
    """Every string in the code, docstrings (which may name an id) aside."""
    docs = {id(node.value) for node in ast.walk(tree) if isinstance(node, ast.Expr)}
    for node in ast.walk(tree):
        if isinstance(node, ast.Constant) and isinstance(node.value, str) and id(node) not in docs:
            yield node.lineno, node.value


def test_lammps_ids_are_named_once_in_the_ids_module():
    """Every ``lmpdem_`` id lives in engine/ids.py; anywhere else it is a literal that the code
    reading it (or writing it) could miss when it changes."""
    # bondcheck.py runs without the package in an exported deck: ids re-exports its two ids
    named = {PACKAGE / "engine" / "ids.py", PACKAGE / "engine" / "bondcheck.py"}
    offenders = []
    for p in sources():
        if p in named:
            continue
        for n, text in _string_parts(ast.parse(p.read_text())):
            found = set(LAMMPS_ID.findall(text)) - NOT_IDS
            if found:
                offenders.append(f"{p.relative_to(ROOT)}:{n}: {sorted(found)}")
    assert not offenders, "\n".join(offenders)
