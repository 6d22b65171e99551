"""The package's layout holds: imports run one way (core, then the notebook groups'
subpackages, then the solver, then the exercises, the command line and the book), no
import cycle, and no import of the package's own modules from inside a function (the
way a cycle is usually hidden). Function-level imports of heavy third-party libraries
(matplotlib, torch, meshcat, ipywidgets, ...) stay allowed: they keep ``import apbi_lite``
light, which tests/test_packaging.py checks."""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "apbi_lite"

#: Each module's layer; a module may import only from its own layer or lower ones.
CORE = {"errors", "files", "paper", "task", "readings", "gaussian", "sampling", "algorithm", "literal", "exact",
        "results", "ties", "widgets"}
TOPICS = {"primer", "walkthrough", "convergence", "adaptive", "robot", "corridor"}
LAYERS = [CORE, TOPICS, {"solver"},
          {"exercises", "cli", "book", "book_cache", "guide", "slides", "saving", "__init__", "__main__"}]


def module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}


def layer(module: str) -> int:
    top = module.split(".")[1] if "." in module else "__init__"
    return next(i for i, names in enumerate(LAYERS) if top in names)


def imported(module: str, node: ast.Import | ast.ImportFrom) -> list[str]:
    """The package's own modules an import statement in ``module`` loads."""
    if isinstance(node, ast.Import):
        return [a.name for a in node.names if a.name.startswith("apbi_lite")]
    if node.level:
        package = module if MODULES[module].name == "__init__.py" else module.rpartition(".")[0]
        base = ".".join(package.split(".")[: len(package.split(".")) - node.level + 1])
        base = f"{base}.{node.module}" if node.module else base
    else:
        base = node.module or ""
    if not base.startswith("apbi_lite"):
        return []
    return [f"{base}.{a.name}" if f"{base}.{a.name}" in MODULES else base for a in node.names]


def imports(module: str, inside_functions: bool) -> set[str]:
    tree = ast.parse(MODULES[module].read_text())
    functions = [n for n in ast.walk(tree) if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef))]
    nested = {id(s) for f in functions for s in ast.walk(f)}
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.Import, ast.ImportFrom)) and (id(node) in nested) == inside_functions:
            found.update(m for m in imported(module, node) if m != module)
    return found


def test_the_checker_sees_the_modules_and_their_imports():
    assert {"apbi_lite.solver", "apbi_lite.adaptive.runs", "apbi_lite.robot.kinematics"} <= set(MODULES)
    assert "apbi_lite.exact" in imports("apbi_lite.solver", inside_functions=False)
    assert "apbi_lite.convergence.study" in imports("apbi_lite.adaptive.comparison", inside_functions=False)


@pytest.mark.parametrize("module", sorted(MODULES))
def test_no_function_imports_the_package_itself(module):
    assert imports(module, inside_functions=True) == set()


@pytest.mark.parametrize("module", sorted(MODULES))
def test_imports_run_one_way(module):
    upward = {m for m in imports(module, inside_functions=False) if layer(m) > layer(module)}
    assert upward == set(), f"{module} imports from a higher layer"


def test_no_import_cycle():
    graph = {m: imports(m, inside_functions=False) for m in MODULES}
    done: set[str] = set()

    def visit(m: str, path: tuple[str, ...]) -> None:
        if m in path:
            raise AssertionError("import cycle: " + " -> ".join(path[path.index(m):] + (m,)))
        if m in done:
            return
        for n in graph.get(m, ()):
            visit(n, path + (m,))
        done.add(m)

    for m in graph:
        visit(m, ())
