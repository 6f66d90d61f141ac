"""Our contact kernels against ipc-toolkit (``ipctk``) on the same collision set, timed in one run.

Compared like with like: both sides build the active set of the same surface at the same
configuration: the surface vertices only (ipctk would also collide interior vertices as points),
every body self-colliding (ipctk has no per-body filter), no table plane (ipctk 1.6.1's
``CollisionMesh.planes`` yields no plane–vertex pairs in ``NormalCollisions.build``), then
evaluate the barrier
gradient and the PSD-projected Hessian (``PSDProjectionMethod.CLAMP``, as ours); and both compute
the collision-free step size of the same sweep (ipctk with its default Tight-Inclusion CCD, and
with its additive CCD, the algorithm ours implements). ipctk runs on ``threads`` threads; ours is
single-threaded numba. Each timing is the best of ``repeats`` runs after one warm-up run.
"""

from __future__ import annotations

import time

import numpy as np

from toolphys.errors import SimulationError
from toolphys.sim.collision_mesh import CollisionMesh
from toolphys.sim.normal_collisions import BarrierContact

__all__ = ["compare_with_ipctk"]


def _best_time(fn, repeats):
    fn()
    best = np.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def compare_with_ipctk(mesh: CollisionMesh, x0, x1, dhat: float, *, repeats: int = 5,
                       threads: int = 1) -> dict:
    """Time our barrier gradient + Hessian and CCD step size against ipctk's.

    Parameters
    ----------
    mesh : CollisionMesh
        The scene's collision mesh (restricted to its surface vertices, body filters lifted
        and the table dropped for the comparison).
    x0, x1 : (n, 3) array
        Configuration of the active set and end of the CCD sweep ``x0 → x1`` (m).
    dhat : float
        Activation distance (m).
    repeats : int
        Timed runs per measurement (the best is kept).
    threads : int
        ipctk's thread count (``ipctk.set_num_threads``).

    Returns
    -------
    dict
        ``pairs`` (ours) and ``ipctk_pairs``; seconds ``ours_barrier_s``, ``ipctk_barrier_s``
        (set build + gradient + Hessian), their ratio ``barrier_time_ratio`` (ours/ipctk);
        ``ours_stepsize_s``, ``ipctk_stepsize_s`` (Tight-Inclusion), ``ipctk_additive_stepsize_s``,
        ratios ``stepsize_time_ratio`` and ``stepsize_time_ratio_additive``; the step sizes
        ``ours_stepsize``, ``ipctk_stepsize``; relative differences ``energy_rel_diff``,
        ``gradient_rel_diff``, ``hessian_rel_diff``.
    """
    try:
        import ipctk
    except ImportError as err:  # the dev extra
        raise SimulationError("compare_with_ipctk needs ipctk (pip install 'toolphys[dev]')") from err
    import scipy.sparse as sp

    surface = np.unique(np.concatenate([mesh.faces.ravel(), mesh.edges.ravel()]))
    local = np.full(mesh.num_vertices, -1, dtype=np.int32)
    local[surface] = np.arange(surface.size, dtype=np.int32)
    faces, edges = local[mesh.faces], local[mesh.edges]
    x0 = np.ascontiguousarray(np.asarray(x0, dtype=np.float64)[surface])
    x1 = np.ascontiguousarray(np.asarray(x1, dtype=np.float64)[surface])
    rest = x0 if mesh.rest_positions is None else np.ascontiguousarray(mesh.rest_positions[surface])
    n_bodies = mesh.self_contact.shape[0]
    open_mesh = CollisionMesh(
        faces=faces, edges=edges, vertex_body=mesh.vertex_body[surface],
        self_contact=np.ones(n_bodies, dtype=bool), plane_bodies=np.zeros(n_bodies, dtype=bool),
        plane_z=mesh.plane_z, rest_positions=rest,
    )
    ours = BarrierContact(open_mesh, dhat)
    cm = ipctk.CollisionMesh(np.asfortranarray(rest), np.asfortranarray(edges), np.asfortranarray(faces))
    X0, X1 = np.asfortranarray(x0), np.asfortranarray(x1)
    potential = ipctk.BarrierPotential(dhat, 1.0)
    previous_threads = ipctk.get_num_threads()
    ipctk.set_num_threads(int(threads))
    try:
        def ours_barrier():
            cs = ours.build(x0)
            return cs, cs.gradient(x0), cs.hessian(x0)

        def ipctk_barrier():
            nc = ipctk.NormalCollisions()
            nc.build(cm, X0, dhat)
            return (nc, potential.gradient(nc, cm, X0),
                    potential.hessian(nc, cm, X0, ipctk.PSDProjectionMethod.CLAMP))

        t_ours, (cs, g, (r, c, v)) = _best_time(ours_barrier, repeats)
        t_ref, (nc, g_ref, H_ref) = _best_time(ipctk_barrier, repeats)
        t_ccd, step = _best_time(lambda: ours.collision_free_stepsize(x0, x1), repeats)
        t_ccd_ref, step_ref = _best_time(
            lambda: ipctk.compute_collision_free_stepsize(cm, X0, X1), repeats)
        t_ccd_add, _ = _best_time(
            lambda: ipctk.compute_collision_free_stepsize(cm, X0, X1, narrow_phase_ccd=ipctk.AdditiveCCD()),
            repeats)
        e_ref = potential(nc, cm, X0)
    finally:
        ipctk.set_num_threads(previous_threads)
    n = 3 * x0.shape[0]
    H = sp.coo_matrix((v, (r, c)), shape=(n, n)).tocsr()
    dH = abs(H - H_ref.tocsr()).max()
    scale = max(abs(H_ref).max(), 1e-300)

    def rel(a, b):
        return float(np.abs(a - b).max() / max(np.abs(b).max(), 1e-300)) if np.size(b) else 0.0

    return {
        "pairs": cs.num_pairs,
        "ipctk_pairs": len(nc),
        "ours_barrier_s": t_ours,
        "ipctk_barrier_s": t_ref,
        "barrier_time_ratio": t_ours / t_ref,
        "ours_stepsize_s": t_ccd,
        "ipctk_stepsize_s": t_ccd_ref,
        "ipctk_additive_stepsize_s": t_ccd_add,
        "stepsize_time_ratio": t_ccd / t_ccd_ref,
        "stepsize_time_ratio_additive": t_ccd / t_ccd_add,
        "ours_stepsize": float(step),
        "ipctk_stepsize": float(step_ref),
        "energy_rel_diff": abs(cs.energy(x0) - e_ref) / max(abs(e_ref), 1e-300),
        "gradient_rel_diff": rel(g, g_ref),
        "hessian_rel_diff": float(dH / scale),
        "ipctk_threads": int(threads),
    }
