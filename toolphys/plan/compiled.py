"""NLP solvers (IPOPT, Fatrop) whose NLP functions are compiled C, cached on disk.

CasADi evaluates SX functions in a virtual machine at ~10 ns per instruction; the exact Hessian
of the Lagrangian of a 40-knot tool-use OCP has over a million instructions, so interpreting it
dominates the solve. Compiling the whole SX problem gives a C file of tens of megabytes, but when
the NLP is written in MX around per-knot functions mapped over the knots (``Function.map``), the
generated C holds each per-knot derivative once and loops over the knots: a few megabytes that
gcc compiles in tens of seconds, once.

`compiled_nlpsol` generates the C code of the solver's functions (``nlp_f``, ``nlp_g``,
``nlp_grad_f``, ``nlp_jac_g``, ``nlp_hess_l``), compiles it with ``gcc -O1 -shared`` into the
cache folder and loads it with ``casadi.nlpsol(name, plugin, library)``. The library's name is
a hash of the problem (the serialised MX functions ``(x, p) → (f, g)``), the CasADi version and
the compiler flags, so an unchanged problem is compiled once per machine and a changed one gets
a new library. Compilation writes to a temporary name and renames it, so concurrent workers
building the same problem never load a partial file.

The cache folder is ``$TOOLPHYS_CACHE/casadi`` when that variable is set, else
``~/.cache/toolphys/casadi``.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import casadi as ca

from toolphys.errors import PlanningError

__all__ = ["compiled_nlpsol", "cache_folder", "COMPILER_FLAGS"]

#: gcc flags: -O1 runs the generated Hessian 3x faster than -O0 and compiles in about the same time
COMPILER_FLAGS = ("-O1", "-fPIC", "-shared")


def cache_folder() -> Path:
    """Where compiled problems are kept (see module docstring)."""
    root = os.environ.get("TOOLPHYS_CACHE")
    base = Path(root) if root else Path.home() / ".cache" / "toolphys"
    return base / "casadi"


def _key(name: str, nlp: dict, options: dict, plugin: str) -> str:
    problem = ca.Function(name, [nlp["x"], nlp["p"]], [nlp["f"], nlp["g"]])
    digest = hashlib.sha256()
    digest.update(problem.serialize().encode())
    digest.update(repr((plugin, sorted(options.items()))).encode())
    digest.update(f"casadi {ca.__version__} flags {COMPILER_FLAGS}".encode())
    return digest.hexdigest()[:20]


def _compile(solver, name: str, library: Path) -> None:
    compiler = shutil.which("gcc")
    if compiler is None:
        raise PlanningError("compiling the optimal-control problem needs gcc on PATH; pass compile=False to interpret it")
    library.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=library.parent, prefix=".build-") as tmp:
        with contextlib.chdir(tmp):
            solver.generate_dependencies(f"{name}.c")
        partial = Path(tmp) / library.name
        run = subprocess.run([compiler, *COMPILER_FLAGS, "-o", str(partial), str(Path(tmp) / f"{name}.c"), "-lm"],
                             capture_output=True, text=True)
        if run.returncode != 0:
            raise PlanningError(f"gcc failed compiling the generated {name}.c (exit {run.returncode}): {run.stderr[-2000:]}")
        os.replace(partial, library)


def compiled_nlpsol(name: str, nlp: dict, options: dict, *, folder: Path | None = None, plugin: str = "ipopt"):
    """An NLP solver (IPOPT, or ``plugin``) of the MX problem ``nlp`` (keys x, p, f, g) with
    compiled functions.

    Parameters
    ----------
    name : solver name (a C identifier).
    nlp : ``{"x", "p", "f", "g"}`` MX expressions, per-knot functions mapped, not inlined.
    options : `casadi.nlpsol` options (the solver's included); they are part of the cache key.
    folder : cache folder, default `cache_folder()`.
    plugin : the `casadi.nlpsol` plugin, ``"ipopt"`` or ``"fatrop"``.

    Returns
    -------
    solver : casadi.Function, the same interface as ``casadi.nlpsol(name, plugin, nlp, options)``.
    library : Path of the compiled shared library it runs.

    Raises
    ------
    PlanningError : gcc missing or failing.
    """
    folder = cache_folder() if folder is None else Path(folder)
    library = folder / f"{name}-{_key(name, nlp, options, plugin)}.so"
    if not library.is_file():
        _compile(ca.nlpsol(name, plugin, nlp, options), name, library)
    return ca.nlpsol(name, plugin, str(library), options), library
