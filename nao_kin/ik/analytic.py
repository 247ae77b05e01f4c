"""The Nao's analytic inverse kinematics: put the hand point on a target, or point at it.

:func:`solve_ik` is closed form where the target can be reached (the elbow's
swivel circle, :mod:`nao_kin.ik.swivel`, searched for the posture nearest the
preferred one, :mod:`nao_kin.ik.search`), and falls back, in this order, to

- ``"pointing"``: the reachable point of largest radius on the
  shoulder->target ray, the arm stretched towards the target as far as the
  limits allow (exact on the ray): on the outer sphere in closed form
  (:mod:`nao_kin.ik.outer`), else by the elbow's search
  (:mod:`nao_kin.ik.farthest`), else by the exact search along the ray;
- ``"nearest"``: when no point of the ray can be reached (or the target is
  the shoulder centre and there is no ray), the nearest reachable point, by
  bounded least squares (:mod:`nao_kin.ik.nearest`).

Every returned posture lies within the joint limits (LWristYaw at 0).
Derivation, criterion and measured figures: ``docs/ik.md``.
"""

from __future__ import annotations

import numpy as np

from nao_kin._checks import as_array, broadcast_rows
from nao_kin.body import Body
from nao_kin.errors import InputError
from nao_kin.ik.farthest import farthest_batch
from nao_kin.ik.geometry import arm_geometry
from nao_kin.ik.nearest import nearest_postures
from nao_kin.ik.result import STATUSES, IKResult
from nao_kin.ik.search import solve_batch, workspace
from nao_kin.nao_names import ARM_JOINTS, HAND_FRAME

#: Default preferred posture [LShoulderPitch, LShoulderRoll, LElbowYaw, LElbowRoll] (rad):
#: the arm down and slightly forward (pitch 80 deg), out from the body (roll 17 deg), the
#: elbow bent by 57 deg: a relaxed stance, within the limits.
REST_POSTURE = np.array([1.40, 0.30, -1.39, -1.00])
REST_POSTURE.setflags(write=False)

#: Swivel angles sampled per target before refinement (grid step 5.6 deg), and the finer
#: grid searched when none of them is in limits.
N_SWIVEL, N_SWIVEL_FINE = 64, 256
#: Radii sampled along a pointing ray (outer to inner workspace radius), then bisections.
N_RADII, N_BISECT = 48, 32


def _swivel_grid(k: int) -> np.ndarray:
    """``[cos, sin]`` (2, k) of ``k`` swivel angles evenly spaced from 0."""
    phi = 2.0 * np.pi * np.arange(k) / k
    grid = np.ascontiguousarray([np.cos(phi), np.sin(phi)])
    grid.setflags(write=False)
    return grid


_GRIDS = (_swivel_grid(N_SWIVEL), _swivel_grid(N_SWIVEL_FINE))

#: :func:`~nao_kin.ik.search.solve_batch`'s ``found_out`` codes, and the index of each
#: one's status in :data:`~nao_kin.ik.result.STATUSES` (reached, pointing, nearest).
_FOUND_NONE, _FOUND_REACHED, _FOUND_RAY, _FOUND_LEFT = 0, 1, 2, 3
_FOUND_STATUS = np.array([2, 0, 1])


def solve_ik(
    nao: Body, p_torso: object, q_preferred: object | None = None, frame: str = HAND_FRAME,
    *, exact_ray: bool = False,
) -> IKResult:
    """Arm postures that put the hand point on the targets, or point at them.

    Closed form and exact for the Nao's offsets (elbow 15 mm off the upper
    arm's axis, hand point 12.31 mm below the forearm's). The redundant
    degree of freedom, the elbow's swivel about the shoulder->target line, is
    resolved by the joint-space criterion: the in-limit posture nearest to
    ``q_preferred`` (Euclidean distance in rad), searched over the whole
    swivel circle (64 samples, then local refinement; global up to arcs
    narrower than the sample step next to wider ones, see ``docs/ik.md``).

    Parameters
    ----------
    nao : NaoModel
    p_torso : array-like, shape (..., 3), m
        Targets for the hand point, torso frame.
    q_preferred : array-like, shape (4,) or (..., 4), rad, optional
        Preferred posture(s) within the limits, broadcast against the
        targets: the current posture when tracking a moving target.
        Default :data:`REST_POSTURE`.
    frame : str
        The point to place: the hand point ``"LHand"`` (default) or any frame
        fixed to the hand, e.g. the marker ``"LMarker"`` (the point the
        babbling observes). The closed form holds for any point fixed in the
        forearm, the wrist yaw at 0.
    exact_ray : bool
        Pointing answers by the search along the ray alone (48 radii, then
        bisections, each an exact search: ~2,000 targets/s), the reference
        of the default (the outer sphere in closed form, then the elbow's
        search, :mod:`nao_kin.ik.farthest`: ~177,000 targets/s), which is
        never nearer the shoulder than it (``docs/ik.md``).

    Returns
    -------
    IKResult
        ``q`` (..., 4), ``status`` (...), ``residual_m`` (...), ``p_hand_torso`` (..., 3).

    Raises
    ------
    InputError
        ``p_torso`` or ``q_preferred`` of the wrong shape, holding NaN or inf,
        or not broadcasting; ``nao`` not a :class:`NaoModel`.
    JointLimitError
        ``q_preferred`` outside the limits.
    URDFError
        ``frame`` unknown, or not moved by the four arm joints.
    """
    flat_p, flat_pref, lead = _check_targets(nao, p_torso, q_preferred)
    geometry = arm_geometry(nao, frame)
    n = flat_p.shape[0]
    q, found = np.empty((n, 4)), np.empty(n, dtype=np.int8)
    closed_form = not exact_ray
    args, radius = _kernel_args(geometry), np.empty(n)
    solve_batch(*args, flat_p, flat_pref, N_RADII, N_BISECT, closed_form, False, 0, q, found,
                radius)
    _off_the_sphere(geometry, args, flat_p, flat_pref, np.flatnonzero(found == _FOUND_LEFT), q,
                    found, radius)
    far = np.flatnonzero(found == _FOUND_NONE)
    if far.size:
        q[far] = nearest_postures(geometry, nao.chain(frame), flat_p[far], flat_pref[far])
    return _result(nao, frame, flat_p, q, found, lead)


def solve_ik_tracking(
    nao: Body, p_torso: object, q_start: object | None = None, frame: str = HAND_FRAME,
    *, exact_ray: bool = False,
) -> IKResult:
    """:func:`solve_ik` along a sequence of targets, each preferring the previous answer.

    The same answers as a loop of :func:`solve_ik` calls, one target each,
    ``q_preferred`` the previous call's ``q`` (tracking a moving target), in
    one compiled loop: only targets whose ray holds no reachable point
    (``"nearest"``) return to Python.

    Parameters
    ----------
    nao : NaoModel
    p_torso : array-like, shape (n, 3), m
        The targets, in order.
    q_start : array-like, shape (4,), rad, optional
        The posture preferred for the first target; default :data:`REST_POSTURE`.
    frame, exact_ray
        As in :func:`solve_ik`.

    Returns
    -------
    IKResult
        Shapes ``(n, ...)``.

    Raises
    ------
    InputError, JointLimitError, URDFError
        As :func:`solve_ik`; ``p_torso`` not of shape (n, 3), ``q_start`` not of shape (4,).
    """
    p = as_array(p_torso, (3,), "p_torso")
    if p.ndim != 2:
        raise InputError(f"p_torso must be a sequence of targets, shape (n, 3); got {p.shape}")
    if q_start is not None and np.shape(q_start) != (4,):
        raise InputError(f"q_start must be one posture, shape (4,); got {np.shape(q_start)}")
    start = REST_POSTURE if q_start is None else nao.check_arm(q_start)
    flat_p, q_pref, lead = _check_targets(nao, p, np.broadcast_to(start, p.shape[:1] + (4,)))
    geometry = arm_geometry(nao, frame)
    n = flat_p.shape[0]
    q, found, radius = np.empty((n, 4)), np.empty(n, dtype=np.int8), np.empty(n)
    args, chain, row = _kernel_args(geometry), nao.chain(frame), 0
    closed_form = not exact_ray
    while row < n:
        row = solve_batch(*args, flat_p, q_pref, N_RADII, N_BISECT, closed_form, True, row, q,
                          found, radius)
        if row < n and found[row] == _FOUND_LEFT:  # off the outer sphere
            _off_the_sphere(geometry, args, flat_p, q_pref, np.array([row]), q, found, radius)
        if row < n and found[row] == _FOUND_NONE:  # nothing on the ray: the nearest point
            q[row] = nearest_postures(geometry, chain, flat_p[row:row + 1], q_pref[row:row + 1])[0]
        if row < n:  # then on from the next target
            if row + 1 < n:
                q_pref[row + 1] = q[row]
            row += 1
    return _result(nao, frame, flat_p, q, found, lead)


def load_kernels(nao: Body, frame: str = HAND_FRAME) -> None:
    """Compile (or load from numba's cache) every kernel :func:`solve_ik` may run for ``frame``.

    The search (:func:`~nao_kin.ik.search.solve_batch`) and the elbow's
    search off the outer sphere (:func:`~nao_kin.ik.farthest.farthest_batch`,
    otherwise compiled on its first use), each called on one target; for a
    process that will need them and has time to spare now (e.g. in
    parallel with other work on an empty cache).
    """
    geometry = arm_geometry(nao, frame)
    p = np.ascontiguousarray(nao.shoulder_position[None, :] + [[0.0, 0.3, 0.0]])
    q_pref = np.array(REST_POSTURE[None, :])
    q, found, radius = np.empty((1, 4)), np.zeros(1, dtype=np.int8), np.empty(1)
    solve_batch(*_kernel_args(geometry), p, q_pref, N_RADII, N_BISECT, True, False, 0, q, found,
                radius)
    farthest_batch(geometry.kernel_array, geometry.elbow_table, p, q_pref,
                   np.zeros(1, dtype=np.int64), q, found, radius)


def _off_the_sphere(geometry, args, p, q_pref, rows, q, found, radius):
    """Answer ``rows`` (found 3: the outer sphere out of the limits) in place.

    The elbow's search (:func:`~nao_kin.ik.farthest.farthest_batch`), then,
    where it finds nothing, the exact search along the ray, then (found 0)
    the caller's nearest point.
    """
    if rows.size == 0:
        return
    farthest_batch(geometry.kernel_array, geometry.elbow_table, p, q_pref, rows, q, found,
                   radius)
    rows = rows[found[rows] == _FOUND_LEFT]
    if rows.size:
        sub_q, sub_radius = np.empty((rows.size, 4)), np.empty(rows.size)
        sub_found = np.empty(rows.size, dtype=np.int8)
        solve_batch(*args, np.ascontiguousarray(p[rows]), np.ascontiguousarray(q_pref[rows]),
                    N_RADII, N_BISECT, False, False, 0, sub_q, sub_found, sub_radius)
        q[rows], found[rows], radius[rows] = sub_q, sub_found, sub_radius


def _result(nao, frame, flat_p, q, found, lead):
    """The :class:`IKResult` of the postures ``q`` (n, 4) found as ``found`` (n,) says."""
    status = np.array(STATUSES)[_FOUND_STATUS[found]]
    hand = nao.chain(frame).positions(q)
    residual = np.linalg.norm(hand - flat_p, axis=1)
    return IKResult(
        q=q.reshape(lead + (4,)),
        status=status.reshape(lead),
        residual_m=residual.reshape(lead),
        p_hand_torso=hand.reshape(lead + (3,)),
    )


def reachable(nao: Body, p_torso: object, frame: str = HAND_FRAME) -> np.ndarray:
    """Whether an in-limit posture puts the point ``frame`` on each target.

    The closed-form search of :func:`solve_ik` alone (no pointing, no
    nearest point): as fast as the reachable case.

    Parameters
    ----------
    nao : NaoModel
    p_torso : array-like, shape (..., 3), m
    frame : str
        As in :func:`solve_ik`.

    Returns
    -------
    ndarray of bool, shape (...)

    Raises
    ------
    InputError
        As :func:`solve_ik`.
    """
    flat_p, flat_pref, lead = _check_targets(nao, p_torso, None)
    n = flat_p.shape[0]
    found = np.empty(n, dtype=np.int8)
    solve_batch(*_kernel_args(arm_geometry(nao, frame)), flat_p, flat_pref, 0, 0, False, False, 0,
                np.empty((n, 4)), found, np.empty(n))
    return (found == _FOUND_REACHED).reshape(lead)


def _kernel_args(geometry):
    """The kernels' leading arguments: geometry, the two grids and fresh scratch arrays."""
    g = geometry.kernel_array
    return (g, *_GRIDS, *workspace(g, *_GRIDS))


def _check_targets(nao, p_torso, q_preferred):
    """Targets (n, 3) and preferred postures (n, 4), fresh C arrays, and the leading shape."""
    if not (isinstance(nao, Body) and nao.arm_joints == ARM_JOINTS):
        raise InputError(f"nao must be the Nao, a NaoModel (NaoModel.load()), got "
                         f"{type(nao).__name__}")
    p = as_array(p_torso, (3,), "p_torso")
    lead = p.shape[:-1]
    q_pref = REST_POSTURE if q_preferred is None else nao.check_arm(q_preferred)
    q_pref = broadcast_rows(q_pref, lead, "q_preferred")
    # fresh writable C arrays, whatever came in (read-only views, broadcasts): the kernel
    # is compiled for one array type only
    flat_p = np.array(p.reshape(-1, 3), dtype=np.float64, order="C")
    return flat_p, np.array(q_pref, dtype=np.float64, order="C"), lead
