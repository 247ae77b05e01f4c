"""The left arm's geometry for the closed-form inverse kinematics, read off the model.

The closed form (:mod:`nao_kin.ik.swivel`) needs the arm to be two pairs of
intersecting revolute axes: LShoulderPitch and LShoulderRoll meeting at the
shoulder centre ``S``, LElbowYaw and LElbowRoll meeting at the elbow centre
``E``. Every number comes from the hand's :class:`~nao_kin.chain.SerialChain`,
which reads the Pinocchio model; nothing here repeats a dimension. With the
chain ``T = F1 A1(q1) F2 A2(q2) F3 A3(q3) F4 A4(q4) E`` (``F_k = (R_k, t_k)``
the fixed placements, ``t_2 = t_4 = 0``):

``p_hand = S + M (t_3 + R_3 A_3 R_4 A_4 e)``, ``M = R_1 A_1 R_2 A_2``,

so ``|E - S| = |t_3|`` and ``|p_hand - E| = |e|`` for every posture.
"""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from nao_kin.body import Body
from nao_kin.errors import URDFError
from nao_kin.nao_names import HAND_FRAME

#: Joint origins closer than this (m) coincide.
_COINCIDE_TOL_M = 1e-12
#: Axes with |cos(angle)| above this are parallel (the two-axis subproblem needs them apart).
_PARALLEL_COS = 1.0 - 1e-9
#: How many in-limit postures seed the nearest-point search (fixed seed: deterministic).
N_SEED_POSTURES = 32768
#: Elbow yaw and roll samples of :attr:`ArmGeometry.elbow_table` (over each joint's range).
N_ELBOW_YAW, N_ELBOW_ROLL = 64, 32

#: Rows of :attr:`ArmGeometry.vectors`.
V_SHOULDER, V_W1, V_W2P, V_W2, V_P2, V_W3, V_W4P, V_P4 = range(8)
#: Rows of :attr:`ArmGeometry.rotations`.
R_1, R_2, R_3 = range(3)
#: Offsets in :attr:`ArmGeometry.kernel_array`: the vectors (3 each, in the order of the
#: ``V_*`` rows), the rotations (9 each, row-major), the limits (4 each), the lengths
#: ``a``, ``b``, the radius range, the two subproblems (8 each), the numbers of shoulder and
#: elbow root branches and the branches (2 slots each), the stretched arm (the hand vector
#: ``G_PU``, its subproblem ``G_SUB_U``, elbow yaw and roll ``G_QX``: see
#: :attr:`ArmGeometry.stretched`); ``NG`` entries in all.
G_S, G_W1, G_W2P, G_W2, G_P2, G_W3, G_W4P, G_P4 = range(0, 24, 3)
G_R1, G_R2, G_R3 = range(24, 51, 9)
G_LO, G_HI, G_A, G_B, G_RMIN, G_RMAX = 51, 55, 59, 60, 61, 62
G_SUB_S, G_SUB_E, G_NS, G_NE, G_SIGNS_S, G_SIGNS_E = 63, 71, 79, 80, 81, 83
G_PU, G_SUB_U, G_QX, NG = 85, 88, 96, 98


@dataclass(frozen=True, eq=False)
class ArmGeometry:
    """What the arm's closed-form IK needs, in kernel-ready arrays.

    Attributes
    ----------
    vectors : ndarray, shape (8, 3)
        Rows (see the ``V_*`` constants): the shoulder centre ``S`` in the
        torso frame (m); the pitch axis ``w1`` (joint-1 frame); the roll axis
        in the joint-1 frame ``R_2 w2`` and in its own frame ``w2``; the
        upper-arm vector ``R_2 t_3`` (joint-1 frame, m); the elbow-yaw axis
        ``w3``; the elbow-roll axis ``R_4 w4`` (yaw frame); the hand vector
        ``R_4 e`` (yaw frame, m).
    rotations : ndarray, shape (3, 3, 3)
        ``R_1, R_2, R_3``: fixed rotations of the pitch, roll and yaw joints.
    upper_arm_m, forearm_m : float
        ``|E - S|`` and ``|p_hand - E|``, constant over all postures (m).
    lower, upper : ndarray, shape (4,)
        Arm joint limits (rad).
    shoulder_signs, elbow_signs : tuple of float
        The root branches (+1, -1) of each two-axis subproblem that can lie
        within the limits (see :func:`_feasible_signs`); on the Nao one each.
    radius_range_m : ndarray, shape (2,)
        Smallest and largest shoulder-to-hand distance within the limits (m).
    q_radius_extremes : ndarray, shape (2, 4)
        In-limit postures at the inner and the outer radius (rad).
    subproblems : ndarray, shape (2, 8)
        Constants of the shoulder and elbow two-axis subproblems
        (:func:`nao_kin.ik.swivel.two_axes`): ``w1.w2``, ``1 / ((w1.w2)^2 - 1)``,
        ``w1 x w2``, ``1 / |w1 x w2|^2``, ``|p|^2``, ``w2.p``.
    stretched : ndarray, shape (13,)
        The arm at its outer radius (elbow yaw and roll of
        ``q_radius_extremes[1]``), shoulder pitch and roll at 0: the hand
        vector ``u`` in the joint-1 frame (m, ``|u|`` the outer radius), the
        constants of the subproblem ``Rot(w1, q1) Rot(R2 w2, q2) u = v``
        (as :attr:`subproblems`), the elbow yaw and roll (rad).
    seed_q : ndarray, shape (N_SEED_POSTURES, 4)
        Random in-limit postures (seed 0) with their hand points ``seed_p_torso``
        (m), the starts of the nearest-point search.
    elbow_table : ndarray, shape (N_ELBOW_YAW * N_ELBOW_ROLL, 6)
        A grid of elbow postures over the elbow's limits, rows sorted by
        radius, largest first: elbow yaw and roll (rad), the hand vector
        ``u`` in the joint-1 frame with the shoulder at 0 (m) and ``|u|``
        (m); the starts of :func:`nao_kin.ik.farthest.farthest_on_ray`.
    """

    vectors: np.ndarray
    rotations: np.ndarray
    upper_arm_m: float
    forearm_m: float
    lower: np.ndarray
    upper: np.ndarray
    shoulder_signs: tuple[float, ...]
    elbow_signs: tuple[float, ...]
    radius_range_m: np.ndarray
    q_radius_extremes: np.ndarray
    subproblems: np.ndarray
    stretched: np.ndarray
    seed_q: np.ndarray
    seed_p_torso: np.ndarray
    elbow_table: np.ndarray

    @classmethod
    def from_model(cls, nao: Body, frame: str = HAND_FRAME) -> ArmGeometry:
        """Read the geometry off ``nao``'s chain to ``frame`` and check the closed form's premises.

        ``frame`` is the point to place: the hand point (default) or any frame
        fixed to the hand, e.g. ``"LMarker"``.

        Raises
        ------
        URDFError
            If ``frame`` is not moved by the four arm joints, the shoulder or
            elbow axes do not meet, a pair is parallel, or a limit lies beyond
            ±pi (angles are recovered with ``atan2``).
        """
        chain = nao.chain(frame)
        names = chain.joint_names
        if names != tuple(nao.arm_joints):
            raise URDFError(f"frame {frame!r} is moved by {names}, not by the arm joints "
                            f"{nao.arm_joints}; pass a frame of the hand (LHand, LMarker)")
        R, t, w = chain.fixed_R, chain.fixed_t, chain.axes
        for k in (1, 3):
            if np.linalg.norm(t[k]) > _COINCIDE_TOL_M:
                raise URDFError(
                    f"{names[k]} is {np.linalg.norm(t[k]):.3g} m from {names[k - 1]}; the "
                    "closed-form IK needs the two axes to meet (fix the URDF origins)"
                )
        w2p, w4p = R[1] @ w[1], R[3] @ w[3]
        for a, b, k in ((w[0], w2p, 0), (w[2], w4p, 2)):
            if abs(float(a @ b)) > _PARALLEL_COS:
                raise URDFError(f"{names[k]} and {names[k + 1]} have parallel axes; "
                                "the closed-form IK needs them apart")
        lower, upper = nao.arm_lower.copy(), nao.arm_upper.copy()
        if (lower < -math.pi).any() or (upper > math.pi).any():
            raise URDFError("arm limits beyond ±pi are not supported by the closed-form IK")
        p2, p4 = R[1] @ t[2], R[3] @ chain.end_t
        vectors = np.array([t[0], w[0], w2p, w[1], p2, w[2], w4p, p4])
        r_range, q_ext = _radius_extremes(chain, lower, upper)
        rng = np.random.default_rng(0)
        seed_q = rng.uniform(lower, upper, (N_SEED_POSTURES, 4))
        q_out = q_ext[1] * np.array([0.0, 0.0, 1.0, 1.0])
        u = R[0].T @ (chain.positions(q_out) - t[0])
        return cls(
            vectors=_frozen(vectors),
            rotations=_frozen(np.array(R[:3])),
            upper_arm_m=float(np.linalg.norm(p2)),
            forearm_m=float(np.linalg.norm(p4)),
            lower=_frozen(lower),
            upper=_frozen(upper),
            shoulder_signs=_feasible_signs(w[0], w2p, p2, lower[1], upper[1]),
            elbow_signs=_feasible_signs(w[2], w4p, p4, lower[3], upper[3]),
            radius_range_m=_frozen(r_range),
            q_radius_extremes=_frozen(q_ext),
            subproblems=_frozen([_subproblem(w[0], w2p, p2), _subproblem(w[2], w4p, p4)]),
            stretched=_frozen([*u, *_subproblem(w[0], w2p, u), *q_out[2:]]),
            seed_q=_frozen(seed_q),
            seed_p_torso=_frozen(chain.positions(seed_q)),
            elbow_table=_frozen(_elbow_table(chain, lower, upper, R[0])),
        )


    @cached_property
    def kernel_array(self) -> np.ndarray:
        """Everything the kernels of :mod:`nao_kin.ik.search` need, in one float array.

        Shape ``(NG,)``, read-only, laid out by the ``G_*`` offsets: the
        :attr:`vectors` row by row, the :attr:`rotations` row-major, the
        limits, ``a = |E - S|`` and ``b = |p_hand - E|``, the
        :attr:`radius_range_m`, the :attr:`subproblems`, then the numbers of
        root branches and the branches (padded with 0), :attr:`stretched`. One array of one type:
        the kernels compile once, and a kernel takes it as values
        (:func:`nao_kin.ik.jit.values`) where its loops must vectorize.
        """
        g = np.zeros(NG)
        g[G_S:G_R1] = self.vectors.ravel()
        g[G_R1:G_LO] = self.rotations.ravel()
        g[G_LO:G_HI], g[G_HI:G_A] = self.lower, self.upper
        g[G_A], g[G_B] = self.upper_arm_m, self.forearm_m
        g[G_RMIN:G_SUB_S] = self.radius_range_m
        g[G_SUB_S:G_NS] = self.subproblems.ravel()
        g[G_NS], g[G_NE] = len(self.shoulder_signs), len(self.elbow_signs)
        g[G_SIGNS_S:G_SIGNS_S + len(self.shoulder_signs)] = self.shoulder_signs
        g[G_SIGNS_E:G_SIGNS_E + len(self.elbow_signs)] = self.elbow_signs
        g[G_PU:NG] = self.stretched
        return _frozen(g)


_CACHE: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def arm_geometry(nao: Body, frame: str = HAND_FRAME) -> ArmGeometry:
    """The :class:`ArmGeometry` of ``nao`` for the point ``frame``, built once and cached."""
    per_frame = _CACHE.setdefault(nao, {})
    geometry = per_frame.get(frame)
    if geometry is None:
        geometry = per_frame[frame] = ArmGeometry.from_model(nao, frame)
    return geometry


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.ascontiguousarray(a, dtype=np.float64)
    a.setflags(write=False)
    return a


def _subproblem(w1: np.ndarray, w2: np.ndarray, p: np.ndarray) -> list[float]:
    """The constants of ``Rot(w1, a) Rot(w2, b) p = q`` (see :attr:`ArmGeometry.subproblems`)."""
    c12 = float(w1 @ w2)
    n = np.cross(w1, w2)
    return [c12, 1.0 / (c12 * c12 - 1.0), *n, 1.0 / float(n @ n), float(p @ p), float(w2 @ p)]


def _feasible_signs(
    w1: np.ndarray, w2: np.ndarray, p: np.ndarray, lo: float, hi: float
) -> tuple[float, ...]:
    """Root branches of ``Rot(w1, a) Rot(w2, b) p = q`` possible for ``b`` in ``[lo, hi]``.

    The two roots differ in the sign of ``(w1 x w2) . Rot(w2, b) p``, a
    sinusoid ``A + B cos b + C sin b`` of the second angle; its extremes over
    the interval (end points and interior critical points) decide which signs
    occur.
    """
    n = np.cross(w1, w2)
    along = w2 * (w2 @ p)
    A, B, C = n @ along, n @ (p - along), n @ np.cross(w2, p)
    crit = math.atan2(C, B)
    angles = [lo, hi] + [crit + k * math.pi for k in range(-3, 4)
                         if lo < crit + k * math.pi < hi]
    values = [A + B * math.cos(b) + C * math.sin(b) for b in angles]
    signs = tuple(s for s, ok in ((1.0, max(values) > -1e-12), (-1.0, min(values) < 1e-12))
                  if ok)
    return signs


def _elbow_table(chain, lower: np.ndarray, upper: np.ndarray, R1: np.ndarray) -> np.ndarray:
    """:attr:`ArmGeometry.elbow_table`: the elbow grid, hand vectors and radii, farthest first."""
    q3, q4 = np.meshgrid(np.linspace(lower[2], upper[2], N_ELBOW_YAW),
                         np.linspace(lower[3], upper[3], N_ELBOW_ROLL), indexing="ij")
    q = np.zeros((q3.size, 4))
    q[:, 2], q[:, 3] = q3.ravel(), q4.ravel()
    u = (chain.positions(q) - chain.fixed_t[0]) @ R1  # R1^T (p - S), row by row
    r = np.linalg.norm(u, axis=1)
    table = np.column_stack([q[:, 2:], u, r])
    return np.ascontiguousarray(table[np.argsort(-r, kind="stable")])


def _radius_extremes(chain, lower: np.ndarray, upper: np.ndarray):
    """Smallest and largest ``|p_hand - S|`` over the limits, and postures attaining them.

    The distance depends on elbow yaw and elbow roll only: a 201 x 201 grid
    over their limits, refined by bounded L-BFGS-B from the best grid point.
    Shoulder pitch and roll are held at 0 (within the limits).
    """
    from scipy.optimize import minimize  # imported here: keeps ``import nao_kin`` light

    s = chain.fixed_t[0]

    def radius(q34: np.ndarray) -> np.ndarray:
        q = np.zeros(q34.shape[:-1] + (4,))
        q[..., 2:] = q34
        return np.linalg.norm(chain.positions(q) - s, axis=-1)

    g3, g4 = np.meshgrid(np.linspace(lower[2], upper[2], 201), np.linspace(lower[3], upper[3], 201))
    grid = np.stack([g3.ravel(), g4.ravel()], axis=-1)
    r = radius(grid)
    bounds = list(zip(lower[2:], upper[2:], strict=True))
    out_r, out_q = np.empty(2), np.zeros((2, 4))
    for k, sign in enumerate((1.0, -1.0)):
        start = grid[np.argmin(sign * r)]
        res = minimize(lambda x, sign=sign: sign * radius(x), start, method="L-BFGS-B",
                       bounds=bounds, options={"ftol": 1e-15, "gtol": 1e-12})
        best = res.x if sign * radius(res.x) <= sign * radius(start) else start
        out_q[k, 2:] = np.clip(best, lower[2:], upper[2:])
        out_r[k] = radius(out_q[k, 2:])
    return out_r, out_q
