"""The viewer's overlays from plain arrays: point clouds, paths, lattice edges, rays, the frustum.

The checks and geometry are numpy and run at the boundary; the last few
functions wrap the arrays as meshcat objects (meshcat imported there, not
with :mod:`nao_kin`). Colours are RGB triples in [0, 1]. Points go to meshcat
as float32 (what WebGL draws), as ``(3, n)`` Fortran-ordered views of
``(n, 3)`` arrays, which meshcat turns into bytes without transposing.
"""

from __future__ import annotations

import math
import re

import numpy as np

from nao_kin._checks import as_array, check_number
from nao_kin.camera import PinholeCamera
from nao_kin.errors import InputError

#: Default colours (RGB in [0, 1]); the arm's orange comes from the URDF.
POINT_COLOR = (0.15, 0.65, 0.30)
LATTICE_COLOR = (0.10, 0.30, 1.00)
TARGET_COLOR = (0.85, 0.05, 0.10)
RAY_COLOR = (0.75, 0.00, 0.75)
FRUSTUM_COLOR = (0.20, 0.20, 0.20)
#: Opacity of a lattice's grid edges (they recede behind the units).
EDGE_OPACITY = 0.5
#: Ends of the ramp of :func:`time_colors` (early samples teal, late ones yellow).
TIME_RAMP = ((0.00, 0.55, 0.55), (1.00, 0.85, 0.00))

_NAME = re.compile(r"^[A-Za-z0-9_-]+$")


def check_name(name: object) -> str:
    """``name`` as an overlay name: letters, digits, ``_`` and ``-`` (one scene-tree node).

    Raises
    ------
    InputError
    """
    if not isinstance(name, str) or not _NAME.match(name):
        raise InputError(
            f"overlay name must be letters, digits, '_' or '-' (one scene node), got {name!r}"
        )
    return name


def check_points(p: object, name: str = "p") -> np.ndarray:
    """Points as a float32 ``(n, 3)`` array, ``n >= 1``.

    Parameters
    ----------
    p : array-like, shape (..., 3), m
        Leading axes are flattened.

    Raises
    ------
    InputError
        On a wrong shape, no points, or NaN/inf.
    """
    a = as_array(p, (3,), name).reshape(-1, 3)
    if len(a) == 0:
        raise InputError(f"{name} holds no points; pass at least one (n, 3) row")
    return a.astype(np.float32)


def check_rgb(color: object, name: str = "color") -> np.ndarray:
    """One colour as a float ``(3,)`` array in [0, 1]."""
    c = as_array(color, (3,), name)
    if c.shape != (3,) or c.min() < 0.0 or c.max() > 1.0:
        raise InputError(f"{name} must be one RGB triple in [0, 1], got {np.asarray(color)!r}")
    return c


def check_colors(colors: object, n: int, default: tuple[float, float, float]) -> np.ndarray:
    """Per-point colours as a float32 ``(n, 3)`` array in [0, 1].

    Parameters
    ----------
    colors : None or array-like, shape (3,) or (n, 3)
        None gives ``default`` to every point; one triple colours them all.
    n : int
        Number of points.
    default : tuple of 3 floats

    Raises
    ------
    InputError
        On a wrong shape or values outside [0, 1].
    """
    if colors is None:
        return np.broadcast_to(np.asarray(default, np.float32), (n, 3)).copy()
    c = as_array(colors, (3,), "colors")
    if c.shape not in ((3,), (n, 3)):
        raise InputError(f"colors must have shape (3,) or ({n}, 3) for {n} points, got {c.shape}")
    if c.min() < 0.0 or c.max() > 1.0:
        raise InputError("colors must lie in [0, 1] (RGB); divide 0-255 values by 255")
    return np.broadcast_to(c.astype(np.float32), (n, 3)).copy()


def rgb_int(rgb: object) -> int:
    """An RGB triple in [0, 1] as the integer ``0xRRGGBB`` that three.js materials take."""
    r, g, b = (int(round(255 * float(v))) for v in check_rgb(rgb))
    return (r << 16) | (g << 8) | b


def time_colors(n: int, ramp: tuple = TIME_RAMP) -> np.ndarray:
    """Colours that run along ``ramp`` with the sample index (babbling time).

    Returns
    -------
    ndarray, shape (n, 3), float32
    """
    start, end = (check_rgb(c, "ramp") for c in ramp)
    s = np.linspace(0.0, 1.0, int(n))[:, None]
    return ((1.0 - s) * start + s * end).astype(np.float32)


def check_grid(rows: object, cols: object) -> tuple[int, int]:
    """``rows, cols`` as positive ints."""
    for label, v in (("rows", rows), ("cols", cols)):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 1:
            raise InputError(f"{label} must be a positive integer, got {v!r}")
    return int(rows), int(cols)


def lattice_edges(rows: int, cols: int) -> np.ndarray:
    """Grid edges between neighbouring units, unit ``j`` at row ``j // cols``, column ``j % cols``.

    Returns
    -------
    ndarray, shape (n_edges, 2), int64
        Unit index pairs: each unit to its right and lower neighbour;
        ``n_edges = rows * (cols - 1) + (rows - 1) * cols``.
    """
    idx = np.arange(rows * cols).reshape(rows, cols)
    across = np.stack([idx[:, :-1].ravel(), idx[:, 1:].ravel()], axis=1)
    down = np.stack([idx[:-1, :].ravel(), idx[1:, :].ravel()], axis=1)
    return np.concatenate([across, down]).astype(np.int64)


def lattice_segments(weights: object, rows: object, cols: object) -> tuple[np.ndarray, np.ndarray]:
    """A map's units and its grid edges in hand space.

    Parameters
    ----------
    weights : array-like, shape (rows * cols, 3), m
        Unit ``j`` at grid row ``j // cols``, column ``j % cols`` (row-major).
    rows, cols : int

    Returns
    -------
    units : ndarray, shape (rows * cols, 3), float32
    segments : ndarray, shape (2 * n_edges, 3), float32
        Consecutive pairs are the two ends of one edge.

    Raises
    ------
    InputError
    """
    rows, cols = check_grid(rows, cols)
    w = as_array(weights, (3,), "weights")
    if w.shape != (rows * cols, 3):
        raise InputError(
            f"weights must have shape ({rows * cols}, 3) for a {rows}x{cols} map, got {w.shape}"
        )
    w = w.astype(np.float32)
    return w, w[lattice_edges(rows, cols).ravel()]


def segment_frame(a: object, b: object) -> tuple[np.ndarray, float]:
    """The frame that carries the unit segment (0,0,0)-(1,0,0) onto ``a``-``b``.

    Parameters
    ----------
    a, b : array-like, shape (3,), m

    Returns
    -------
    T : ndarray, shape (4, 4)
        Rotation taking x onto ``b - a``, translation ``a`` (no scale).
    length : float
        ``|b - a|``, the x scale to apply, m.

    Raises
    ------
    InputError
        If the points are not single 3-vectors or coincide.
    """
    a, b = as_array(a, (3,), "a"), as_array(b, (3,), "b")
    if a.shape != (3,) or b.shape != (3,):
        raise InputError(f"a and b must each have shape (3,), got {a.shape} and {b.shape}")
    d = b - a
    length = float(np.linalg.norm(d))
    if length < 1e-9:
        raise InputError("a and b coincide; a ray needs two different points")
    x = d / length
    helper = np.array([0.0, 0.0, 1.0]) if abs(x[2]) < 0.9 else np.array([0.0, 1.0, 0.0])
    y = np.cross(helper, x)
    y /= np.linalg.norm(y)
    T = np.eye(4)
    T[:3, :3] = np.column_stack([x, y, np.cross(x, y)])
    T[:3, 3] = a
    return T, length


def frustum_segments(camera: PinholeCamera, depth_m: float) -> np.ndarray:
    """The camera's view frustum as line segments in its optical frame.

    Parameters
    ----------
    camera : PinholeCamera
    depth_m : float > 0
        Distance of the far rectangle, m.

    Returns
    -------
    ndarray, shape (16, 3), float32
        Eight segments: the four corner rays from the centre, then the far
        rectangle's four sides (z forward, x right, y down).
    """
    if not (isinstance(depth_m, (int, float)) and math.isfinite(depth_m) and depth_m > 0):
        raise InputError(f"depth_m must be a positive number of metres, got {depth_m!r}")
    uv = np.array([[0, 0], [camera.width, 0], [camera.width, camera.height], [0, camera.height]])
    corners = camera.backproject(uv.astype(float), np.full(4, float(depth_m)))
    ends = np.concatenate([np.zeros((4, 3)), corners], axis=1).reshape(-1, 3)
    rim = np.stack([corners, np.roll(corners, -1, axis=0)], axis=1).reshape(-1, 3)
    return np.concatenate([ends, rim]).astype(np.float32)


def check_positive(x: object, name: str) -> float:
    """``x`` as a positive finite float (sizes, radii, depths)."""
    return check_number(x, name, 0.0, math.inf, low_open=True)


def translation(p: object) -> np.ndarray:
    """The pose ``(4, 4)`` that moves by ``p`` (shape (3,), m)."""
    T = np.eye(4)
    T[:3, 3] = np.asarray(p, dtype=np.float64)
    return T


# ----------------------------------------------------- meshcat objects (lazy import)
def point_cloud(points: np.ndarray, colors: np.ndarray, size: float):
    """A meshcat ``Points`` object from float32 ``points`` and ``colors``, both (n, 3).

    The transposes are Fortran-ordered views: meshcat's ``tobytes("F")`` copies them
    straight, without a transposed copy.
    """
    import meshcat.geometry as mg

    return mg.PointCloud(points.T, colors.T, size=check_positive(size, "size"))


def line_segments(segments: np.ndarray, color: object, opacity: float = 1.0):
    """A meshcat ``LineSegments`` object: ``segments`` (2 * n, 3) in pairs, one colour."""
    import meshcat.geometry as mg

    geometry = mg.PointsGeometry(np.asarray(segments, np.float32).T)
    if opacity < 1.0:
        material = mg.LineBasicMaterial(color=rgb_int(color), transparent=True, opacity=opacity)
    else:
        material = mg.LineBasicMaterial(color=rgb_int(color))
    return mg.LineSegments(geometry, material)


def line_strip(points: np.ndarray, colors: np.ndarray):
    """A meshcat ``Line`` through float32 ``points`` (n, 3) in order, coloured per point."""
    import meshcat.geometry as mg

    geometry = mg.PointsGeometry(points.T, colors.T)
    return mg.Line(geometry, mg.LineBasicMaterial(vertexColors=True))


def cloud_parts(points: np.ndarray, colors: np.ndarray, size: float, lines: bool) -> dict:
    """A point cloud's scene parts: ``cloud``, and with ``lines`` its ``path`` through the points.

    Parameters
    ----------
    points, colors : ndarray, shape (n, 3), float32 (see :func:`check_points`, :func:`check_colors`)
    size : float
        Point size, m.
    lines : bool
    """
    if not isinstance(lines, bool):
        raise InputError(f"lines must be True or False, got {lines!r}")
    parts = {"cloud": point_cloud(points, colors, size)}
    if lines and len(points) > 1:
        parts["path"] = line_strip(points, colors)
    return parts


def lattice_parts(units: np.ndarray, segments: np.ndarray, rgb: np.ndarray, size: float) -> dict:
    """A lattice's scene parts (:func:`lattice_segments`): its ``units`` and grid ``edges``."""
    parts = {"units": point_cloud(units, check_colors(rgb, len(units), rgb), size)}
    if len(segments):
        parts["edges"] = line_segments(segments, rgb, EDGE_OPACITY)
    return parts


def sphere(radius: float, color: object):
    """A meshcat ``(geometry, material)`` pair: a Phong-shaded sphere of ``radius`` m."""
    import meshcat.geometry as mg

    return mg.Sphere(check_positive(radius, "radius")), mg.MeshPhongMaterial(color=rgb_int(color))
