"""What an inverse-kinematics solve returns, for every body: postures and statuses."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from nao_kin.errors import InputError

#: Status of a target the hand point reaches (residual at round-off, < 1e-9 m).
REACHED = "reached"
#: Status of a target out of reach, pointed at along the shoulder->target ray.
POINTING = "pointing"
#: Status of a target whose ray holds no reachable point: the nearest reachable point.
NEAREST = "nearest"
#: All statuses, in order of preference.
STATUSES = (REACHED, POINTING, NEAREST)


@dataclass(frozen=True)
class IKResult:
    """What :func:`nao_kin.ik.solve_ik` returns, for any body; arrays are read-only.

    Attributes
    ----------
    q : ndarray, shape (..., n_arm), rad
        Arm postures in the body's ``arm_joints`` order (the Nao's
        [LShoulderPitch, LShoulderRoll, LElbowYaw, LElbowRoll]), within the
        joint limits, never NaN.
    status : ndarray of str, shape (...)
        :data:`REACHED`, :data:`POINTING` or :data:`NEAREST` per target;
        compare with ``==`` (``result.status == "reached"``).
    residual_m : ndarray, shape (...), m
        ``|FK(q) - p_torso|``.
    p_hand_torso : ndarray, shape (..., 3), m
        The placed point ``FK(q)`` in the body's base frame (the torso): the
        hand point, or the ``frame`` given to the solve.
    """

    q: np.ndarray
    status: np.ndarray
    residual_m: np.ndarray
    p_hand_torso: np.ndarray

    def __post_init__(self):
        for name in ("q", "status", "residual_m", "p_hand_torso"):
            getattr(self, name).setflags(write=False)

    def count(self, status: str) -> int:
        """How many targets have ``status``."""
        if status not in STATUSES:
            raise InputError(f"unknown status {status!r}; choose from {STATUSES}")
        return int(np.count_nonzero(self.status == status))


__all__ = ["IKResult", "NEAREST", "POINTING", "REACHED", "STATUSES"]
