"""Pointing on the workspace's outer sphere, in closed form (numba).

The arm reaches farthest (the outer radius ``r_out``) with the elbow
stretched as far as the limits allow: elbow yaw and roll at
:attr:`~nao_kin.ik.geometry.ArmGeometry.q_radius_extremes` ``[1]`` (a unique
posture of the two: the distance to the hand depends on them alone). With
the elbow so, the hand vector ``u`` (joint-1 frame, ``|u| = r_out``) is
turned onto ``r_out R1^T d`` (``d`` the unit ray) by shoulder pitch and
roll: Paden-Kahan subproblem 2, two roots. So the ray's point at ``r_out``
is reached exactly when one of the two roots is within the shoulder's
limits, and then it is the ray's reachable point of largest radius, and
those one or two postures are every posture reaching it: the nearest to the
preferred one is the answer the exact ray search
(:func:`nao_kin.ik.search.solve_batch` without ``closed_form``) converges
to. Where neither root is in limits (a shoulder joint would pass a limit),
the caller searches the ray.
"""

from __future__ import annotations

import math

import numpy as np

from nao_kin.ik.geometry import G_HI, G_LO, G_PU, G_QX, G_R1, G_SUB_U, G_W1, G_W2P
from nao_kin.ik.jit import inline
from nao_kin.ik.refine import FEASIBLE_TOL_RAD
from nao_kin.ik.swivel import mat_t_vec, two_axes


@inline
def outer_sphere(g, d, q_pref, q_row):  # pragma: no cover - jitted
    """The in-limit posture nearest ``q_pref`` putting the hand on the ray ``d`` at ``r_out``.

    Parameters
    ----------
    g : ndarray, shape (NG,)
        The geometry array.
    d : 3-tuple
        The ray's unit direction (torso frame).
    q_pref : ndarray, shape (4,), rad
        The preferred posture.
    q_row : ndarray, shape (4,), rad
        Written when found: the posture, clamped onto the limits (it may be
        :data:`~nao_kin.ik.refine.FEASIBLE_TOL_RAD` outside them, as the
        exact search accepts).

    Returns
    -------
    bool
        Whether one of the two shoulder roots is within the limits.
    """
    w1 = (g[G_W1], g[G_W1 + 1], g[G_W1 + 2])
    w2 = (g[G_W2P], g[G_W2P + 1], g[G_W2P + 2])
    u = (g[G_PU], g[G_PU + 1], g[G_PU + 2])
    k = (g[G_SUB_U], g[G_SUB_U + 1], g[G_SUB_U + 2], g[G_SUB_U + 3], g[G_SUB_U + 4],
         g[G_SUB_U + 5], g[G_SUB_U + 6], g[G_SUB_U + 7])
    R1 = (g[G_R1], g[G_R1 + 1], g[G_R1 + 2], g[G_R1 + 3], g[G_R1 + 4], g[G_R1 + 5],
          g[G_R1 + 6], g[G_R1 + 7], g[G_R1 + 8])
    r_out = math.sqrt(k[6])
    v = mat_t_vec(R1, (r_out * d[0], r_out * d[1], r_out * d[2]))
    q3, q4 = g[G_QX], g[G_QX + 1]
    best = np.inf
    for sign in (1.0, -1.0):
        gap, q1, _, _, q2, _, _ = two_axes(w1, w2, u, v, sign, k)
        if gap > 0.0:
            continue
        if not (g[G_LO] - FEASIBLE_TOL_RAD <= q1 <= g[G_HI] + FEASIBLE_TOL_RAD
                and g[G_LO + 1] - FEASIBLE_TOL_RAD <= q2 <= g[G_HI + 1] + FEASIBLE_TOL_RAD):
            continue
        c = ((q1 - q_pref[0]) ** 2 + (q2 - q_pref[1]) ** 2 + (q3 - q_pref[2]) ** 2
             + (q4 - q_pref[3]) ** 2)
        if c < best:
            best = c
            q_row[0] = min(max(q1, g[G_LO]), g[G_HI])
            q_row[1] = min(max(q2, g[G_LO + 1]), g[G_HI + 1])
            q_row[2], q_row[3] = q3, q4
    return best < np.inf


__all__ = ["outer_sphere"]
