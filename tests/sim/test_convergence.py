r"""Mesh-refinement convergence of the FEM: a bar hanging under its own weight (issue #23).

In the habit of scikit-fem's ``test_convergence.py``: a problem with a known solution, solved on
a sequence of meshes, and the error required to fall at the rate the elements promise.

The problem
-----------
A vertical bar of length L and square cross-section A = a², density ρ, Young's modulus E and
Poisson's ratio ν = 0, is clamped at its top face and hangs under gravity g. With s the depth
below the support, the downward displacement is

    u(s) = ρ g (2 L s − s²) / (2 E),        u(L) = ρ g L² / (2 E)   (the tip),

the strain ε(s) = u'(s) = ρ g (L − s) / E, and the support carries the whole weight ρ g A L.

Why the 1-D solution is exact here
----------------------------------
* ν = 0 (λ = 0): in linear elasticity u = u(s) e_z gives σ = 2μ ε = E ε_zz e_z e_zᵀ, so the
  lateral faces are traction-free, the clamp (u = 0 on the top face) is compatible, and
  dσ_zz/ds + ρ g = 0 holds: the 1-D field is an exact 3-D solution.
* The project's stable Neo-Hookean (``toolphys.kernels.elasticity``) with λ = 0 has, for the
  uniaxial stretch F = diag(1, 1, 1 + ε), the energy density Ψ = μ ε² = E ε²/2 and the axial
  first Piola–Kirchhoff stress P_zz = 2μ ε = E ε *exactly* (not only to first order): with gravity
  acting on the reference mass (a Lagrangian load), u(s) above solves the nonlinear problem too,
  but for a lateral stress P_xx = P_yy = μ ε². Its effect on u is O(ε²) relative; with
  ρ g L / E ≈ 1e-4 here that is ≈ 1e-8, far below the discretisation errors measured.

What is solved
--------------
The static equilibrium minimises the total potential Π(x) = Σ_e V_e Ψ(F_e) + Σ_i m_i g (z_i − Z_i)
over the free vertices (the top face fixed), with the project's kernels (per-tet energy, gradient
and Hessian, lumped mass, CSR assembly) and its projected Newton solver
(`toolphys.sim.newton.minimize`). For linear tets the lumped gravity load m_i g equals the
consistent load ∫ ρ g φ_i dV, so this is the Galerkin solution. The mesh is a 2 × 2 × N grid of
boxes, six Kuhn tets each, mirrored in x and y (`tests.sim.tet_grids.mirrored_box_tets`), refined
along the bar: N = 2, 4, 8, 16 (h = L/N).

Why the mirrored mesh: on the plain Kuhn column (`box_tets(1, 1, N)`, every box's tets around
the same main diagonal) the consistent load on the free end face is 3 : 1 : 1 : 1 over its four
corners where a uniform traction-free end needs 2 : 1 : 1 : 2 (its face triangulation's area
weights); the difference is a moment that bends the bar, and refining only along it does not
remove it (measured: tip corners ±3–4 % off, L2 error 12–18 % at N = 2…16, not converging). The
mirrored mesh is symmetric about the bar's axis planes, so that load has no moment; what is
left is a self-equilibrated load on the end face, ∝ h, whose effect stays near the tip.

Expected rates and laws
-----------------------
* L2 norm of the displacement error, over the bar: O(h²) for linear (P1) tetrahedra on a smooth
  solution. Asserted: measured order ≥ 1.8 at each halving (measured ≈ 2.00).
* H1 seminorm (displacement-gradient error): O(h). Asserted: order ≥ 0.9 (measured ≈ 1.00).
* Tip displacement ρ g L² / (2 E), as the bar's end displacement is in 1-D theory, the mean of
  u_z over the end face. It is *exact* at every resolution (to the solver's tolerance: measured
  ≤ 1e-9 relative, asserted 1e-8), and so is
  the face mean at every node plane: with ν = 0 and every vertex on a node plane, testing the
  Galerkin equations with the P1 functions w(z) e_z (w piecewise linear in z, constant across the
  bar) gives exactly the 1-D linear-element equations for the face means, and 1-D linear
  elements are exact at the nodes (the Green's function of −E u'' lies in the element space).
  Single tip vertices converge (the end-face warping above, ≈ 0.2 % at N = 2, falls with h).
* The support reaction equals the weight ρ g A L (a law: independent of refinement; it holds to
  the Newton residual, measured ≤ 4e-9 relative, asserted 1e-8).
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from tests.sim.tet_grids import mirrored_box_tets
from toolphys.kernels.assembly import csr_pattern, element_dofs, scatter_element_values
from toolphys.kernels.elasticity import (
    elastic_energy,
    elastic_gradient,
    elastic_gradient_hessian,
    rest_shape,
)
from toolphys.kernels.lumped_mass import lumped_mass
from toolphys.sim.newton import SPDSolver, minimize

L = 0.1  # bar length (m)
WIDTH = 0.01  # side of the square cross-section (m)
RHO = 1000.0  # density (kg/m³)
E = 1e7  # Young's modulus (Pa): ρ g L / E ≈ 1e-4, small strain
NU = 0.0  # Poisson's ratio: no lateral effects, the 1-D solution is exact
G = 9.81  # gravity (m/s²), along −z
CELLS = (2, 4, 8, 16)  # cells along the bar
CROSS = 2  # cells across the bar, in x and in y (even: the mirrored mesh is symmetric)
TOLERANCE = 1e-10  # Newton: largest vertex correction (m), 2e-5 of the tip displacement (the last one is
# still applied, so the result is far closer); smaller is below the energy's round-off for the line search

TIP = RHO * G * L**2 / (2 * E)  # ρ g L² / (2E), the tip's downward displacement (m)
WEIGHT = RHO * G * WIDTH**2 * L  # ρ g A L (N)


def exact_displacement(z):
    """u(s) = ρ g (2 L s − s²) / (2E) downward, s = −z the depth below the support at z = 0 (m)."""
    s = -np.asarray(z)
    return RHO * G * (2 * L * s - s**2) / (2 * E)


def exact_strain(z):
    """ε(s) = du/ds = ρ g (L − s) / E (dimensionless)."""
    return RHO * G * (L + np.asarray(z)) / E


def bar_mesh(n):
    """Rest vertices (m) and positively oriented tets of a WIDTH × WIDTH × L bar hanging from
    z = 0 down to z = −L: CROSS × CROSS × ``n`` boxes, six Kuhn tets each, mirrored in x and y."""
    vertices, tets = mirrored_box_tets(CROSS, CROSS, n, spacing=(WIDTH / CROSS, WIDTH / CROSS, L / n))
    return vertices - np.array([0.0, 0.0, L]), tets


class HangingBar:
    """The total potential Π over the free vertices as a `toolphys.sim.newton.NewtonProblem`."""

    def __init__(self, vertices, tets):
        self.rest = vertices
        self.tets = tets
        self.Dm_inv, self.volume = rest_shape(vertices, tets)
        assert np.all(self.volume > 0)
        mu = E / (2 * (1 + NU))
        lam = E * NU / ((1 + NU) * (1 - 2 * NU))
        self.mu = np.full(len(tets), mu)
        self.lam = np.full(len(tets), lam)
        self.mass = lumped_mass(len(vertices), tets, self.volume, np.full(len(tets), RHO))
        self.fixed = np.isclose(vertices[:, 2], 0.0)
        self.free_dofs = np.flatnonzero(np.repeat(~self.fixed, 3))
        # ∂/∂x of the gravity term Σ m_i g (z_i − Z_i): m_i g on every z DOF (N)
        self.gravity_gradient = np.zeros(3 * len(vertices))
        self.gravity_gradient[2::3] = self.mass * G
        dofs = element_dofs(tets, 0)
        rows = np.repeat(dofs, 12, axis=1).ravel()
        cols = np.tile(dofs, (1, 12)).ravel()
        self.indptr, self.indices, self.slot = csr_pattern(rows, cols, 3 * len(vertices))

    def positions(self, y):
        x = self.rest.ravel().copy()
        x[self.free_dofs] = y
        return x.reshape(-1, 3)

    def full_gradient(self, x):
        """∂Π/∂x over every DOF (N), the fixed ones included."""
        return elastic_gradient(x, self.tets, self.Dm_inv, self.volume, self.mu, self.lam) + self.gravity_gradient

    def energy(self, y):
        x = self.positions(y)
        elastic = elastic_energy(x, self.tets, self.Dm_inv, self.volume, self.mu, self.lam)
        return elastic + float(self.gravity_gradient @ (x - self.rest).ravel())

    def gradient(self, y):
        return self.full_gradient(self.positions(y))[self.free_dofs]

    def gradient_hessian(self, y):
        x = self.positions(y)
        # PSD-projected per-tet Hessians, as the simulator uses them
        grad, hess = elastic_gradient_hessian(x, self.tets, self.Dm_inv, self.volume, self.mu, self.lam, True)
        data = np.zeros(len(self.indices))
        scatter_element_values(data, self.slot, hess)
        n = 3 * len(self.rest)
        H = sp.csr_matrix((data, self.indices, self.indptr), shape=(n, n))
        return (grad + self.gravity_gradient)[self.free_dofs], H[self.free_dofs][:, self.free_dofs].tocsr()

    def max_step(self, y, dy):
        return 1.0  # no contact: every step is admissible

    def displacement_norm(self, dy):
        return float(np.max(np.abs(dy)))

    def accept(self, y):
        return False


def solve(n):
    """The static equilibrium of the bar with ``n`` cells: (problem, deformed positions, Newton result)."""
    problem = HangingBar(*bar_mesh(n))
    y0 = problem.rest.ravel()[problem.free_dofs]
    result = minimize(problem, y0, dt=1.0, tolerance=TOLERANCE, max_iterations=20, max_halvings=30,
                      armijo=1e-4, solver=SPDSolver("splu"))
    assert result.converged, f"Newton did not converge on {n} cells (residual {result.residual:.3e} m)"
    return problem, problem.positions(result.y), result


def _tet_quadrature(order=4):
    """Barycentric points (q, 4) and weights (q,) summing to 1, exact on a tet for polynomials of
    degree ≤ 2·order − 3 (collapsed Gauss–Legendre, the Duffy map (u, v, w) ↦ tet)."""
    t, w = np.polynomial.legendre.leggauss(order)
    t, w = (t + 1) / 2, w / 2
    u, v, s = (a.ravel() for a in np.meshgrid(t, t, t, indexing="ij"))
    weight = np.einsum("i,j,k->ijk", w, w, w).ravel() * (1 - u) ** 2 * (1 - v) * 6
    x, y = u, v * (1 - u)
    z = s * (1 - u) * (1 - v)
    return np.stack([1 - x - y - z, x, y, z], axis=1), weight


def errors(problem, x):
    """(L2 error of the displacement, H1-seminorm error, L2 norm of the exact field): exact
    integrals over the bar of the P1 field against the analytic one (quadrature exact on the
    degree-4 integrands)."""
    bary, weight = _tet_quadrature()
    u_h = (x - problem.rest)[problem.tets]  # (m, 4, 3) nodal displacements per tet
    z = np.einsum("qv,mv->mq", bary, problem.rest[problem.tets][:, :, 2])  # quadrature points' z
    u_exact = np.zeros(z.shape + (3,))
    u_exact[..., 2] = -exact_displacement(z)  # downward
    diff = np.einsum("qv,mva->mqa", bary, u_h) - u_exact
    l2 = np.sqrt(np.einsum("m,q,mqa->", problem.volume, weight, diff**2))
    norm = np.sqrt(np.einsum("m,q,mqa->", problem.volume, weight, u_exact**2))
    # displacement gradient: constant per tet for P1; the exact one has only ∂u_z/∂z
    grad_h = np.einsum("mva,mvb->mab", u_h, _shape_gradients(problem.Dm_inv))
    grad_exact = np.zeros(z.shape + (3, 3))
    grad_exact[..., 2, 2] = exact_strain(z)  # u_z = −u(s) with s = −z: ∂u_z/∂z = u'(s) = ε
    h1 = np.sqrt(np.einsum("m,q,mqab->", problem.volume, weight, (grad_h[:, None] - grad_exact) ** 2))
    return l2, h1, norm


def _shape_gradients(Dm_inv):
    """∇φ_v of every tet's four P1 shape functions (m, 4, 3) in 1/m (rows of `tet_shape_weights`)."""
    W = np.empty((len(Dm_inv), 4, 3))
    W[:, 1:] = Dm_inv
    W[:, 0] = -Dm_inv.sum(axis=1)
    return W


def plane_means(problem, x):
    """Depths s_k (m) of the node planes, from the support down, and the means over them of the
    downward displacement (m): ∫ u dA / A over each plane's triangles (exact for the P1 field)."""
    faces = problem.tets[:, [[0, 1, 2], [0, 1, 3], [0, 2, 3], [1, 2, 3]]].reshape(-1, 3)
    z = problem.rest[:, 2]
    faces = np.unique(np.sort(faces[np.ptp(z[faces], axis=1) == 0.0], axis=1), axis=0)  # triangles in a plane
    p = problem.rest[faces]
    area = 0.5 * np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1)
    down = -(x - problem.rest)[:, 2]
    levels, plane = np.unique(z[faces[:, 0]], return_inverse=True)
    means = np.bincount(plane, area * down[faces].mean(axis=1)) / np.bincount(plane, area)
    return -levels[::-1], means[::-1]


@pytest.fixture(scope="module")
def study():
    """Every refinement level: cells, h, node-plane means, tip vertices, L2 and H1 errors, reaction."""
    rows = []
    for n in CELLS:
        problem, x, result = solve(n)
        depth, means = plane_means(problem, x)
        l2, h1, norm = errors(problem, x)
        # the support's force on the clamped vertices: ∂Π/∂x there (the equilibrium of those vertices)
        reaction = problem.full_gradient(x).reshape(-1, 3)[problem.fixed].sum(axis=0)
        rows.append({
            "n": n, "h": L / n, "depth": depth, "means": means,
            "tip_vertices": -(x - problem.rest)[np.isclose(problem.rest[:, 2], -L), 2],
            "l2": l2 / norm, "h1": h1, "reaction": reaction, "iterations": result.iterations,
        })
    return rows


def _orders(study, key):
    """Measured convergence orders log(e_k / e_{k+1}) / log(h_k / h_{k+1}) between successive levels."""
    values = np.array([row[key] for row in study])
    h = np.array([row["h"] for row in study])
    return np.log(values[:-1] / values[1:]) / np.log(h[:-1] / h[1:])


def test_quadrature_integrates_degree_five_exactly():
    from math import factorial

    bary, weight = _tet_quadrature()
    # ∫_T x^a y^b z^c dV / |T| on the unit tet = 6 a! b! c! / (a + b + c + 3)!
    for a, b, c in [(0, 0, 0), (1, 0, 0), (2, 1, 0), (4, 0, 0), (1, 2, 2), (0, 0, 5), (2, 2, 1)]:
        value = weight @ (bary[:, 1] ** a * bary[:, 2] ** b * bary[:, 3] ** c)
        assert value == pytest.approx(6 * factorial(a) * factorial(b) * factorial(c) / factorial(a + b + c + 3), rel=1e-12)


def test_the_mesh_is_layered_and_symmetric():
    """Every vertex on a node plane, and the mesh mapped onto itself by the mirror x ↦ a − x."""
    vertices, tets = bar_mesh(4)
    assert np.unique(vertices[:, 2]).size == 5
    key = {tuple(np.round(v / WIDTH * 4 * CROSS).astype(int)) for v in vertices}
    mirrored = vertices * np.array([-1.0, 1.0, 1.0]) + np.array([WIDTH, 0.0, 0.0])
    index = {tuple(np.round(v / WIDTH * 4 * CROSS).astype(int)): i for i, v in enumerate(mirrored)}
    assert set(index) == key
    image = np.array([index[tuple(np.round(v / WIDTH * 4 * CROSS).astype(int))] for v in vertices])
    assert {tuple(sorted(t)) for t in image[tets]} == {tuple(sorted(t)) for t in tets}


def test_small_strain_setting():
    assert RHO * G * L / E < 1e-3 and NU == 0.0


def test_tip_displacement_is_the_analytic_one(study):
    """The end face's mean displacement is ρ g L² / (2E) at every resolution, and every node
    plane's mean is u(s_k) (the Galerkin equations reduce to 1-D linear elements, exact at nodes)."""
    for row in study:
        assert row["depth"][-1] == pytest.approx(L) and row["means"][-1] == pytest.approx(TIP, rel=1e-8), row["n"]
        assert np.allclose(row["means"], exact_displacement(-row["depth"]), rtol=0.0, atol=1e-8 * TIP), row["n"]


def test_tip_vertices_converge_to_the_analytic_tip(study):
    """Single end-face vertices carry the end's local warping: small, and falling with h."""
    worst = np.array([np.max(np.abs(row["tip_vertices"] / TIP - 1.0)) for row in study])
    assert worst[0] < 3e-3 and np.all(np.diff(worst) < 0.0), worst


def test_l2_error_falls_at_second_order(study):
    """‖u − u_h‖_L2 / ‖u‖_L2 = O(h²) for linear tetrahedra."""
    orders = _orders(study, "l2")
    assert np.all(orders >= 1.8), orders
    assert study[-1]["l2"] < 2e-3


def test_gradient_error_falls_at_first_order(study):
    """|u − u_h|_H1 = O(h) for linear tetrahedra."""
    orders = _orders(study, "h1")
    assert np.all(orders >= 0.9), orders


def test_support_reaction_is_the_weight(study):
    """Σ over the clamped vertices of the support's force = (0, 0, ρ g A L), at every resolution."""
    for row in study:
        assert row["reaction"][2] == pytest.approx(WEIGHT, rel=1e-8), row["n"]
        assert np.all(np.abs(row["reaction"][:2]) < 1e-10 * WEIGHT), row["n"]


def test_newton_converges_in_a_few_steps(study):
    """Small strain makes the problem nearly quadratic: a few Newton steps reach the tolerance."""
    assert all(row["iterations"] <= 4 for row in study), [row["iterations"] for row in study]
