"""Squared distance from a point to an affine subspace, with its exact gradient and Hessian.

Every interior closest-feature distance of IPC is of this form: with points ``x_i`` (m of them)
and coefficients affine in q free parameters ``α``,

    r(x, α) = Σ_i c_i(α) x_i,   c_i(α) = c0_i + Σ_k D_ik α_k,   d(x) = min_α ‖r(x, α)‖²,

e.g. point–line ``r = p − e0 − α(e1 − e0)`` (q = 1), point–plane and line–line (q = 2). With
``r0 = Σ_i c0_i x_i`` and ``t_k = Σ_i D_ik x_i``, ``r = r0 + Σ_k α_k t_k``; the minimiser ``α*``
solves the normal equations ``G α = −Tᵀ r0`` (``G = TᵀT``) and ``d = ‖r(α*)‖²``.

Solving for α. q = 1: ``α = −(t·r0)/(t·t)``. q = 2: not from ``G``, whose determinant
``G00 G11 − G01²`` cancels to a relative error ≈ u/sin² (u = 2⁻⁵³, sin the sine of the angle
between ``t0`` and ``t1``; d was then off by ≈ (u/sin²)² D², 1e−4 D² at sin² = 1e−14), but by
Cramer's rule with the normal ``n = t0 × t1`` (:func:`plane_coordinates`): writing
``r0 = β0 t0 + β1 t1 + γ n`` and dotting with ``t1 × n`` and ``n × t0`` (each orthogonal to two
of the three vectors; ``t0·(t1 × n) = t1·(n × t0) = n·n``),

    α0 = −β0 = −(r0·(t1 × n))/(n·n),   α1 = −β1 = −(r0·(n × t0))/(n·n),

and ``n·n = det G`` (Lagrange's identity) is the accurate determinant (relative error ≈ u/sin).

The residual. ``r0 + α0 t0 + α1 t1`` carries the rounding of ``α`` as an in-plane error
≈ u‖r0‖/sin along the (nearly common) direction of ``t0, t1``, i.e. orthogonal to the true
``r``: harmless to ``‖r‖²`` in units of D² (its square, ≤ 1e−18 D² at sin² = 1e−14), but not
relative to a small d, nor in ``r`` itself, which enters the derivatives. So it is projected
onto the normal,

    r = ((r̃·n)/(n·n)) n,   r̃ = r0 + α0 t0 + α1 t1,   d = ‖r‖²,

which leaves only the tilt of the computed ``n`` (≈ u/sin) and O(u D) rounding: d is off by
≈ 2 u D √d + (u/sin)² d, relative to d as accurate as the classifier's distance
(:mod:`toolphys.kernels.distance_type`), where the plane formula ``(r0·n)²/(n·n)`` would be
off by ≈ √d D u/sin. Measured on nearly parallel and sliver configurations down to
sin² = 1e−14: ≤ 1e−17 D² (line–line), ≤ 6e−16 D² (point–plane).

Derivatives. The envelope theorem gives ``∂d/∂x_i = 2 c_i(α*) r`` and the implicit-function
theorem the Hessian

    H = f_xx − f_xα f_αα⁻¹ f_αx,   f_xx[i,j] = 2 c_i c_j I,   f_αα = 2G,
    F[(i,a), k] = (f_xα)[(i,a), k] = 2 (c_i t_k[a] + D_ik r[a]).

For q = 2, ``G⁻¹ = adj G/(n·n)`` with ``adj G`` the Gram matrix of ``(t1, −t0)``, so with the
3-vectors ``g_(i,a) = F[(i,a),0] t1 − F[(i,a),1] t0``

    H[(i,a),(j,b)] = 2 c_i c_j δ_ab − (g_(i,a)·g_(j,b)) / (2 n·n);

``F adj(G) Fᵀ`` formed from the entries of ``G`` would cancel (relative error u/sin²) where ``g``
is small (distance ≲ sin·D), as would ``G``'s determinant. For q = 1 the last term is
``F[(i,a),0] F[(j,b),0] / (2 t·t)``. Measured against the exact derivatives (rational
arithmetic) down to sin² = 1e−14, the gradient and Hessian are off by at most ≈ 1.3 times
what the exact ones change by when the points move by u·D (the Gram solve: up to 4e13 and
3e17 times).

Units: positions in m, d in m², gradient in m, Hessian dimensionless.
"""

import numpy as np
from numba import njit

__all__ = [
    "plane_coordinates",
    "affine_projection_distance",
    "affine_projection_distance_gradient",
    "affine_projection_distance_hessian",
]


@njit(cache=True)
def _plane_coordinates_and_normal(w, u, v):
    """``(b1, b2, n0, n1, n2, n·n)``: :func:`plane_coordinates` and the normal ``n = u × v``."""
    n0 = u[1] * v[2] - u[2] * v[1]
    n1 = u[2] * v[0] - u[0] * v[2]
    n2 = u[0] * v[1] - u[1] * v[0]
    nn = n0 * n0 + n1 * n1 + n2 * n2
    # (w × v)·n and (u × w)·n
    b1 = ((w[1] * v[2] - w[2] * v[1]) * n0 + (w[2] * v[0] - w[0] * v[2]) * n1
          + (w[0] * v[1] - w[1] * v[0]) * n2) / nn
    b2 = ((u[1] * w[2] - u[2] * w[1]) * n0 + (u[2] * w[0] - u[0] * w[2]) * n1
          + (u[0] * w[1] - u[1] * w[0]) * n2) / nn
    return b1, b2, n0, n1, n2, nn


@njit(cache=True)
def plane_coordinates(w, u, v):
    """Coordinates of the orthogonal projection of ``w`` onto ``span(u, v)``, by cross products.

    Parameters
    ----------
    w, u, v : (3,) float64 arrays or 3-tuples
        The vector to project and the two spanning vectors (any units, say m).

    Returns
    -------
    b1, b2 : float
        ``w = b1 u + b2 v + γ n`` with ``n = u × v``:
        ``b1 = ((w × v)·n)/(n·n)``, ``b2 = ((u × w)·n)/(n·n)``.
    nn : float
        ``n·n = (u·u)(v·v) − (u·v)²``, the Gram determinant (units of ``u``⁴).

    Notes
    -----
    Unlike the Gram normal equations, whose determinant cancels for nearly parallel ``u, v``
    (relative error ≈ 2⁻⁵³/sin²), ``n·n`` is accurate to ≈ 2⁻⁵³/sin and so is the in-plane
    projection ``b1 u + b2 v`` (module docstring). Undefined (division by zero) for exactly
    parallel or zero ``u, v``. No allocation.
    """
    b1, b2, _, _, _, nn = _plane_coordinates_and_normal(w, u, v)
    return b1, b2, nn


@njit(cache=True)
def _solve_projection(X, c0, D):
    """``(c, r, T, det)``: coefficients ``c(α*)`` (m,), residual ``r`` (3,), spanning vectors
    ``T`` (3, q) and the Gram determinant (``t·t`` or ``n·n``) at the minimiser."""
    m = X.shape[0]
    q = D.shape[1]
    r0 = np.zeros(3)
    T = np.zeros((3, q))
    for i in range(m):
        for a in range(3):
            r0[a] += c0[i] * X[i, a]
            for k in range(q):
                T[a, k] += D[i, k] * X[i, a]
    alpha = np.zeros(q)
    if q == 1:
        det = T[0, 0] * T[0, 0] + T[1, 0] * T[1, 0] + T[2, 0] * T[2, 0]
        alpha[0] = -(T[0, 0] * r0[0] + T[1, 0] * r0[1] + T[2, 0] * r0[2]) / det
        r = r0 + T @ alpha
    else:
        b0, b1, n0, n1, n2, det = _plane_coordinates_and_normal(r0, T[:, 0], T[:, 1])
        alpha[0] = -b0
        alpha[1] = -b1
        r = r0 + T @ alpha
        # drop the residual's in-plane rounding (≈ u‖r0‖/sin along the lines): r = (r·n/n·n) n
        s = (r[0] * n0 + r[1] * n1 + r[2] * n2) / det
        r[0] = s * n0
        r[1] = s * n1
        r[2] = s * n2
    c = c0 + D @ alpha
    return c, r, T, det


@njit(cache=True)
def affine_projection_distance(X, c0, D):
    """Squared distance to the affine subspace (module docstring).

    Parameters
    ----------
    X : (m, 3) float64
        The points, in m.
    c0 : (m,) float64
        Coefficients at ``α = 0``.
    D : (m, q) float64
        Coefficients of the q ≤ 2 parameters.

    Returns
    -------
    float
        ``d = min_α ‖Σ_i c_i(α) x_i‖² = ‖r‖²`` in m², ``r = r0 + T α*``; for q = 2 ``α*`` by
        Cramer's rule with ``n = t0 × t1`` and ``r`` projected onto ``n``,
        ``r = ((r̃·n)/(n·n)) n``.
    """
    _, r, _, _ = _solve_projection(X, c0, D)
    return r @ r


@njit(cache=True)
def affine_projection_distance_gradient(X, c0, D):
    """Gradient (3m,) of :func:`affine_projection_distance`, in m: ``∂d/∂x_i = 2 c_i(α*) r``."""
    c, r, _, _ = _solve_projection(X, c0, D)
    m = X.shape[0]
    g = np.empty(3 * m)
    for i in range(m):
        for a in range(3):
            g[3 * i + a] = 2.0 * c[i] * r[a]
    return g


@njit(cache=True)
def affine_projection_distance_hessian(X, c0, D):
    """Hessian (3m, 3m) of :func:`affine_projection_distance`, dimensionless.

    ``H[(i,a),(j,b)] = 2 c_i c_j δ_ab − (g_(i,a)·g_(j,b)) / (2 n·n)`` with
    ``g_(i,a) = F[(i,a),0] t1 − F[(i,a),1] t0``, ``F[(i,a),k] = 2 (c_i t_k[a] + D_ik r[a])``
    (q = 2; for q = 1 ``− F[(i,a),0] F[(j,b),0] / (2 t·t)``); see the module docstring.
    """
    c, r, T, det = _solve_projection(X, c0, D)
    m = X.shape[0]
    q = D.shape[1]
    n = 3 * m
    H = np.zeros((n, n))
    for i in range(m):
        for j in range(m):
            v = 2.0 * c[i] * c[j]
            for a in range(3):
                H[3 * i + a, 3 * j + a] = v
    # H -= g gᵀ / (2 det) with g = F (q = 1) or g = F B, adj G = B Bᵀ, B = [t1, −t0]ᵀ (q = 2)
    g = np.zeros((n, 3))
    for i in range(m):
        for a in range(3):
            p = 3 * i + a
            f0 = 2.0 * (c[i] * T[a, 0] + D[i, 0] * r[a])
            if q == 1:
                g[p, 0] = f0
            else:
                f1 = 2.0 * (c[i] * T[a, 1] + D[i, 1] * r[a])
                for b in range(3):
                    g[p, b] = f0 * T[b, 1] - f1 * T[b, 0]
    H -= (g @ g.T) / (2.0 * det)
    return H
