"""Every third-party package the library, its tests, scripts and notebooks import is declared in
``pyproject.toml`` (issue 18): a package installed by hand on one machine must not hide a missing
dependency from a fresh install."""

import ast
import importlib.util
import json
import subprocess
import sys
from functools import cache
from pathlib import Path

import numpy
import pytest
from packaging.utils import canonicalize_name

from tests.dependencies import ROOT, declared, is_stdlib, owner, undeclared

LIBRARY = ("toolphys", "kernels")
USERS = ("tests", "scripts", "notebooks")
EXTRAS = ("dev", "cluster")


def _imports(folder):
    """(file, module name, lazy) for every absolute import in the folder's Python files; lazy
    when it sits in a function or a ``try`` (an optional backend behind a guarded import)."""
    found = []

    def visit(node, file, lazy):
        for child in ast.iter_child_nodes(node):
            inner = lazy or isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Try))
            if isinstance(child, ast.Import):
                found.extend((file, a.name, lazy) for a in child.names)
            elif isinstance(child, ast.ImportFrom) and child.level == 0:
                found.append((file, child.module, lazy))
            visit(child, file, inner)

    for file in sorted((ROOT / folder).rglob("*.py")):
        visit(ast.parse(file.read_text(), filename=str(file)), file.relative_to(ROOT), False)
    return found


@cache
def _distributions(module):
    """The distributions that may provide ``module``: its owner; for a namespace package, which
    several distributions fill (``mpl_toolkits``), the owner of the imported submodule, or of any
    file inside it when the namespace itself is imported; an uninstalled package (an extra left
    out) by its import name; empty for a module of no distribution."""
    top = module.split(".")[0]
    spec = importlib.util.find_spec(top)
    if spec is None:
        return frozenset({canonicalize_name(top)})
    if spec.origin is None and module != top:
        try:
            spec = importlib.util.find_spec(module)
        except ModuleNotFoundError:
            spec = None
        if spec is None:
            return frozenset({canonicalize_name(top)})
    if spec.origin is not None:
        return frozenset({owner(spec.origin)} - {None})
    return frozenset({owner(str(f)) for d in spec.submodule_search_locations for f in Path(d).rglob("*.py")} - {None})


def _third_party(folder):
    """(file, distributions, lazy) of every import of a third-party package (`_distributions`)."""
    own = {"toolphys", "tests", *LIBRARY}
    found = []
    for file, name, lazy in _imports(folder):
        top = name.split(".")[0]
        if top not in own and not is_stdlib(top) and _distributions(name):
            found.append((file, _distributions(name), lazy))
    return found


def _shown(distributions):
    return " or ".join(sorted(distributions))


def _names(requirements):
    return {canonicalize_name(r.name) for r in requirements}


def test_the_library_imports_only_declared_dependencies_and_extras_only_lazily():
    dependencies = _names(declared())
    extras = _names(declared(EXTRAS))
    wrong = []
    for folder in LIBRARY:
        for file, dists, lazy in _third_party(folder):
            if not dists & dependencies and not (lazy and dists & extras):
                wrong.append(f"{file} imports {_shown(dists)}" + ("" if lazy else " at module level"))
    assert not wrong, ("undeclared in [project] dependencies (an extra's package may only be "
                       "imported inside a function or try): " + "; ".join(sorted(set(wrong))))


def test_tests_scripts_and_notebooks_import_only_declared_packages():
    allowed = _names(declared(EXTRAS))
    wrong = sorted({f"{file} imports {_shown(dists)}" for folder in USERS for file, dists, _ in _third_party(folder)
                    if not dists & allowed})
    assert not wrong, "declare in pyproject.toml's dependencies or dev/cluster extras: " + "; ".join(wrong)


_IMPORT_EVERY_MODULE = """
import json, pkgutil, sys
before = set(sys.modules)
import toolphys
for info in pkgutil.walk_packages(toolphys.__path__, "toolphys."):
    __import__(info.name)
files = {}
for name in set(sys.modules) - before:
    file = getattr(sys.modules[name], "__file__", None)
    if file is not None:
        files[name] = file
print(json.dumps(files))
"""


def test_importing_every_library_module_loads_only_what_the_dependencies_require():
    """In a fresh interpreter, every module of the library is imported; each distribution whose
    code that loads is a declared dependency or required by one, transitively."""
    run = subprocess.run([sys.executable, "-c", _IMPORT_EVERY_MODULE], capture_output=True, text=True,
                         cwd=ROOT, check=False)
    assert run.returncode == 0, f"a library module fails to import:\n{run.stderr[-3000:]}"
    loaded = json.loads(run.stdout)
    wrong = undeclared(loaded, declared())
    assert not wrong, ("importing the library loads distributions that no declared dependency "
                       "requires (declare them in pyproject.toml): "
                       + "; ".join(f"{d} (module {m})" for d, m in sorted(wrong.items())))
    assert any(owner(f) == "numpy" for f in loaded.values())  # the check sees third-party code


def test_a_package_no_declaration_reaches_is_reported():
    """The check itself: a module of a distribution outside the closure is reported, one inside
    it is not."""
    files = {"numpy": numpy.__file__, "pytest": pytest.__file__}
    assert undeclared(files, declared()) == {"pytest": "pytest"}
    assert undeclared(files, declared(EXTRAS)) == {}


def test_a_namespace_package_is_owned_by_the_distribution_of_the_submodule_imported():
    """``mpl_toolkits`` is a namespace several distributions may fill; ``mpl_toolkits.mplot3d``
    is matplotlib's."""
    assert _distributions("mpl_toolkits.mplot3d") == {"matplotlib"}
    assert "matplotlib" in _distributions("mpl_toolkits")
    assert _distributions("no_such_package_anywhere.sub") == {"no-such-package-anywhere"}
