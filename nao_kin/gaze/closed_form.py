"""Head gaze: the head angles that put a point on the bottom camera's optical axis.

Closed form. With the HeadYaw axis vertical through the neck point ``O`` and
the HeadPitch axis horizontal through the same point, and the camera's centre
``c`` and optical axis ``u`` lying in the head's x-z plane (all read from the
Pinocchio model and checked on load):

- yaw turns the head's x-z plane onto the point: ``yaw = atan2(d_y, d_x)``
  with ``d = p - O``;
- in that plane the point is ``(r, d_z)``; pitch ``theta`` must put
  ``R_y(theta)^T (r, 0, d_z)`` on the line ``c + lambda u`` with
  ``lambda > 0``. That is ``A cos(theta) + B sin(theta) = k`` with
  ``A = r u_z - d_z u_x``, ``B = -(d_z u_z + r u_x)``,
  ``k = c_x u_z - c_z u_x``, solved as ``theta = atan2(B, A) +/- acos(k / rho)``,
  ``rho = hypot(r, d_z)``; the root with the point in front of the camera wins.

Points closer to the pitch axis than ``|k|`` (46 mm on the Nao) cannot be
centred; like angles beyond the head limits, they are flagged.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from nao_kin.errors import URDFError
from nao_kin.gaze.pitch_limits import PitchLimits


@dataclass(frozen=True)
class GazeGeometry:
    """What :func:`look_at` needs, read from the model.

    Attributes
    ----------
    neck_torso : ndarray, shape (3,)
        The point where the HeadYaw and HeadPitch axes meet, torso frame (m).
    center_head : ndarray, shape (2,)
        The optical centre ``(x, z)`` in the HeadPitch joint frame (m).
    axis_head : ndarray, shape (2,)
        The optical axis ``(x, z)`` in the HeadPitch joint frame (unit).
    lower, upper : ndarray, shape (2,)
        Head limits [HeadYaw, HeadPitch] (rad).
    """

    neck_torso: np.ndarray
    center_head: np.ndarray
    axis_head: np.ndarray
    lower: np.ndarray
    upper: np.ndarray

    @classmethod
    def from_chain(cls, chain, lower: np.ndarray, upper: np.ndarray) -> GazeGeometry:
        """Build from the camera :class:`~nao_kin.chain.SerialChain` (HeadYaw, HeadPitch).

        Raises
        ------
        URDFError
            If the head is not a yaw-z then pitch-y pair meeting at one point,
            with the camera in the head's x-z plane (the closed form's premises).
        """
        tol = 1e-12
        ok = (
            np.allclose(chain.axes[0], [0, 0, 1], atol=tol)
            and np.allclose(chain.axes[1], [0, 1, 0], atol=tol)
            and np.allclose(chain.fixed_R[0], np.eye(3), atol=tol)
            and np.allclose(chain.fixed_R[1], np.eye(3), atol=tol)
            and np.allclose(chain.fixed_t[1], 0.0, atol=tol)
            and abs(chain.end_t[1]) < tol
            and abs(chain.end_R[1, 2]) < tol
        )
        if not ok:
            raise URDFError(
                "look_at's closed form needs HeadYaw about z and HeadPitch about y meeting "
                "at one point, and the camera's centre and optical axis in the head's "
                "x-z plane; the URDF's head differs"
            )
        axis = chain.end_R[:, 2]  # optical z axis in the HeadPitch frame
        return cls(
            neck_torso=chain.fixed_t[0].copy(),
            center_head=np.array([chain.end_t[0], chain.end_t[2]]),
            axis_head=np.array([axis[0], axis[2]]),
            lower=np.asarray(lower, dtype=float).copy(),
            upper=np.asarray(upper, dtype=float).copy(),
        )


def look_at(geometry: GazeGeometry, p_torso: np.ndarray,
            pitch_limits: PitchLimits | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Head angles putting ``p_torso`` on the optical axis, clipped to the limits.

    Parameters
    ----------
    geometry : GazeGeometry
    p_torso : ndarray, shape (..., 3), m, validated
    pitch_limits : PitchLimits, optional
        A yaw-dependent pitch range (:mod:`nao_kin.gaze.pitch_limits`) that
        narrows the box limits at the chosen yaw; None keeps the box.

    Returns
    -------
    q_head : ndarray, shape (..., 2)
        [HeadYaw, HeadPitch] (rad), within the head limits.
    clipped : ndarray of bool, shape (...)
        True where a limit was applied or the point is too close to centre,
        i.e. where the point is not exactly on the optical axis.
    """
    d = p_torso - geometry.neck_torso
    yaw_free = np.arctan2(d[..., 1], d[..., 0])
    yaw = np.clip(yaw_free, geometry.lower[0], geometry.upper[0])
    r = np.cos(yaw) * d[..., 0] + np.sin(yaw) * d[..., 1]
    dz = d[..., 2]
    cx, cz = geometry.center_head
    ux, uz = geometry.axis_head
    k = cx * uz - cz * ux
    A = r * uz - dz * ux
    B = -(dz * uz + r * ux)
    rho = np.hypot(A, B)
    too_close = rho <= abs(k)
    phi = np.arctan2(B, A)
    with np.errstate(invalid="ignore", divide="ignore"):
        delta = np.arccos(np.clip(k / np.where(too_close, 1.0, rho), -1.0, 1.0))
    best = np.empty_like(phi)
    lam_best = np.full_like(phi, -np.inf)
    for sign in (1.0, -1.0):
        theta = phi + sign * delta
        theta = np.arctan2(np.sin(theta), np.cos(theta))
        c, s = np.cos(theta), np.sin(theta)
        px = c * r - s * dz  # the point in the head frame
        pz = s * r + c * dz
        lam = (px - cx) * ux + (pz - cz) * uz  # distance along the optical axis
        take = lam > lam_best
        best = np.where(take, theta, best)
        lam_best = np.where(take, lam, lam_best)
    pitch_free = np.where(too_close, phi, best)
    pitch = np.clip(pitch_free, geometry.lower[1], geometry.upper[1])
    if pitch_limits is not None:
        lo, hi = pitch_limits.bounds(yaw)
        pitch = np.minimum(np.maximum(pitch, lo), hi)
    q = np.stack([yaw, pitch], axis=-1)
    # a point exactly on a limit stays "not clipped" despite round-off
    tol = 1e-9
    clipped = (
        (np.abs(yaw - yaw_free) > tol)
        | (np.abs(pitch - pitch_free) > tol)
        | too_close
        | (lam_best <= 0)
    )
    return q, clipped
