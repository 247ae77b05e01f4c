"""The default view: a camera placed from the scene's bounds, in front of the body.

Base frame: x forward, y left, z up. The camera sits in front of the body
(+x), a little above it and turned toward the arm's side, and looks at the
centre of the bounds of what it must show (the arm's babbling workspace, the
robot's upper body and every overlay drawn), from the distance at which all
of those points fit in meshcat's field of view with a margin.

meshcat's camera is three.js's perspective camera with a 75 degree vertical
field of view; the view is fitted to a 4:3 window (wider windows show more
at the sides). It sits at ``/Cameras/default/rotated/<object>`` below the
orbit target ``/Cameras/default`` (see :func:`meshcat_camera_offset`).
"""

from __future__ import annotations

import math

import numpy as np

from nao_kin._checks import as_array
from nao_kin.body import Body
from nao_kin.errors import InputError

#: meshcat's vertical field of view (deg) and the width / height the view is fitted to.
FOV_DEG = 75.0
ASPECT = 4.0 / 3.0
#: Where the camera looks from: degrees above the horizontal, and turned from +x
#: toward the arm's side.
ELEVATION_DEG = 25.0
AZIMUTH_DEG = 40.0
#: Room around what is framed: 1 puts the outermost point on the image border.
MARGIN = 1.08
#: How many postures of the babbling ranges :func:`workspace_points` runs through FK, at most.
WORKSPACE_SAMPLES = 4096


def workspace_points(body: Body) -> np.ndarray:
    """The hand positions over a grid of the body's babbling ranges: the arm's workspace.

    Returns
    -------
    ndarray, shape (k ** n_arm, 3), m, base frame
        ``k`` values per joint, the most with ``k ** n_arm <=``
        :data:`WORKSPACE_SAMPLES` (at least 2).
    """
    n = body.n_arm
    k = max(2, int(math.floor(WORKSPACE_SAMPLES ** (1.0 / n) + 1e-9)))
    axes = [np.linspace(lo, hi, k) for lo, hi in np.asarray(body.babbling_ranges_rad)]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, n)
    return body.hand_position(grid, clip=True)


def bounds(points: object) -> tuple[np.ndarray, np.ndarray]:
    """The axis-aligned box around ``points`` (array-like, shape (..., 3), m): ``(lo, hi)``."""
    p = as_array(points, (3,), "points").reshape(-1, 3)
    if len(p) == 0:
        raise InputError("bounds need at least one point")
    return p.min(axis=0), p.max(axis=0)


def view_direction(side: float = 1.0) -> np.ndarray:
    """The unit vector from the target to the camera: forward, up, and toward ``side``.

    Parameters
    ----------
    side : float
        Its sign says where the arm is: + left (+y, the Nao's left arm), - right.
    """
    el, az = math.radians(ELEVATION_DEG), math.radians(AZIMUTH_DEG)
    sign = -1.0 if side < 0 else 1.0
    return np.array([math.cos(el) * math.cos(az), sign * math.cos(el) * math.sin(az),
                     math.sin(el)])


def fit_distance(points: np.ndarray, target: np.ndarray, direction: np.ndarray,
                 fov_deg: float = FOV_DEG, aspect: float = ASPECT,
                 margin: float = MARGIN) -> float:
    """How far from ``target`` along ``direction`` the camera must be to see every point.

    Each point ``p`` must lie within the field of view:
    ``|y| <= (D - a) tan(fov / 2) / margin`` and the same for ``x`` with
    ``aspect * tan(fov / 2)``, where ``a`` is its offset toward the camera and
    ``x``, ``y`` its offsets across the view (right and up).

    Parameters
    ----------
    points : ndarray, shape (n, 3), m
    target : ndarray, shape (3,), m
    direction : ndarray, shape (3,)
        From the target toward the camera.

    Returns
    -------
    float, m
        At least 5 cm beyond the nearest point.
    """
    back = direction / np.linalg.norm(direction)
    helper = np.array([0.0, 0.0, 1.0]) if abs(back[2]) < 0.99 else np.array([0.0, 1.0, 0.0])
    right = np.cross(helper, back)
    right /= np.linalg.norm(right)
    up = np.cross(back, right)
    offsets = np.asarray(points, dtype=float).reshape(-1, 3) - target
    tan_v = math.tan(math.radians(fov_deg) / 2.0)
    toward = offsets @ back
    need_v = toward + margin * np.abs(offsets @ up) / tan_v
    need_h = toward + margin * np.abs(offsets @ right) / (aspect * tan_v)
    return float(max(need_v.max(), need_h.max(), toward.max() + 0.05))


def frame_points(points: object, side: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """The default camera for ``points`` (array-like, shape (..., 3), m): ``(position, target)``.

    The target is the centre of the points' bounding box; the camera looks
    at it along :func:`view_direction` from :func:`fit_distance`.

    Raises
    ------
    InputError
        If there is no point, or one is not finite.
    """
    p = as_array(points, (3,), "points").reshape(-1, 3)
    lo, hi = bounds(p)
    target = 0.5 * (lo + hi)
    direction = view_direction(side)
    return target + fit_distance(p, target, direction) * direction, target


def meshcat_camera_offset(position: object, target: object) -> list[float]:
    """Where to put meshcat's camera object, relative to the orbit target.

    meshcat's default camera sits at ``/Cameras/default/rotated/<object>``; the
    ``rotated`` node turns three.js's y-up into the scene's z-up, so a base
    frame offset ``(dx, dy, dz)`` is the camera position ``(dx, dz, -dy)`` there.

    Parameters
    ----------
    position, target : array-like, shape (3,), m, base frame

    Returns
    -------
    list of 3 floats
    """
    p, t = as_array(position, (3,), "position"), as_array(target, (3,), "target")
    if p.shape != (3,) or t.shape != (3,):
        raise InputError("position and target must each have shape (3,)")
    d = p - t
    if np.linalg.norm(d) < 1e-6:
        raise InputError("the camera position and its target coincide; move one")
    return [float(d[0]), float(d[2]), float(-d[1])]
