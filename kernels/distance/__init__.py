"""Squared distances between primitive pairs, with gradients and Hessians (ipc-toolkit names).

One module per primitive pair: :mod:`.point_point`, :mod:`.point_line`, :mod:`.point_edge`,
:mod:`.point_plane`, :mod:`.point_triangle`, :mod:`.line_line`, :mod:`.edge_edge`,
:mod:`.edge_edge_mollifier`; the interior cases share :mod:`.affine_projection`. All distances
are squared (m²); gradients are flat over the stacked points, Hessians square.
"""

from .edge_edge import edge_edge_distance, edge_edge_distance_gradient, edge_edge_distance_hessian
from .edge_edge_mollifier import (
    edge_edge_cross_squarednorm,
    edge_edge_cross_squarednorm_gradient,
    edge_edge_cross_squarednorm_hessian,
    edge_edge_mollifier,
    edge_edge_mollifier_gradient,
    edge_edge_mollifier_hessian,
    edge_edge_mollifier_threshold,
)
from .line_line import line_line_distance, line_line_distance_gradient, line_line_distance_hessian
from .point_edge import (
    point_edge_distance,
    point_edge_distance_gradient,
    point_edge_distance_hessian,
)
from .point_line import (
    point_line_distance,
    point_line_distance_gradient,
    point_line_distance_hessian,
)
from .point_plane import (
    point_plane_distance,
    point_plane_distance_gradient,
    point_plane_distance_hessian,
    point_plane_signed_distance,
    point_triangle_plane_distance,
    point_triangle_plane_distance_gradient,
    point_triangle_plane_distance_hessian,
)
from .point_point import (
    point_point_distance,
    point_point_distance_gradient,
    point_point_distance_hessian,
)
from .point_triangle import (
    point_triangle_distance,
    point_triangle_distance_gradient,
    point_triangle_distance_hessian,
)

__all__ = [
    "point_point_distance", "point_point_distance_gradient", "point_point_distance_hessian",
    "point_line_distance", "point_line_distance_gradient", "point_line_distance_hessian",
    "point_edge_distance", "point_edge_distance_gradient", "point_edge_distance_hessian",
    "point_plane_signed_distance",
    "point_plane_distance", "point_plane_distance_gradient", "point_plane_distance_hessian",
    "point_triangle_plane_distance", "point_triangle_plane_distance_gradient",
    "point_triangle_plane_distance_hessian",
    "point_triangle_distance", "point_triangle_distance_gradient",
    "point_triangle_distance_hessian",
    "line_line_distance", "line_line_distance_gradient", "line_line_distance_hessian",
    "edge_edge_distance", "edge_edge_distance_gradient", "edge_edge_distance_hessian",
    "edge_edge_cross_squarednorm", "edge_edge_cross_squarednorm_gradient",
    "edge_edge_cross_squarednorm_hessian", "edge_edge_mollifier_threshold",
    "edge_edge_mollifier", "edge_edge_mollifier_gradient", "edge_edge_mollifier_hessian",
]
