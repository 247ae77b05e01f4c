"""The nearest reachable point, for targets no ray point of which can be reached.

Numerical: bounded least squares (``scipy.optimize.least_squares``, trust
region reflective, the joint limits as bounds) on the hand's forward
kinematics with its analytic Jacobian: short runs from the preferred posture
and from the seed postures (:attr:`ArmGeometry.seed_q`) whose hands lie
nearest the target, then the best of them polished to 1e-12. The distance
has several local minima over the limits; the many starts are there to find
the global one (measured against 16 full-precision starts: equal to 1e-7 m
on 32 random far targets).
"""

from __future__ import annotations

import numpy as np

from nao_kin.chain import SerialChain, joint_origins_axes
from nao_kin.ik_geometry import ArmGeometry

#: How many seed postures (those with hands nearest the target) start the search.
N_STARTS = 8
#: The starts' short runs: tolerance and evaluation budget; the best one is then polished.
_SCOUT_TOL, _SCOUT_NFEV = 1e-4, 10
_POLISH_TOL = 1e-12


def hand_jacobian(chain: SerialChain, q_arm: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Hand point and its Jacobian for one posture.

    Parameters
    ----------
    chain : SerialChain
        The hand chain (four revolute joints).
    q_arm : ndarray, shape (4,), rad

    Returns
    -------
    p_torso : ndarray, shape (3,), m
    J : ndarray, shape (3, 4), m/rad
        ``J[:, k] = z_k x (p - o_k)``, joint ``k``'s axis and origin in the torso frame.
    """
    origins, axes, p = joint_origins_axes(chain, q_arm, _rotation)
    J = np.cross(np.array(axes), p - np.array(origins)).T
    return p, J


def _rotation(a: np.ndarray, angle: float) -> np.ndarray:
    """Rotation by ``angle`` about the unit axis ``a``: ``I + s K + (1 - c) K^2``."""
    c, s = np.cos(angle), np.sin(angle)
    K = np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
    return np.eye(3) + s * K + (1.0 - c) * (K @ K)


def nearest_postures(
    geometry: ArmGeometry, chain: SerialChain, p_torso: np.ndarray, q_pref: np.ndarray
) -> np.ndarray:
    """In-limit postures whose hand points lie nearest the targets.

    Parameters
    ----------
    geometry : ArmGeometry
    chain : SerialChain
        The hand chain.
    p_torso : ndarray, shape (n, 3), m
    q_pref : ndarray, shape (n, 4), rad
        Preferred postures, one start each.

    Returns
    -------
    ndarray, shape (n, 4), rad, within the limits
    """
    lo, hi = np.asarray(geometry.lower), np.asarray(geometry.upper)
    out = np.empty((len(p_torso), 4))
    for i, (p, qp) in enumerate(zip(p_torso, q_pref, strict=True)):
        d2 = np.sum((geometry.seed_p_torso - p) ** 2, axis=1)
        starts = [qp, *geometry.seed_q[np.argpartition(d2, N_STARTS)[:N_STARTS]]]
        runs = [_least_squares(chain, p, q0, lo, hi, _SCOUT_TOL, _SCOUT_NFEV) for q0 in starts]
        scout = min(runs, key=lambda r: r.cost)
        polished = _least_squares(chain, p, scout.x, lo, hi, _POLISH_TOL, None)
        out[i] = np.clip(polished.x if polished.cost <= scout.cost else scout.x, lo, hi)
    return out


def _least_squares(chain, p, q0, lo, hi, tol, max_nfev):
    """Bounded least squares ``min |FK(q) - p|^2`` from ``q0`` (trust region reflective)."""
    from scipy.optimize import least_squares  # imported here: keeps ``import nao_kin`` light

    return least_squares(
        lambda q: hand_jacobian(chain, q)[0] - p,
        np.clip(q0, lo, hi),
        jac=lambda q: hand_jacobian(chain, q)[1],
        bounds=(lo, hi),
        method="trf",
        xtol=tol,
        ftol=tol,
        gtol=tol,
        max_nfev=max_nfev,
    )
