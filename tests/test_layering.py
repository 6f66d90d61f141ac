"""The rooms import in layers (README "Layout", DESIGN §2), read statically from every module.

Each room may import the rooms its row of DESIGN's table names and the shared modules beside them
(``toolphys/*.py``: errors, goal, parallel, batch, dataset_file, …), and nothing else:

* ``kernels`` nothing of toolphys; the shared modules only each other;
* ``assets`` kernels; ``sim`` kernels and assets;
* ``learn`` nothing of the simulator, the planner or their users ("learning knows nothing of
  either"): it reads variable names from the dataset's columns;
* ``plan`` assets; ``record`` kernels, assets, sim and plan (it draws traces and plans);
* ``evaluate`` every room but the CLI; ``run`` everything.

The package's own ``toolphys/__init__.py`` is only the table of lazy exports and is not a room.

The imports are read with `ast`, everywhere in a module (inside functions too, where a lazy import
hides from a plain ``import``): ``import a.b``, ``from a import b``, relative imports,
``from toolphys import NAME`` (resolved through the package's lazy exports, so ``from toolphys
import load_dataset`` counts as importing ``toolphys.evaluate``) and
``importlib.import_module("...")`` / ``__import__("...")`` with a literal name.
"""

from __future__ import annotations

import ast
import importlib.util
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import toolphys
import toolphys.kernels

PACKAGE = Path(toolphys.__file__).resolve().parent
KERNELS = Path(toolphys.kernels.__path__[0]).resolve()
LEARN = PACKAGE / "learn"
#: ``toolphys``'s lazy exports (name -> module); `test_the_scanner_sees_lazy_relative_and_dynamic_imports`
#: fails if they move, so this check cannot go quiet
TOP_LEVEL_EXPORTS = getattr(toolphys, "_EXPORTS", {})

ROOMS = ("kernels", "assets", "sim", "learn", "plan", "record", "evaluate", "run")
#: the rooms each room may import (besides itself and the shared modules)
MAY_IMPORT = {
    "kernels": set(),
    "shared": set(),
    "assets": {"kernels"},
    "sim": {"kernels", "assets"},
    "learn": set(),
    "plan": {"assets"},
    "record": {"kernels", "assets", "sim", "plan"},
    "evaluate": {"kernels", "assets", "sim", "learn", "plan", "record"},
    "run": set(ROOMS) - {"run"},
}
#: the rooms DESIGN §2 does not let ``toolphys.learn`` import
FORBIDDEN = tuple(f"toolphys.{room}" for room in ROOMS if room != "learn")


def _module_name(path: Path) -> str:
    if path.is_relative_to(KERNELS):
        parts = ["toolphys", "kernels", *path.relative_to(KERNELS).with_suffix("").parts]
    else:
        parts = ["toolphys", *path.relative_to(PACKAGE).with_suffix("").parts]
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _package_of(path: Path) -> str:
    name = _module_name(path)
    return name if path.name == "__init__.py" else name.rpartition(".")[0]


def room_of(module: str) -> str | None:
    """The room of a toolphys module (``"shared"`` for ``toolphys/*.py``), None outside toolphys
    and for the package's lazy-export table itself."""
    parts = module.split(".")
    if parts[0] != "toolphys" or len(parts) == 1:
        return None
    return parts[1] if parts[1] in ROOMS else "shared"


def imported_modules(source: str, package: str) -> list[tuple[int, str]]:
    """Every module a source text imports, anywhere in it, as ``(line, dotted name)``.

    ``from a import b`` yields both ``a`` and ``a.b`` (``b`` may be a submodule); ``from toolphys
    import NAME`` also yields the module that the lazy export ``NAME`` is loaded from. Relative
    imports are resolved against ``package``.
    """
    found: list[tuple[int, str]] = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            found += [(node.lineno, alias.name) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = importlib.util.resolve_name("." * node.level + (node.module or ""), package) if node.level else node.module
            found.append((node.lineno, base))
            for alias in node.names:
                found.append((node.lineno, f"{base}.{alias.name}"))
                if base == "toolphys" and alias.name in TOP_LEVEL_EXPORTS:
                    found.append((node.lineno, TOP_LEVEL_EXPORTS[alias.name]))
        elif isinstance(node, ast.Call) and node.args and isinstance(node.args[0], ast.Constant) and isinstance(node.args[0].value, str):
            func = node.func
            called = func.attr if isinstance(func, ast.Attribute) else func.id if isinstance(func, ast.Name) else ""
            if called in ("import_module", "__import__"):
                found.append((node.lineno, node.args[0].value))
    return found


def forbidden_imports(source: str, package: str) -> list[str]:
    """The imports of ``source`` that reach a `FORBIDDEN` room, as ``"line N: module"``."""
    return [
        f"line {line}: {name}"
        for line, name in imported_modules(source, package)
        if any(name == room or name.startswith(room + ".") for room in FORBIDDEN)
    ]


MODULES = sorted(p for p in [*PACKAGE.rglob("*.py"), *KERNELS.rglob("*.py")] if p != PACKAGE / "__init__.py")
LEARN_MODULES = [p for p in MODULES if p.is_relative_to(LEARN)]


def test_every_room_is_scanned():
    rooms = {room_of(_module_name(p)) for p in MODULES}
    assert rooms == {*ROOMS, "shared"}
    names = {_module_name(p) for p in LEARN_MODULES}
    assert {"toolphys.learn", "toolphys.learn.iterative_deepening", "toolphys.learn.explore", "toolphys.learn.goal_sampler"} <= names


def layer_violations(source: str, package: str) -> list[str]:
    """The imports of ``source`` (a module of ``package``) that reach a room its room may not
    import, as ``"line N: module"``."""
    room = "shared" if package == "toolphys" else room_of(package)
    allowed = MAY_IMPORT[room] | {room, "shared"}
    return [f"line {line}: {module}" for line, module in imported_modules(source, package)
            if room_of(module) not in (None, *allowed)]


@pytest.mark.parametrize("path", MODULES, ids=_module_name)
def test_a_module_imports_only_the_rooms_its_room_may(path):
    name = _module_name(path)
    bad = layer_violations(path.read_text(encoding="utf-8"), _package_of(path))
    assert not bad, f"{name} may import only {sorted(MAY_IMPORT[room_of(name)])} and the shared modules: {bad}"


def test_a_batch_runner_in_evaluate_would_break_the_planners_layer():
    """Why `run_batch` lives in ``toolphys/batch.py``: the strategy search (plan) runs through it."""
    source = "def search():\n    from toolphys.evaluate.batch import run_batch\n    from toolphys.batch import batch_folder\n"
    assert layer_violations(source, "toolphys.plan") == ["line 2: toolphys.evaluate.batch",
                                                          "line 2: toolphys.evaluate.batch.run_batch"]
    assert layer_violations("from ..sim import trace\n", "toolphys.kernels") == ["line 1: toolphys.sim",
                                                                                  "line 1: toolphys.sim.trace"]


def test_the_scanner_sees_lazy_relative_and_dynamic_imports():
    source = textwrap.dedent(
        """
        import numpy as np
        from toolphys.errors import LearnError
        from toolphys.goal import GoalSpec
        from . import idsr

        def load(path):
            from toolphys.evaluate.dataset import load_dataset
            return load_dataset(path)

        def registry():
            from ..sim import properties
            return properties

        def top_level():
            from toolphys import load_dataset, LearnError
            import toolphys.plan.ocp

        def dynamic():
            import importlib
            return importlib.import_module("toolphys.record.trace"), __import__("toolphys.kernels")
        """
    )
    assert forbidden_imports(source, "toolphys.learn") == [
        "line 8: toolphys.evaluate.dataset",
        "line 8: toolphys.evaluate.dataset.load_dataset",
        "line 12: toolphys.sim",
        "line 12: toolphys.sim.properties",
        "line 16: toolphys.evaluate",
        "line 17: toolphys.plan.ocp",
        "line 21: toolphys.record.trace",
        "line 21: toolphys.kernels",
    ]


def test_importing_all_of_learn_loads_no_forbidden_room():
    """The run-time counterpart: importing every learn module loads none of the rooms."""
    modules = [_module_name(p) for p in LEARN_MODULES]
    code = (
        "import importlib, sys\n"
        f"for name in {modules!r}:\n"
        "    importlib.import_module(name)\n"
        f"print(sorted(m for m in sys.modules if m.startswith({FORBIDDEN!r})))\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    assert done.stdout.strip() == "[]", done.stdout
