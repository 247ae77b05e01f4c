"""Pointing: the shoulder->target ray, followed as far as the arm reaches, and measured.

:func:`pointing_angle_deg` is the evaluation's measure: the angle at the
shoulder centre between the ray to the hand point and the ray to the
target. :func:`point_batch` is what :func:`nao_kin.solve_ik` does for targets
out of reach (status ``"pointing"``): the reachable point of largest radius on
the ray, each candidate radius solved exactly by
:func:`nao_kin.ik_search.solve_one`.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from nao_kin._checks import as_array
from nao_kin.errors import InputError
from nao_kin.ik_search import clamp_into, solve_one, workspace
from nao_kin.ik_swivel import FASTMATH
from nao_kin.model import HAND_FRAME, NaoModel

_jit = numba.njit(cache=True, error_model="numpy", fastmath=FASTMATH)


def pointing_angle_deg(
    nao: NaoModel, q_arm: object, p_torso: object, frame: str = HAND_FRAME
) -> np.ndarray:
    """Angle between the shoulder->hand and the shoulder->target rays, in degrees.

    Parameters
    ----------
    nao : NaoModel
    q_arm : array-like, shape (..., 4), rad
        Arm postures, within the limits.
    p_torso : array-like, shape (..., 3), m
        Targets in the torso frame; broadcast against ``q_arm``'s leading axes.
    frame : str
        The hand's point whose ray is measured (``"LHand"``, or ``"LMarker"``).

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
    q = nao.check_arm(q_arm)
    p = as_array(p_torso, (3,), "p_torso")
    try:
        np.broadcast_shapes(q.shape[:-1], p.shape[:-1])
    except ValueError:
        raise InputError(
            f"q_arm {q.shape} and p_torso {p.shape} do not broadcast over their leading axes"
        ) from None
    to_hand = nao.chain(frame).positions(q) - nao.shoulder_position
    to_target = p - nao.shoulder_position
    sin_ = np.linalg.norm(np.cross(to_hand, to_target), axis=-1)
    cos_ = np.einsum("...i,...i->...", to_hand, to_target)
    angle = np.degrees(np.arctan2(sin_, cos_))
    return np.where(np.any(to_target != 0.0, axis=-1), angle, np.nan)


@_jit
def _solve_on_ray(args, d, r, s, q_pref, work):  # pragma: no cover
    """:func:`solve_one` at radius ``s`` on the ray along ``d`` (length ``r``) from the shoulder."""
    geo, signs_s, signs_e, grids = args
    vec = geo[0]
    x = (vec[0][0] + s * d[0] / r, vec[0][1] + s * d[1] / r, vec[0][2] + s * d[2] / r)
    return solve_one(geo, signs_s, signs_e, grids, x, q_pref, work[0], work[1], work[2])


@_jit
def point_batch(args, p, q_pref, n_radii, n_bisect, q_out, ok_out, radius_out):  # pragma: no cover
    """The reachable point of largest radius on each shoulder->target ray.

    Radii from the outer workspace radius down to the inner one, ``n_radii``
    of them; the first reachable one and its outer neighbour bracket the
    largest reachable radius, refined by ``n_bisect`` bisections (each step
    an exact :func:`solve_one`). Writes ``q_out`` (n, 4) for the answer (the
    bracket's reachable end), ``radius_out`` (n,) its radius (m), and
    ``ok_out`` (n,): False where no radius of the ray is reachable or the
    target is at the shoulder centre.
    """
    geo = args[0]
    vec, r_range = geo[0], geo[5]
    work = workspace(args[1], args[2], args[3])
    best = work[2]
    kept = np.empty(5)
    for i in range(p.shape[0]):
        d = (p[i, 0] - vec[0][0], p[i, 1] - vec[0][1], p[i, 2] - vec[0][2])
        r = math.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
        ok_out[i] = False
        if r == 0.0:
            continue
        s_in = s_out = r_range[1]
        for j in range(n_radii):
            s = r_range[1] - j * (r_range[1] - r_range[0]) / (n_radii - 1)
            if _solve_on_ray(args, d, r, s, q_pref[i], work):
                ok_out[i] = True
                s_in = s
                kept[:] = best
                break
            s_out = s
        if not ok_out[i]:
            continue
        for _ in range(n_bisect):
            if s_out <= s_in:
                break
            s = 0.5 * (s_in + s_out)
            if _solve_on_ray(args, d, r, s, q_pref[i], work):
                s_in = s
                kept[:] = best
            else:
                s_out = s
        radius_out[i] = s_in
        clamp_into(kept, geo[2], geo[3], q_out[i])
