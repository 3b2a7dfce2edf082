"""The house rules the code keeps (docs/architecture.md): only the law objects know the laws'
names, modules stay small, long functions say why."""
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


def test_no_code_outside_the_law_objects_branches_on_a_law_name():
    offenders = [f"{p.relative_to(ROOT)}:{n}: {line.strip()}"
                 for p in sources() if LAWS not in p.parents
                 for n, line in enumerate(p.read_text().splitlines(), 1)
                 if BRANCH.search(line) or re.search(r"\b(bond|contact)_law\s*(==|!=)", line)]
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
