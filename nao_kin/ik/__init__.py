"""Inverse kinematics for every body: put the hand on a target, or point at it.

- :func:`solve_ik` ``(body, p_torso, q_preferred=None, frame=None) -> IKResult``:
  the Nao's closed form (:mod:`~nao_kin.ik.analytic`, built on
  :mod:`~nao_kin.ik.geometry`, :mod:`~nao_kin.ik.swivel`,
  :mod:`~nao_kin.ik.refine`, :mod:`~nao_kin.ik.search`, compiled as
  :mod:`~nao_kin.ik.jit` says, :mod:`~nao_kin.ik.nearest` for the nearest
  point); for the URDF bodies the numerical solve of :mod:`~nao_kin.ik.numerical`.
- :func:`reachable`: whether the targets can be reached at all.
- :func:`pointing_angle_deg` (:mod:`~nao_kin.ik.pointing`): the angle at the
  shoulder between the hand's ray and the target's.
- :class:`IKResult` and the statuses :data:`REACHED`, :data:`POINTING`,
  :data:`NEAREST` (:mod:`~nao_kin.ik.result`); :data:`REST_POSTURE`, the
  Nao's default preferred posture.
"""

from __future__ import annotations

import numpy as np

from nao_kin.body import Body, as_body
from nao_kin.ik.analytic import REST_POSTURE
from nao_kin.ik.pointing import pointing_angle_deg
from nao_kin.ik.result import NEAREST, POINTING, REACHED, STATUSES, IKResult


def solve_ik(body: Body, p_torso: object, q_preferred: object | None = None,
             frame: str | None = None) -> IKResult:
    """Arm postures that put ``frame`` (the hand by default) on the targets, or point at them.

    ``body.solve_ik``: for the Nao the analytic IK
    (:func:`nao_kin.ik.analytic.solve_ik`), for the other bodies the
    numerical one (:func:`nao_kin.ik.numerical.solve_ik_numerical`); the
    same statuses either way (``docs/ik.md``, ``docs/bodies.md``).

    Parameters
    ----------
    body : Body
        ``NaoModel.load()`` or ``get_body(name)``.
    p_torso : array-like, shape (..., 3), m
        Targets in the body's base frame (the torso).
    q_preferred : array-like, shape (n_arm,) or (..., n_arm), rad, optional
        Preferred posture(s) within the limits, broadcast against the targets.
    frame : str, optional
        An arm frame: the hand frame (default) or e.g. the marker frame.

    Returns
    -------
    IKResult

    Raises
    ------
    InputError, JointLimitError, URDFError
        On a body that is not a :class:`Body`, bad targets or preferred
        postures, or a frame not moved by the arm.
    """
    return as_body(body).solve_ik(p_torso, q_preferred, frame)


def reachable(body: Body, p_torso: object, frame: str | None = None) -> np.ndarray:
    """Whether an in-limit posture puts ``frame`` on each target, shape ``(...)`` bool.

    The Nao: the closed-form search alone (as fast as the reachable case);
    other bodies: the numerical reaching stage (no pointing).
    """
    return as_body(body).reachable(p_torso, frame)


__all__ = [
    "IKResult",
    "NEAREST",
    "POINTING",
    "REACHED",
    "REST_POSTURE",
    "STATUSES",
    "pointing_angle_deg",
    "reachable",
    "solve_ik",
]
