"""`toolphys.learn` stays in its layer (DESIGN §2): it imports numpy, sklearn and its engine, and
no room of the simulator, the planner or their users.

DESIGN's table lets learn import "numpy, sklearn, engine" only, and says "learning knows nothing
of either" (scenes and planning). So no module of ``toolphys.learn`` may import the rooms
``kernels``, ``assets``, ``sim``, ``record``, ``plan``, ``evaluate`` or ``run``; it may import the
shared values and helpers beside them (``toolphys.errors``, ``toolphys.goal`` — the value learning
produces and planning consumes —, ``toolphys.figure_file``, ...). Learn does not import sim today,
not even the variable registry (``toolphys/sim/properties.py``): it reads variable names from the
dataset's columns, so no exception is allowed.

The imports are read statically with `ast`, everywhere in a module (inside functions too, where a
lazy import hides from a plain ``import``): ``import a.b``, ``from a import b``, relative
imports, ``from toolphys import NAME`` (resolved through the package's lazy exports, so
``from toolphys import load_dataset`` counts as importing ``toolphys.evaluate``) and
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
import toolphys.learn

LEARN = Path(toolphys.learn.__file__).resolve().parent
#: ``toolphys``'s lazy exports (name -> module); `test_the_scanner_sees_lazy_relative_and_dynamic_imports`
#: fails if they move, so this check cannot go quiet
TOP_LEVEL_EXPORTS = getattr(toolphys, "_EXPORTS", {})

#: the rooms DESIGN §2 does not let ``toolphys.learn`` import
FORBIDDEN = (
    "toolphys.kernels",
    "toolphys.assets",
    "toolphys.sim",
    "toolphys.record",
    "toolphys.plan",
    "toolphys.evaluate",
    "toolphys.run",
)


def _module_name(path: Path) -> str:
    parts = ["toolphys", "learn", *path.relative_to(LEARN).with_suffix("").parts]
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _package_of(path: Path) -> str:
    name = _module_name(path)
    return name if path.name == "__init__.py" else name.rpartition(".")[0]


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


LEARN_MODULES = sorted(LEARN.rglob("*.py"))


def test_every_learn_module_is_scanned():
    names = {_module_name(p) for p in LEARN_MODULES}
    assert {"toolphys.learn", "toolphys.learn.iterative_deepening", "toolphys.learn.explore", "toolphys.learn.goal_sampler"} <= names


@pytest.mark.parametrize("path", LEARN_MODULES, ids=_module_name)
def test_learn_module_imports_no_room_above_or_beside_it(path):
    bad = forbidden_imports(path.read_text(encoding="utf-8"), _package_of(path))
    assert not bad, f"{_module_name(path)} ({path}) imports what DESIGN §2 does not let learn import: {bad}"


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
