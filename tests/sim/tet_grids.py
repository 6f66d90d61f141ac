"""Small structured tet meshes for fracture tests (a box of cubes, six Kuhn tets per cube)."""

import numpy as np

KUHN = np.array([[0, 1, 3, 7], [0, 3, 2, 7], [0, 2, 6, 7], [0, 6, 4, 7], [0, 4, 5, 7], [0, 5, 1, 7]])


def box_tets(nx, ny, nz, h=0.01):
    """Vertices (m) and positively oriented tets of an ``nx × ny × nz`` grid of cubes of side h."""
    return _grid_tets(nx, ny, nz, (h, h, h), mirrored=False)


def mirrored_box_tets(nx, ny, nz, spacing=(0.01, 0.01, 0.01)):
    """Vertices (m) and positively oriented tets of an ``nx × ny × nz`` grid of boxes of sides
    ``spacing``, six Kuhn tets per box, the boxes mirrored in x and in y in alternate columns.

    With even ``nx`` and ``ny`` the mesh is symmetric under the reflections through its mid-planes
    ``x = nx hx / 2`` and ``y = ny hy / 2`` (`box_tets` is not: all its boxes share the direction
    of one main diagonal), so a load symmetric about them gives a symmetric discrete solution.
    """
    return _grid_tets(nx, ny, nz, spacing, mirrored=True)


def _grid_tets(nx, ny, nz, spacing, mirrored):
    ids = np.arange((nx + 1) * (ny + 1) * (nz + 1)).reshape(nx + 1, ny + 1, nz + 1)
    g = np.stack(np.meshgrid(np.arange(nx + 1), np.arange(ny + 1), np.arange(nz + 1), indexing="ij"), -1)
    vertices = g.reshape(-1, 3) * np.asarray(spacing, dtype=float)
    tets = []
    for i in range(nx):
        for j in range(ny):
            for k in range(nz):
                fx, fy = (i % 2, j % 2) if mirrored else (0, 0)  # mirror the corner numbering in x, in y
                corner = [ids[i + (a ^ fx), j + (b ^ fy), k + c] for a in (0, 1) for b in (0, 1) for c in (0, 1)]
                tets.extend([[corner[v] for v in t] for t in KUHN])
    tets = np.array(tets)
    p = vertices[tets]
    vol = np.einsum("ij,ij->i", p[:, 1] - p[:, 0], np.cross(p[:, 2] - p[:, 0], p[:, 3] - p[:, 0]))
    tets[vol < 0, 2], tets[vol < 0, 3] = tets[vol < 0, 3].copy(), tets[vol < 0, 2].copy()
    return vertices, tets.astype(np.int32)
