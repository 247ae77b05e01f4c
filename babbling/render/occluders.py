"""The body's own links as flat silhouettes in the image, to draw in front of the marker.

The shapes are :func:`nao_kin.occlusion.occluders`' (the URDF's collision
primitives, meshes by their boxes), placed at the frame's arm and head
postures by the occlusion kernel's own placement
(:func:`nao_kin.occlusion._placement.place_points`,
:func:`~nao_kin.occlusion._placement.object_pose`), then outlined by a few
3-D points each (a box by its 8 corners, a cylinder by two sampled cap
circles, a sphere by the circle of its tangent cone) and projected; a
silhouette is the convex hull of those pixels. Points behind the camera
(depth below :data:`NEAR_M`) are dropped; a shape with fewer than three
points left is skipped.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from babbling.render._cv import cv2
from nao_kin.body import Body
from nao_kin.occlusion import _placement, _segment, occluders

#: Nearest depth a silhouette point may have, m (closer ones are dropped).
NEAR_M = 1e-3
#: Points per sampled circle (cylinder caps, sphere outlines).
CIRCLE_POINTS = 16


class Silhouette(NamedTuple):
    """One shape as the camera sees it.

    Attributes
    ----------
    depth_m : float
        Its nearest point's depth (optical z), m.
    polygon_px : ndarray, shape (k, 2), px
        Its convex outline, full-frame continuous pixels (the centre of pixel
        ``(i, j)`` at ``(i + 0.5, j + 0.5)``, :mod:`nao_kin.camera`).
    behind_marker : bool
        The shape is rigid with the marker and wholly behind its plane (the
        Nao's hand box): it hides the marker only when the camera looks at
        the marker's back.
    name : str
        The geometry object it belongs to.
    """

    depth_m: float
    polygon_px: np.ndarray
    behind_marker: bool
    name: str


def silhouettes(body: Body, q_arm: np.ndarray, q_head: np.ndarray, T_base_cam: np.ndarray,
                K: np.ndarray) -> list[Silhouette]:
    """The silhouettes of ``body``'s occluders in one frame, farthest first.

    Parameters
    ----------
    body : nao_kin.body.Body
    q_arm : ndarray, shape (n_arm,), rad, within the limits
    q_head : ndarray, shape (n_head,), rad, within the limits
    T_base_cam : ndarray, shape (4, 4)
        The optical frame in the base frame (``body.camera_pose(q_head)``).
    K : ndarray, shape (3, 3)
        The camera matrix, px.

    Returns
    -------
    list of Silhouette
        Sorted by decreasing ``depth_m`` (the painter's order).
    """
    occ = occluders(body)
    tab = occ.arrays()
    R_cb = np.asarray(T_base_cam, dtype=np.float64)[:3, :3].T
    t_cb = -R_cb @ np.asarray(T_base_cam, dtype=np.float64)[:3, 3]
    out = []
    if tab.kinds.shape[0]:
        pts, Rs, ts, _ = _placement.scratch(tab.point_depth, tab.point_local, tab.arm_R.shape[0],
                                            tab.shape_moves, tab.centre_local)
        q = np.ascontiguousarray(np.asarray(q_arm, dtype=np.float64)[None, :tab.arm_R.shape[0]])
        _placement.place_points(q, 0, tab.arm_R, tab.arm_t, tab.arm_axes, tab.arm_spec,
                                tab.point_depth, tab.point_local, tab.moving_points, pts, Rs, ts)
        p_cam = pts[0] @ R_cb.T + t_cb
        for s in range(tab.kinds.shape[0]):
            sil = _outline(int(tab.kinds[s]), p_cam, int(tab.firsts[s]), tab.sizes[s], K)
            if sil is not None:
                out.append(Silhouette(sil[0], sil[1], bool(tab.behind_marker[s]),
                                      occ.names[int(tab.owner[s])]))
    if tab.head_kinds.shape[0]:
        qh = np.asarray(q_head, dtype=np.float64)
        pan, tilt = float(qh[0]), float(qh[1]) if qh.shape[0] > 1 else 0.0
        R, t = np.empty((3, 3)), np.empty(3)
        for s in range(tab.head_kinds.shape[0]):
            _placement.object_pose(tab.head_chain_R, tab.head_chain_t, tab.head_chain_axes,
                                   tab.head_chain_n, tab.head_end_R, tab.head_end_t,
                                   int(tab.head_object[s]), pan, tilt, R, t)
            p_cam = (tab.head_points[0] @ R.T + t) @ R_cb.T + t_cb
            sil = _outline(int(tab.head_kinds[s]), p_cam, int(tab.head_firsts[s]),
                           tab.head_sizes[s], K)
            if sil is not None:
                out.append(Silhouette(sil[0], sil[1], False, occ.names[int(tab.head_owner[s])]))
    out.sort(key=lambda s: -s.depth_m)
    return out


def _circle(centre: np.ndarray, axis: np.ndarray, radius: float) -> np.ndarray:
    """``CIRCLE_POINTS`` points of the circle around ``centre`` normal to ``axis``, (m, 3)."""
    a = axis / max(float(np.linalg.norm(axis)), 1e-12)
    ref = np.array([1.0, 0.0, 0.0]) if abs(a[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    u = np.cross(a, ref)
    u /= np.linalg.norm(u)
    v = np.cross(a, u)
    th = np.linspace(0.0, 2.0 * np.pi, CIRCLE_POINTS, endpoint=False)
    return centre + radius * (np.cos(th)[:, None] * u + np.sin(th)[:, None] * v)


def _outline(kind: int, p: np.ndarray, first: int, size: np.ndarray,
             K: np.ndarray) -> tuple[float, np.ndarray] | None:
    """``(nearest depth m, convex hull px (k, 2))`` of one shape in the camera frame, or None."""
    c = p[first]
    if kind == _segment.BOX:
        axes = p[first + 1:first + 4] - c
        signs = np.array(np.meshgrid([-1, 1], [-1, 1], [-1, 1])).reshape(3, -1).T
        points = c + (signs * size) @ axes
    elif kind == _segment.CYLINDER:
        axis = p[first + 1] - c
        points = np.vstack([_circle(c, axis, size[0]), _circle(p[first + 1], axis, size[0])])
    else:  # sphere: the circle where the tangent cone from the camera touches it
        d = float(np.linalg.norm(c))
        r = float(size[0])
        if d <= r:
            return None
        points = _circle(c, c, r * d / np.sqrt(d * d - r * r))
    points = points[points[:, 2] > NEAR_M]
    if points.shape[0] < 3:
        return None
    uv = (points @ np.asarray(K, dtype=np.float64).T)
    uv = uv[:, :2] / uv[:, 2:3]
    hull = cv2().convexHull(uv.astype(np.float32)).reshape(-1, 2).astype(np.float64)
    return float(points[:, 2].min()), hull


__all__ = ["CIRCLE_POINTS", "NEAR_M", "Silhouette", "silhouettes"]
