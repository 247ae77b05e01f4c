"""Numerical inverse kinematics for any body's arm: reach the target, or point at it.

The URDF bodies have no closed form; :func:`solve_ik_numerical` places a
frame of the arm (the hand by default) with batched damped least squares
(Levenberg-Marquardt) on the body's :class:`~nao_kin.chain.SerialChain`,
the joint limits kept by projection: a joint on a limit that the gradient
pushes outwards is held there for the step, and every step is clipped to the
box. Every target is solved at once, one batched step at a time. The
statuses are the Nao's (:mod:`nao_kin.ik`):

- ``"reached"``: the frame within :data:`REACH_TOL_M` of the target, found
  from the preferred posture (the body's default: the middle of its babbling
  ranges) or, failing that, from the :data:`N_STARTS` seed postures whose
  frames lie nearest the target (:data:`N_SEEDS` fixed in-limit postures);
- ``"pointing"``: out of reach, the farthest reachable point on the
  shoulder->target ray. The arm is first brought onto the ray anywhere
  (least squares across it, from the nearest point found); failing that,
  :data:`N_RADII` radii from the target's (or the arm's reach bound, if
  nearer) inwards are tried, each from the last solution and from the seed
  posture whose frame lies nearest that point of the ray, and the first
  reachable one kept. :data:`N_BISECT` bisections against the outer
  neighbour (the reach bound after a projection) then push it outwards;
- ``"nearest"``: no point of the ray reached (or the target is the shoulder
  itself): the nearest point found by the starts of ``"reached"``.

Local, not global: among the postures reaching a target the one found from
the preferred posture is returned (the redundancy resolved by the start, so a
tracking caller passing its current posture gets a nearby one), and the
nearest point is the best of the starts' local minima.
"""

from __future__ import annotations

import numpy as np

from nao_kin._checks import as_array
from nao_kin.chain import SerialChain, joint_origins_axes
from nao_kin.errors import InputError
from nao_kin.ik import NEAREST, POINTING, REACHED, IKResult

#: A target counts as reached within this distance (m) ...
REACH_TOL_M = 1e-7
#: ... and the solves go on to this one (a step or two more where they converge).
POLISH_TOL_M = 1e-12
#: Fixed seed postures (uniform in the limits, seed 0) and how many of them start a miss.
N_SEEDS, N_STARTS = 256, 4
#: Damped least-squares steps at most per solve (from a start, or per ray point).
MAX_STEPS, MAX_STEPS_RAY = 80, 40
#: Radii sampled along a pointing ray, then bisections.
N_RADII, N_BISECT = 24, 28
#: Initial damping (m^2) and the bound beyond which a solve has stalled.
_DAMPING0, _DAMPING_MAX = 1e-4, 1e6
#: A step this small (rad) means a local minimum.
_STEP_MIN_RAD = 1e-12


def damped_least_squares(
    chain: SerialChain, lower: np.ndarray, upper: np.ndarray, q0: np.ndarray,
    targets: np.ndarray, max_steps: int = MAX_STEPS, tol_m: float = POLISH_TOL_M,
    lines: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Postures within ``[lower, upper]`` putting the chain's end on the targets, from ``q0``.

    Levenberg-Marquardt per target (damping lowered after a step that
    shrinks the distance, raised after one that does not); joints on a limit
    that the gradient pushes outwards are frozen for the step.

    Parameters
    ----------
    chain : SerialChain
    lower, upper : ndarray, shape (k,), rad
    q0 : ndarray, shape (n, k), rad, within the limits
    targets : ndarray, shape (n, 3), m
    max_steps : int
    tol_m : float
        Rows stop once within this distance.
    lines : ndarray, shape (n, 3), optional
        Unit directions: the target of row ``i`` is then the whole line
        through ``targets[i]`` along ``lines[i]`` (the distance measured
        across it).

    Returns
    -------
    q : ndarray, shape (n, k), rad, within the limits
    distance_m : ndarray, shape (n,)
    """
    q = np.clip(np.array(q0, dtype=np.float64), lower, upper)
    e, J = _error(chain, q, targets, lines)
    dist = np.linalg.norm(e, axis=1)
    damping = np.full(q.shape[0], _DAMPING0)
    eye = np.eye(q.shape[1])
    active = dist > tol_m
    for _ in range(max_steps):
        idx = np.flatnonzero(active)
        if idx.size == 0:
            break
        Ji, ei, qi = J[idx], e[idx], q[idx]
        grad = np.einsum("nik,ni->nk", Ji, ei)  # J^T e: the descent direction in q
        frozen = ((qi <= lower) & (grad < 0.0)) | ((qi >= upper) & (grad > 0.0))
        Jf = np.where(frozen[:, None, :], 0.0, Ji)
        A = np.einsum("nik,nil->nkl", Jf, Jf) + damping[idx, None, None] * eye
        b = np.einsum("nik,ni->nk", Jf, ei)
        step = np.linalg.solve(A, b[:, :, None])[:, :, 0]
        q_new = np.clip(qi + step, lower, upper)
        e_new, J_new = _error(chain, q_new, targets[idx], None if lines is None else lines[idx])
        d_new = np.linalg.norm(e_new, axis=1)
        better = d_new < dist[idx]
        take = idx[better]
        q[take], J[take], e[take], dist[take] = q_new[better], J_new[better], e_new[better], \
            d_new[better]
        damping[take] = np.maximum(damping[take] * 0.3, 1e-15)
        damping[idx[~better]] *= 10.0
        moved = np.abs(q_new - qi).max(axis=1) > _STEP_MIN_RAD
        active[idx] = (dist[idx] > tol_m) & (damping[idx] < _DAMPING_MAX) & (moved | ~better)
    return q, dist


def _error(chain, q, targets, lines):
    """Target minus end point and the end's Jacobian, both across ``lines`` if given."""
    p, J = chain_jacobians(chain, q)
    e = targets - p
    if lines is not None:  # remove the components along the lines
        e = e - np.einsum("ni,ni->n", e, lines)[:, None] * lines
        J = J - lines[:, :, None] * np.einsum("ni,nik->nk", lines, J)[:, None, :]
    return e, J


def chain_jacobians(chain: SerialChain, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """End points and their Jacobians for a batch of postures.

    Parameters
    ----------
    chain : SerialChain
    q : ndarray, shape (n, k), rad

    Returns
    -------
    p : ndarray, shape (n, 3), m
        The end frame's origin, in the chain's root frame.
    J : ndarray, shape (n, 3, k), m/rad
        ``J[:, :, j] = w_j x (p - o_j)``: joint ``j``'s axis and origin in the root frame.
    """
    n, k = q.shape
    origins, axes, p = joint_origins_axes(chain, q)
    J = np.empty((n, 3, k))
    for j in range(k):
        J[:, :, j] = np.cross(axes[j], p - origins[j])
    return p, J


def seed_postures(lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """The :data:`N_SEEDS` fixed starts, uniform in the limits (seed 0), shape (N_SEEDS, k)."""
    return np.random.default_rng(0).uniform(lower, upper, (N_SEEDS, lower.shape[0]))


def reach_bound_m(chain: SerialChain) -> float:
    """An upper bound on the end's distance from the first joint's origin (m)."""
    return float(np.linalg.norm(chain.fixed_t[1:], axis=1).sum() + np.linalg.norm(chain.end_t))


def solve_ik_numerical(body, p_base: object, q_preferred: object | None = None,
                       frame: str | None = None) -> IKResult:
    """Arm postures that put ``frame`` on the targets, or point at them (see the module).

    Parameters
    ----------
    body : nao_kin.body.Body
    p_base : array-like, shape (..., 3), m
        Targets in the body's base frame.
    q_preferred : array-like, shape (n_arm,) or (..., n_arm), rad, optional
        Starting posture(s) within the limits, broadcast against the
        targets (the current posture when tracking); default the middle of
        the body's babbling ranges.
    frame : str, optional
        An arm frame of the body (default its hand frame).

    Returns
    -------
    IKResult
        ``q`` (..., n_arm), ``status`` (...), ``residual_m`` (...),
        ``p_hand_torso`` (..., 3): the placed frame, base frame.

    Raises
    ------
    InputError, JointLimitError
        Bad targets or preferred postures.
    URDFError
        A frame the body has no arm chain to.
    """
    chain = body.chain(body.hand_frame if frame is None else frame)
    if chain.joint_names != body.arm_joints:
        raise InputError(f"frame {chain.end_frame!r} is not moved by the arm joints "
                         f"{body.arm_joints}; pass an arm frame")
    p = as_array(p_base, (3,), "p_base")
    lead = p.shape[:-1]
    targets = np.ascontiguousarray(p.reshape(-1, 3))
    n, k = targets.shape[0], body.n_arm
    rest = body.babbling_ranges_rad.mean(axis=1)
    q_pref = rest if q_preferred is None else body.check_arm(q_preferred)
    try:
        q_pref = np.broadcast_to(q_pref, lead + (k,)).reshape(n, k)
    except ValueError:
        raise InputError(f"q_preferred of shape {np.shape(q_pref)} does not broadcast to the "
                         f"targets' {lead + (k,)}") from None
    lo, hi = body.arm_lower, body.arm_upper
    q, dist = damped_least_squares(chain, lo, hi, q_pref, targets)
    miss = np.flatnonzero(dist > REACH_TOL_M)
    if miss.size:
        q[miss], dist[miss] = _from_seeds(chain, lo, hi, targets[miss], q[miss], dist[miss])
    status = np.full(n, REACHED, dtype="<U8")
    miss = np.flatnonzero(dist > REACH_TOL_M)
    if miss.size:
        q_ray, on_ray = _farthest_on_ray(chain, lo, hi, body.shoulder_position, targets[miss],
                                         q[miss])
        q[miss[on_ray]] = q_ray[on_ray]
        status[miss] = np.where(on_ray, POINTING, NEAREST)
    placed = chain.positions(q)
    residual = np.linalg.norm(placed - targets, axis=1)
    return IKResult(q=q.reshape(lead + (k,)), status=status.reshape(lead),
                    residual_m=residual.reshape(lead), p_hand_torso=placed.reshape(lead + (3,)))


def _from_seeds(chain, lo, hi, targets, q_best, d_best):
    """Retry from the seeds nearest each target; the best of them and the first try."""
    seeds = seed_postures(lo, hi)
    p_seeds = chain.positions(seeds)
    m = targets.shape[0]
    d2 = ((targets[:, None, :] - p_seeds[None, :, :]) ** 2).sum(axis=2)
    nearest = np.argsort(d2, axis=1, kind="stable")[:, :N_STARTS]
    q0 = seeds[nearest].reshape(m * N_STARTS, -1)
    q, d = damped_least_squares(chain, lo, hi, q0, np.repeat(targets, N_STARTS, axis=0))
    q, d = q.reshape(m, N_STARTS, -1), d.reshape(m, N_STARTS)
    best = np.argmin(d, axis=1)
    d_seed = d[np.arange(m), best]
    use = d_seed < d_best
    q_best, d_best = q_best.copy(), d_best.copy()
    q_best[use], d_best[use] = q[np.arange(m), best][use], d_seed[use]
    return q_best, d_best


def _farthest_on_ray(chain, lo, hi, shoulder, targets, q_start):
    """The farthest reachable point of each shoulder->target ray: postures and whether found."""
    d = targets - shoulder
    radius = np.linalg.norm(d, axis=1)
    m = targets.shape[0]
    u = np.divide(d, radius[:, None], out=np.zeros_like(d), where=radius[:, None] > 0)
    r_top = np.minimum(radius, reach_bound_m(chain))
    q_lo = q_start.copy()
    r_lo = np.full(m, np.nan)
    r_hi = radius.copy()
    q_warm = q_start.copy()
    pending = np.flatnonzero(radius > 0)
    # first onto the ray anywhere, from the nearest point found; then outwards by bisection
    q, dist = damped_least_squares(chain, lo, hi, q_start, np.broadcast_to(shoulder, (m, 3)),
                                   MAX_STEPS, lines=u)
    r_on = np.einsum("ij,ij->i", chain.positions(q) - shoulder, u)
    ok = (dist <= REACH_TOL_M) & (r_on > 0) & (radius > 0)
    r_lo[ok], q_lo[ok] = r_on[ok], q[ok]
    r_hi[ok] = np.maximum(r_top[ok], r_on[ok])
    pending = pending[~ok[pending]]
    seeds = seed_postures(lo, hi)
    p_seeds = chain.positions(seeds)
    for j in range(N_RADII):  # outside in, from the last solution and from the nearest seed
        if pending.size == 0:
            break
        r = r_top[pending] * (N_RADII - j) / N_RADII
        points = shoulder + r[:, None] * u[pending]
        q, dist = damped_least_squares(chain, lo, hi, q_warm[pending], points, MAX_STEPS_RAY)
        nearest = np.argmin(((points[:, None, :] - p_seeds[None]) ** 2).sum(axis=2), axis=1)
        q_s, dist_s = damped_least_squares(chain, lo, hi, seeds[nearest], points, MAX_STEPS_RAY)
        use = dist_s < dist
        q[use], dist[use] = q_s[use], dist_s[use]
        q_warm[pending] = q
        ok = dist <= REACH_TOL_M
        hit = pending[ok]
        r_lo[hit], q_lo[hit] = r[ok], q[ok]
        if j > 0:
            r_hi[hit] = r_top[hit] * (N_RADII - j + 1) / N_RADII
        pending = pending[~ok]
    found = np.flatnonzero(np.isfinite(r_lo))
    for _ in range(N_BISECT):
        if found.size == 0:
            break
        r = 0.5 * (r_lo[found] + r_hi[found])
        q, dist = damped_least_squares(chain, lo, hi, q_lo[found],
                                       shoulder + r[:, None] * u[found], MAX_STEPS_RAY)
        ok = dist <= REACH_TOL_M
        r_lo[found[ok]], q_lo[found[ok]] = r[ok], q[ok]
        r_hi[found[~ok]] = r[~ok]
    return q_lo, np.isfinite(r_lo)


__all__ = [
    "MAX_STEPS",
    "N_BISECT",
    "N_RADII",
    "N_SEEDS",
    "N_STARTS",
    "POLISH_TOL_M",
    "REACH_TOL_M",
    "chain_jacobians",
    "damped_least_squares",
    "reach_bound_m",
    "seed_postures",
    "solve_ik_numerical",
]
