"""Which installed distributions a set of modules needs, and which ones ``pyproject.toml`` declares.

A module is charged to the distribution whose installed files hold it (its ``RECORD``), so that
packages installed under another prefix (pinocchio's ``cmeel.prefix``) are found too. What the
project allows is the transitive closure of the requirements it declares: its own requirement
strings from ``pyproject.toml``, then each installed distribution's requirements (markers
evaluated, requested extras followed).
"""

import sys
import sysconfig
import tomllib
from functools import cache
from importlib import metadata
from pathlib import Path

from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

ROOT = Path(__file__).resolve().parents[1]
PROJECT_FOLDERS = tuple(ROOT / f for f in ("toolphys", "kernels", "tests", "scripts", "notebooks"))
STDLIB = Path(sysconfig.get_paths()["stdlib"]).resolve()


def declared(groups: tuple[str, ...] = ()) -> list[Requirement]:
    """The requirements ``pyproject.toml`` declares: the dependencies plus the given extras."""
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    strings = list(project["dependencies"])
    for group in groups:
        strings += project["optional-dependencies"][group]
    return [Requirement(s) for s in strings]


def closure(requirements: list[Requirement]) -> set[str]:
    """Canonical names of the requirements and, transitively, of everything they require."""
    seen: set[tuple[str, frozenset[str]]] = set()
    names: set[str] = set()
    todo = [(r, "") for r in requirements]
    while todo:
        req, extra = todo.pop()
        if req.marker is not None and not req.marker.evaluate({"extra": extra}):
            continue
        name, extras = canonicalize_name(req.name), frozenset(req.extras)
        names.add(name)
        if (name, extras) in seen:
            continue
        seen.add((name, extras))
        try:
            strings = metadata.requires(name) or []
        except metadata.PackageNotFoundError:
            continue
        for s in strings:
            for e in ("", *extras):
                todo.append((Requirement(s), e))
    return names


@cache
def _file_owners() -> dict[Path, str]:
    owners = {}
    for dist in metadata.distributions():
        name = canonicalize_name(dist.metadata["Name"])
        for file in dist.files or ():
            if file.suffix in (".py", ".so", ".pyd", ".pyc"):
                owners[Path(dist.locate_file(file)).resolve()] = name
    return owners


def owner(origin: str | None) -> str | None:
    """The installed distribution holding the file ``origin``; ``None`` for the standard library,
    the project's own files and modules without a file."""
    if origin is None or origin in ("built-in", "frozen"):
        return None
    path = Path(origin).resolve()
    if path.is_relative_to(STDLIB) and "site-packages" not in path.parts:
        return None
    if any(path.is_relative_to(folder) for folder in PROJECT_FOLDERS):
        return None
    return _file_owners().get(path, f"<unowned file {path}>")


def is_stdlib(top_level: str) -> bool:
    return top_level in sys.stdlib_module_names or top_level in sys.builtin_module_names


def undeclared(files: dict[str, str], requirements: list[Requirement]) -> dict[str, str]:
    """The distributions holding any of the loaded modules' ``files`` (module name → file) that
    ``requirements`` do not reach, each with one module that comes from it."""
    allowed = closure(requirements)
    found: dict[str, str] = {}
    for name, file in sorted(files.items()):
        dist = owner(file)
        if dist is not None and dist not in allowed:
            found.setdefault(dist, name)
    return found


def loaded_files() -> dict[str, str]:
    """Module name → file of every module this process has loaded from a file."""
    return {name: f for name, m in list(sys.modules.items())
            if isinstance(f := getattr(m, "__file__", None), str)}
