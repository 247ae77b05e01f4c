"""Pointing: the shoulder->target ray, followed as far as the arm reaches, and measured.

:func:`pointing_angle_deg` is the evaluation's measure, for any body: the
angle at the shoulder (the first arm joint's origin) between the ray to the
hand point and the ray to the target. For targets out of reach (status
``"pointing"``), :func:`nao_kin.solve_ik` finds the reachable point of
largest radius on the ray: for the Nao with
:func:`nao_kin.ik.search.solve_batch` (``n_radii > 0``: 48 radii from the
outer workspace radius inwards, the first reachable one bisected against its
outer neighbour, each candidate an exact search, in the same compiled kernel
as the reachable targets), for the URDF bodies numerically
(:mod:`nao_kin.ik.numerical`).
"""

from __future__ import annotations

import numpy as np

from nao_kin._checks import as_array, common_lead
from nao_kin.body import Body, as_body


def pointing_angle_deg(
    body: Body, q_arm: object, p_torso: object, frame: str | None = None
) -> np.ndarray:
    """Angle between the shoulder->hand and the shoulder->target rays, in degrees.

    Parameters
    ----------
    body : Body
        The Nao (``NaoModel``) or any registered body.
    q_arm : array-like, shape (..., n_arm), rad
        Arm postures, within the limits.
    p_torso : array-like, shape (..., 3), m
        Targets in the body's base frame (the torso); broadcast against
        ``q_arm``'s leading axes.
    frame : str, optional
        The hand's point whose ray is measured: the body's hand frame by
        default (the Nao's ``"LHand"``), or e.g. its marker frame.

    Returns
    -------
    ndarray, shape (...), deg, in [0, 180]
        NaN where the target is the shoulder centre (the ray has no direction).

    Raises
    ------
    InputError, JointLimitError
        On wrong shapes, NaN/inf, postures outside the limits, or leading
        axes that do not broadcast.
    """
    body = as_body(body)
    q = body.check_arm(q_arm)
    p = as_array(p_torso, (3,), "p_torso")
    common_lead(("q_arm", q), ("p_torso", p))
    chain = body.chain(body.hand_frame if frame is None else frame)
    to_hand = chain.positions(q) - body.shoulder_position
    to_target = p - body.shoulder_position
    sin_ = np.linalg.norm(np.cross(to_hand, to_target), axis=-1)
    cos_ = np.einsum("...i,...i->...", to_hand, to_target)
    angle = np.degrees(np.arctan2(sin_, cos_))
    return np.where(np.any(to_target != 0.0, axis=-1), angle, np.nan)


__all__ = ["pointing_angle_deg"]
