"""Occlusion: whether the body's own collision geometry hides the marker from the camera.

A detection needs a clear line of sight: the segment from the camera's
optical centre to the marker's centre must not pass through any collision
primitive of the body (arm links, torso, ...) read from the URDF through
Pinocchio's GeometryModel (:class:`Occluders`). The objects fixed to the
camera's own link are left out (the camera looks out through them).

The marker's own link counts: the marker lies on the hand's surface, outside
its box (on the Nao 1 mm above its top face, as the URDF places them), so the
hand hides the marker exactly when the camera looks at the marker's back.
The segment stops :data:`END_MARGIN_M` short of the marker, so that a marker
lying exactly on its link's surface is not hidden by a tangent touch.

- :func:`marker_occluded` / :func:`first_occluder`: postures in, per frame
  whether (and by which object) the marker is hidden;
- :func:`line_of_sight_blocked`: the same from positions already computed
  (the babbling loop has the camera and marker positions at hand);
- :mod:`nao_kin.occlusion.reference`: coal's per-frame query on the same
  GeometryModel, which the tests compare the compiled kernel with.
"""

from __future__ import annotations

import weakref

import numpy as np

from nao_kin._checks import as_array
from nao_kin._split import default_threads, run_split
from nao_kin.body import Body, as_body
from nao_kin.errors import InputError
from nao_kin.occlusion import _kernel
from nao_kin.occlusion._placement import moving_centres
from nao_kin.occlusion.shapes import Occluders

#: The line of sight stops this far short of the marker (m): below the Nao's
#: marker standoff above its hand box (1 mm), so it changes no Nao frame but a
#: grazing one; it keeps a marker lying on its link's surface from hiding itself.
END_MARGIN_M = 0.5e-3

_CACHE: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def occluders(body: Body) -> Occluders:
    """``body``'s :class:`Occluders`, read once per body and kept while the body lives."""
    body = as_body(body)
    found = _CACHE.get(body)
    if found is None:
        found = _CACHE[body] = Occluders.from_body(body)
    return found


def line_of_sight_blocked(occ: Occluders, p_cam: np.ndarray, p_marker: np.ndarray,
                          qT_arm: np.ndarray, qT_head: np.ndarray,
                          end_margin_m: float = END_MARGIN_M) -> np.ndarray:
    """The first occluder on each frame's line of sight, from positions already computed.

    Parameters
    ----------
    occ : Occluders
    p_cam, p_marker : ndarray, shape (n, 3), m, base frame
        The camera's optical centre and the marker's centre.
    qT_arm : ndarray, shape (n_arm, n), rad, within the limits
    qT_head : ndarray, shape (n_head, n), rad, within the limits
        The postures that place the shapes, one column per frame.
    end_margin_m : float
        The segment stops this far short of the marker.

    Returns
    -------
    ndarray of int64, shape (n,)
        Index into ``occ.names`` of the first object hit, -1 where the line is clear.
    """
    n = p_cam.shape[0]
    out = np.empty(n, dtype=np.int64)
    tables = occ.arrays()
    p_cam = np.ascontiguousarray(p_cam, dtype=np.float64)
    p_marker = np.ascontiguousarray(p_marker, dtype=np.float64)
    q_arm = np.ascontiguousarray(np.asarray(qT_arm, dtype=np.float64).T)
    head = _head_rows(qT_head)
    centres = moving_centres(tables, q_arm)
    run_split(lambda s, e: _kernel.first_hit(p_cam, p_marker, q_arm, centres, tables, head,
                                             float(end_margin_m), out, s, e),
              n, default_threads(n), _kernel.BLOCK)
    return out


def _head_rows(qT_head: np.ndarray) -> np.ndarray:
    """Head angles ``(n_head, n)`` as the kernel's rows ``(n, 2)`` (zeros without a head)."""
    rows = np.zeros((qT_head.shape[1], 2))
    rows[:, : qT_head.shape[0]] = qT_head[:2].T
    return rows


def first_occluder(body: Body, q_arm: object, q_head: object) -> np.ndarray:
    """Which collision object hides the marker from the camera, per frame.

    Parameters
    ----------
    body : Body
    q_arm : array-like, shape (..., n_arm), rad, within the arm limits
    q_head : array-like, shape (..., n_head), rad, within the head limits;
        broadcast against ``q_arm``'s leading axes

    Returns
    -------
    ndarray of int64, shape (...)
        Index into ``occluders(body).names``, -1 where the marker is in sight.

    Raises
    ------
    InputError, JointLimitError
    """
    body = as_body(body)
    q_arm = body.check_arm(q_arm)
    q_head = body.check_head(q_head) if body.has_head else as_array(q_head, (0,), "q_head")
    try:
        lead = np.broadcast_shapes(q_arm.shape[:-1], q_head.shape[:-1])
    except ValueError:
        raise InputError(f"q_arm {q_arm.shape} and q_head {q_head.shape} do not broadcast; "
                         f"give them the same leading axes") from None
    qa = np.broadcast_to(q_arm, lead + q_arm.shape[-1:]).reshape(-1, body.n_arm)
    qh = np.broadcast_to(q_head, lead + q_head.shape[-1:]).reshape(-1, q_head.shape[-1])
    qT_arm, qT_head = np.ascontiguousarray(qa.T), np.ascontiguousarray(qh.T)
    p_marker = body.chain(body.marker_frame).positions_transposed(qT_arm)
    p_cam = body.chain(body.camera_frame).positions_transposed(qT_head)
    return line_of_sight_blocked(occluders(body), p_cam, p_marker, qT_arm, qT_head).reshape(lead)


def marker_occluded(body: Body, q_arm: object, q_head: object) -> np.ndarray:
    """Whether the body's collision geometry hides the marker, per frame.

    Parameters
    ----------
    body : Body
    q_arm : array-like, shape (..., n_arm), rad
    q_head : array-like, shape (..., n_head), rad (broadcast against ``q_arm``)

    Returns
    -------
    ndarray of bool, shape (...)
    """
    return first_occluder(body, q_arm, q_head) >= 0


__all__ = ["END_MARGIN_M", "Occluders", "first_occluder", "line_of_sight_blocked",
           "marker_occluded", "occluders"]
