"""Projected Newton with a CCD-filtered backtracking line search (IPC, Li et al. 2020, Alg. 1).

Each iteration at y: gradient g and PSD-projected Hessian H (assembled sparse), direction
``d = −H⁻¹ g`` (sparse Cholesky or LU), convergence when the largest vertex displacement of d
over the time step is below the tolerance (``‖d‖_∞ / h < tol``, m/s). That last direction is
still applied, CCD-filtered, without a line search (its energy change is below round-off, and a
velocity change below tol per step, e.g. ``g h`` in free fall, is not lost). Otherwise the
step starts at the largest collision-free fraction ``α₀ = min(1, CCD(y → y + d))`` and halves until the Armijo
condition ``E(y + αd) ≤ E(y) + c α gᵀd`` holds. Every iterate is therefore intersection-free.

Factorisations are reused for the convergence check only: after a full step (α = 1), and at
the start of a step given the previous step's factorisation, the iteration first computes
``d̃ = H_old⁻¹(−g)``; if ``‖d̃‖_∞/h`` already meets the tolerance, d̃ is applied (CCD-filtered)
and the step ends, one solve instead of a Hessian and a factorisation (a quiet step costs
no factorisation). Otherwise H is rebuilt and refactorised: taking d̃ as a chord step was
measured to cost more iterations than it saves (``bench sim``).
"""

from __future__ import annotations

import ctypes
import importlib
import os
import time
from dataclasses import dataclass, field
from functools import cache
from importlib import metadata
from typing import Protocol

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from toolphys.errors import SimulationError

#: MKL's domain id of PARDISO for ``MKL_Domain_Set_Num_Threads`` (mkl_types.h)
_MKL_DOMAIN_PARDISO = 4

__all__ = ["NewtonProblem", "NewtonResult", "SPDSolver", "minimize", "available_linear_solvers"]


class NewtonProblem(Protocol):
    """What `minimize` needs from an incremental potential."""

    def energy(self, y: np.ndarray) -> float: ...

    def gradient(self, y: np.ndarray) -> np.ndarray: ...

    def gradient_hessian(self, y: np.ndarray) -> tuple[np.ndarray, sp.csr_matrix]: ...

    def max_step(self, y: np.ndarray, dy: np.ndarray) -> float: ...

    def displacement_norm(self, dy: np.ndarray) -> float: ...

    def accept(self, y: np.ndarray) -> bool:
        """Called on every accepted iterate; returns True when the energy's definition changed."""
        ...


@cache
def mkl_runtime_library() -> str | None:
    """Path of MKL's runtime library (``libmkl_rt``) from the file list of the installed ``mkl``
    wheel, or ``None`` when there is none.

    pypardiso looks for it with ``find_library`` and, failing that (a wheel's library is not on
    the loader's path), globs every file under ``sys.prefix/lib*`` for each new solver: 1.9 s per
    simulation in a fresh virtual environment holding this project's dependencies.
    """
    try:
        files = metadata.files("mkl") or []
    except metadata.PackageNotFoundError:
        return None
    for file in sorted(files, key=lambda f: len(str(f))):
        if file.name.startswith(("libmkl_rt.so", "libmkl_rt.dylib", "mkl_rt")):
            return str(file.locate())
    return None


def available_linear_solvers() -> list[str]:
    """Installed SPD solvers, fastest first: ``pardiso`` (MKL PARDISO via pypardiso),
    ``cholespy`` (CHOLMOD), and always ``splu`` (SuperLU)."""
    out = []
    for name, module in (("pardiso", "pypardiso"), ("cholespy", "cholespy")):
        try:
            importlib.import_module(module)
        except ImportError:
            continue
        out.append(name)
    out.append("splu")
    return out


class SPDSolver:
    """Factorise a sparse symmetric positive definite H once, solve ``H d = b`` many times.

    kind : ``pardiso`` (MKL PARDISO, real SPD, METIS ordering), ``cholespy`` (CHOLMOD
    supernodal Cholesky), ``splu`` (SuperLU, symmetric mode, minimum-degree ordering on AᵀA+A)
    or ``auto``: the first installed in that order (the fastest on our matrices, see
    ``python -m toolphys.run bench sim``).
    """

    def __init__(self, kind: str = "auto"):
        available = available_linear_solvers()
        if kind == "auto":
            kind = available[0]
        if kind not in available:
            raise SimulationError(f"linear solver {kind!r} is not available; installed: {available}")
        self.kind = kind
        self._pardiso = None
        self._pattern = None

    def factorize(self, H: sp.csr_matrix):
        """A function ``b ↦ H⁻¹ b`` from one factorisation of H (full symmetric CSR)."""
        n = H.shape[0]
        if self.kind == "pardiso":
            return self._pardiso_factorize(H)
        if self.kind == "cholespy":
            from cholespy import CholeskySolverD, MatrixType

            H = H.tocsr()
            chol = CholeskySolverD(
                n,
                np.ascontiguousarray(H.indptr, dtype=np.int32),
                np.ascontiguousarray(H.indices, dtype=np.int32),
                np.ascontiguousarray(H.data, dtype=np.float64),
                MatrixType.CSR,
            )

            def solve(b):
                x = np.zeros(n)
                chol.solve(np.ascontiguousarray(b, dtype=np.float64), x)
                return x

            return solve
        lu = spla.splu(H.tocsc(), permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0, options={"SymmetricMode": True})
        return lu.solve

    def _pardiso_factorize(self, H):
        """PARDISO on the upper triangle (real SPD, ``mtype = 2``), one thread (trials run in
        parallel processes instead; two threads were slower on the shared 2-core machine), and
        no iterative refinement (``iparm(8) = 0``): pypardiso asks for two steps per solve, each a
        matrix-vector product in MKL's threaded sparse BLAS, which made a solve cost 2–50x a
        direct one (0.17 against 8.3 ms on a 903-unknown walnut Hessian with the other core busy)
        and changed nothing there: no pivot of our Hessians is perturbed, and the residual stays
        at ~1e-12. Where PARDISO does perturb a pivot (a badly scaled system), it still refines by
        itself at ``iparm(8) = 0`` (`tests/sim/test_newton.py`).

        The symbolic analysis (METIS ordering, phase 11) is redone only when the sparsity
        pattern differs from the last one; otherwise only the numeric factorisation (phase 22)
        runs, a third of the cost on our matrices.
        """
        import pypardiso

        if self._pardiso is None:
            self._pardiso = _new_pardiso(pypardiso)
            set_threads = self._pardiso.libmkl.MKL_Domain_Set_Num_Threads
            set_threads.argtypes = [ctypes.c_int, ctypes.c_int]
            set_threads.restype = ctypes.c_int
            set_threads(1, _MKL_DOMAIN_PARDISO)
            self._pattern = None
        solver = self._pardiso
        upper = sp.triu(H, format="csr")
        upper.sort_indices()
        same = (
            self._pattern is not None
            and self._pattern[0].shape == upper.indptr.shape
            and self._pattern[1].shape == upper.indices.shape
            and np.array_equal(self._pattern[0], upper.indptr)
            and np.array_equal(self._pattern[1], upper.indices)
        )
        rhs = np.zeros((upper.shape[0], 1))
        solver.set_phase(22 if same else 12)
        solver._call_pardiso(upper, rhs)
        self._pattern = (upper.indptr.copy(), upper.indices.copy())

        def solve(b):
            solver.set_phase(33)
            solver.set_iparm(8, 0)  # the analysis phase writes its own value back
            return solver._call_pardiso(upper, np.asarray(b, dtype=np.float64).reshape(-1, 1)).ravel()

        return solve


def _new_pardiso(pypardiso):
    """A ``PyPardisoSolver`` (real SPD) that loads `mkl_runtime_library` instead of searching for
    it; ``$PYPARDISO_MKL_RT``, when set, still wins."""
    library = os.environ.get("PYPARDISO_MKL_RT") or mkl_runtime_library()
    if library is None:
        return pypardiso.PyPardisoSolver(mtype=2)
    before = os.environ.get("PYPARDISO_MKL_RT")
    os.environ["PYPARDISO_MKL_RT"] = library
    try:
        return pypardiso.PyPardisoSolver(mtype=2)
    finally:
        if before is None:
            del os.environ["PYPARDISO_MKL_RT"]


@dataclass
class NewtonResult:
    """Outcome of one minimisation.

    y : the minimiser.  iterations : Newton iterations (directions taken).  factorizations :
    Hessians assembled and factorised.  line_search_steps : energy evaluations in the line
    searches.  converged : whether the tolerance was met within the cap.  residual : last
    ``‖d‖_∞ / h`` (m/s).  factor : the last factorisation (``b ↦ H⁻¹ b``), to start the next
    step with.  timings : seconds spent in ``assembly`` (gradients and Hessians), ``solve``,
    ``ccd`` and ``line_search``.
    """

    y: np.ndarray
    iterations: int
    factorizations: int
    line_search_steps: int
    converged: bool
    residual: float
    factor: object = None
    timings: dict = field(default_factory=dict)


def minimize(
    problem: NewtonProblem,
    y0: np.ndarray,
    *,
    dt: float,
    tolerance: float,
    max_iterations: int,
    max_halvings: int,
    armijo: float,
    solver: SPDSolver,
    factor=None,
) -> NewtonResult:
    """Minimise ``problem.energy`` from y0 by projected Newton (see the module docstring).

    ``factor`` is a factorisation to check convergence with first (e.g. the previous step's).
    Returns a `NewtonResult`; ``converged`` is False when the iteration cap was hit. A non-finite
    energy, gradient or direction raises `SimulationError` naming the quantity.
    """
    timings = {"assembly": 0.0, "solve": 0.0, "ccd": 0.0, "line_search": 0.0}
    y = np.array(y0, dtype=np.float64)
    energy = problem.energy(y)
    if not np.isfinite(energy):
        raise SimulationError(f"incremental potential is {energy} at the start of the step")
    line_steps = 0
    factorizations = 0
    residual = np.inf
    full_step = True
    for iteration in range(1, max_iterations + 1):
        d = None
        if factor is not None and full_step:
            t = time.perf_counter()
            g = problem.gradient(y)
            timings["assembly"] += time.perf_counter() - t
            t = time.perf_counter()
            d = factor(-g)
            timings["solve"] += time.perf_counter() - t
            residual = problem.displacement_norm(d) / dt
            if not residual < tolerance:
                d = None
        if d is None:
            t = time.perf_counter()
            g, H = problem.gradient_hessian(y)
            timings["assembly"] += time.perf_counter() - t
            if not np.all(np.isfinite(g)):
                raise SimulationError("gradient of the incremental potential is not finite")
            t = time.perf_counter()
            factor = solver.factorize(H)
            d = factor(-g)
            timings["solve"] += time.perf_counter() - t
            factorizations += 1
            residual = problem.displacement_norm(d) / dt
        if not np.all(np.isfinite(d)):
            raise SimulationError("Newton direction is not finite (singular or indefinite Hessian)")
        t = time.perf_counter()
        alpha = min(1.0, problem.max_step(y, d))
        timings["ccd"] += time.perf_counter() - t
        if not alpha > 0.0:
            raise SimulationError(f"collision-free step size is {alpha} (no safe progress possible)")
        if residual < tolerance:
            y = y + alpha * d
            problem.accept(y)
            return NewtonResult(y, iteration, factorizations, line_steps, True, residual, factor, timings)
        slope = float(g @ d)
        t = time.perf_counter()
        sufficient = False
        for _ in range(max_halvings):
            trial = y + alpha * d
            e_trial = problem.energy(trial)
            line_steps += 1
            if e_trial <= energy + armijo * alpha * slope:
                sufficient = True
                break
            alpha *= 0.5
        timings["line_search"] += time.perf_counter() - t
        if not sufficient and not e_trial <= energy:
            raise SimulationError(
                f"line search found no decrease of the incremental potential in {max_halvings} "
                f"halvings (energy {energy:.6e} J, slope {slope:.3e} J)"
            )
        y, energy = trial, e_trial
        full_step = alpha == 1.0
        if problem.accept(y):
            energy = problem.energy(y)
    return NewtonResult(y, max_iterations, factorizations, line_steps, False, residual, factor, timings)
