"""Projected Newton with the CCD-filtered line search on a problem with a known minimiser."""

import numpy as np
import pytest
import scipy.sparse as sp

from toolphys.errors import SimulationError
from toolphys.sim.newton import SPDSolver, minimize


class LogBarrierProblem:
    """E(y) = ½‖y − t‖² − κ Σ ln yᵢ on y > 0; minimiser yᵢ = (tᵢ + √(tᵢ² + 4κ))/2.

    ``max_step`` plays CCD: the largest fraction keeping every yᵢ ≥ 0.1 of its current value.
    """

    def __init__(self, t, kappa):
        self.t, self.kappa = t, kappa
        self.visited = []

    def energy(self, y):
        self.visited.append(y.copy())
        if np.any(y <= 0):
            return np.inf
        return 0.5 * np.sum((y - self.t) ** 2) - self.kappa * np.sum(np.log(y))

    def gradient(self, y):
        return y - self.t - self.kappa / y

    def gradient_hessian(self, y):
        return self.gradient(y), sp.diags(1.0 + self.kappa / y**2).tocsr()

    def max_step(self, y, dy):
        shrink = dy < 0
        if not shrink.any():
            return 1.0
        return float(min(1.0, np.min(-0.9 * y[shrink] / dy[shrink])))

    def displacement_norm(self, dy):
        return float(np.abs(dy).max())

    def accept(self, y):
        return False


@pytest.mark.parametrize("kind", ["auto", "splu"])
def test_minimiser_reached_and_every_iterate_feasible(kind):
    t = np.array([-3.0, -0.5, 0.2, 2.0])
    problem = LogBarrierProblem(t, 1e-3)
    y0 = np.full(4, 1.0)
    result = minimize(problem, y0, dt=1.0, tolerance=1e-10, max_iterations=60, max_halvings=40,
                      armijo=1e-4, solver=SPDSolver(kind))
    assert result.converged
    assert np.allclose(result.y, (t + np.sqrt(t**2 + 4e-3)) / 2, rtol=1e-8)
    assert all(np.all(y > 0) for y in problem.visited)  # the CCD start keeps the iterates feasible
    assert result.factorizations <= result.iterations


def test_iteration_cap_is_reported_not_hidden():
    problem = LogBarrierProblem(np.array([-3.0]), 1e-6)
    result = minimize(problem, np.array([5.0]), dt=1.0, tolerance=1e-12, max_iterations=2,
                      max_halvings=40, armijo=1e-4, solver=SPDSolver("splu"))
    assert not result.converged and result.iterations == 2


def test_non_finite_gradient_raises():
    class Broken(LogBarrierProblem):
        def gradient_hessian(self, y):
            g, H = super().gradient_hessian(y)
            return g * np.nan, H

    with pytest.raises(SimulationError, match="gradient .* not finite"):
        minimize(Broken(np.array([1.0]), 1e-3), np.array([2.0]), dt=1.0, tolerance=1e-9,
                 max_iterations=5, max_halvings=10, armijo=1e-4, solver=SPDSolver("splu"))


def test_pardiso_loads_the_wheels_mkl_runtime_and_leaves_the_environment_alone():
    """The MKL runtime is found from the ``mkl`` wheel's file list (pypardiso's own search globs
    the whole environment for every solver) and PARDISO solves with it."""
    import ctypes
    import os

    from toolphys.sim.newton import mkl_runtime_library

    library = mkl_runtime_library()
    assert library is not None and os.path.isfile(library)
    assert hasattr(ctypes.CDLL(library), "pardiso")
    before = os.environ.get("PYPARDISO_MKL_RT")
    rng = np.random.default_rng(0)
    A = sp.random(40, 40, density=0.1, random_state=rng)
    H = (A @ A.T + sp.eye(40)).tocsr()
    b = rng.standard_normal(40)
    x = SPDSolver("pardiso").factorize(H)(b)
    np.testing.assert_allclose(H @ x, b, atol=1e-12)
    assert os.environ.get("PYPARDISO_MKL_RT") == before


@pytest.mark.parametrize("decades", [1.5, 4.5])
def test_pardiso_solves_spd_systems_directly_and_refines_only_perturbed_pivots(decades):
    """SPD systems scaled over ``decades`` (condition numbers ~1e6 and ~1e12), refactorised with
    new values on the same pattern (the symbolic analysis reused): the backward error stays at
    1e-12; on the milder one PARDISO performs no refinement step (``iparm(7)``), on the harsher
    it perturbs pivots and then refines by itself (``iparm(8) = 0``)."""
    rng = np.random.default_rng(1)
    n = 300
    A = sp.random(n, n, density=0.02, random_state=rng)
    scales = sp.diags(np.logspace(0, decades, n))
    solver = SPDSolver("pardiso")
    for stiffness in (1.0, 7.0):
        H = (scales @ (stiffness * A @ A.T + 1e-3 * sp.eye(n)) @ scales).tocsr()
        b = rng.standard_normal(n)
        x = solver.factorize(H)(b)
        backward = np.linalg.norm(H @ x - b) / (sp.linalg.norm(H, 1) * np.linalg.norm(x, 1) + np.linalg.norm(b, 1))
        assert backward < 1e-12
        if decades < 2:
            assert solver._pardiso.get_iparm(7) == 0
