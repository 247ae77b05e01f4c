"""How the pointing experiment's arm reaches each chosen posture: at once, or moving.

``"instant"`` (the default: docs/realism.md, "Defaults"): the arm is at each frame's chosen
posture in that frame, as the pointing experiment always did (``reproduce``'s
numbers unchanged). ``"follow"``: each camera frame (30 Hz) the chosen
posture is the command, and the real posture moves towards it under per-joint
speed and acceleration limits, the babbling's
(:class:`babbling.strategies.RandomTargets`'s defaults, read from its fields:
0.5 rad/s and 2.0 rad/s^2), so the arm lags behind a moving object as the
real robot's does. Which mode becomes the default is left to the effects
study of issue 16.

The follower (:func:`follow`) is the time-optimal decelerate-to-stop rule in
discrete time, per joint: with the arm's step per frame ``s`` (rad) and the
acceleration's step ``u = A dt^2``, the largest step towards the target from
which braking at full deceleration (steps ``s - u``, ``s - 2u``, ..., 0)
still stops at or before the target is taken, within ``u`` of the last step
and within ``V dt``. Braking from any step so chosen is always feasible, so
the acceleration limit is never broken, the arm never passes a target that
stays put and arrives on it exactly (the last step is the remaining
distance); a target that jumps behind a moving arm is reached after braking.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numba
import numpy as np

from babbling.strategies import RandomTargets
from eval.errors import EvalInputError
from eval.experiments.defaults import ARM_MOTIONS, DEFAULT_ARM_MOTION

#: The babbling strategy's field defaults: the limits the moving arm shares with babbling.
_BABBLING = {f.name: f.default for f in dataclasses.fields(RandomTargets)}
#: Joint speed limit of the babbling (``RandomTargets.max_speed_rad_s``), rad/s.
BABBLING_MAX_SPEED_RAD_S = _BABBLING["max_speed_rad_s"]
#: Joint acceleration limit of the babbling (``RandomTargets.max_accel_rad_s2``), rad/s^2.
BABBLING_MAX_ACCEL_RAD_S2 = _BABBLING["max_accel_rad_s2"]


def _limit(value, name: str, n_joints: int, allow_none: bool) -> np.ndarray:
    """One positive limit per joint, shape (n_joints,); inf for None where allowed."""
    if value is None and allow_none:
        return np.full(n_joints, np.inf)
    try:
        arr = np.broadcast_to(np.asarray(value, dtype=np.float64), (n_joints,))
    except (TypeError, ValueError):
        arr = None
    if arr is None or not (np.isfinite(arr).all() and (arr > 0).all()):
        raise EvalInputError(f"{name} must be a positive number or one per arm joint "
                             f"({n_joints}), got {value!r}")
    return np.array(arr)


@dataclass(frozen=True)
class ArmMotion:
    """How the arm reaches the chosen postures in the pointing experiment.

    Attributes
    ----------
    mode : str
        ``"instant"`` (default: the chosen posture in the same frame) or
        ``"follow"`` (a speed- and acceleration-limited follower at the
        camera's rate, :func:`follow`).
    max_speed_rad_s : float or tuple of float
        Per-joint speed limit of ``"follow"`` (default the babbling's,
        :data:`BABBLING_MAX_SPEED_RAD_S`).
    max_accel_rad_s2 : float, tuple of float, or None
        Per-joint acceleration limit of ``"follow"`` (default the babbling's,
        :data:`BABBLING_MAX_ACCEL_RAD_S2`); None: full speed at once.
    """

    mode: str = DEFAULT_ARM_MOTION
    max_speed_rad_s: float | tuple[float, ...] = BABBLING_MAX_SPEED_RAD_S
    max_accel_rad_s2: float | tuple[float, ...] | None = BABBLING_MAX_ACCEL_RAD_S2

    def __post_init__(self) -> None:
        if self.mode not in ARM_MOTIONS:
            raise EvalInputError(f"arm_motion must be one of {', '.join(ARM_MOTIONS)}, "
                                 f"got {self.mode!r}")
        for name in ("max_speed_rad_s", "max_accel_rad_s2"):
            value = getattr(self, name)
            if value is not None and np.ndim(value):
                object.__setattr__(self, name, tuple(float(v) for v in value))
            _limit(value, name, max(1, np.size(value)), name == "max_accel_rad_s2")

    @classmethod
    def of(cls, value: str | ArmMotion | None) -> ArmMotion:
        """``value`` as an ArmMotion: a mode's name (babbling's limits) or itself; None: default."""
        if value is None:
            return cls()
        return value if isinstance(value, ArmMotion) else cls(mode=value)

    @property
    def moving(self) -> bool:
        """Whether the arm follows under limits (``"follow"``)."""
        return self.mode == "follow"

    def to_dict(self) -> dict:
        """Plain dict (the pointing summary's ``arm_motion``)."""
        return dataclasses.asdict(self)

    def follow(self, q_cmd_rad: np.ndarray, start_rad: np.ndarray, dt_s: float) -> np.ndarray:
        """:func:`follow` with this motion's limits."""
        return follow(q_cmd_rad, start_rad, self.max_speed_rad_s, self.max_accel_rad_s2, dt_s)


def follow(q_cmd_rad: np.ndarray, start_rad: np.ndarray, max_speed_rad_s,
           max_accel_rad_s2, dt_s: float) -> np.ndarray:
    """The real postures of an arm that follows ``q_cmd_rad`` frame by frame under limits.

    Parameters
    ----------
    q_cmd_rad : ndarray, shape (n, k), rad
        The commanded posture of each frame.
    start_rad : ndarray, shape (k,), rad
        The posture before the first frame, at rest.
    max_speed_rad_s : float, ndarray of shape (k,), or None, rad/s
        None: no speed limit.
    max_accel_rad_s2 : float, ndarray of shape (k,), or None, rad/s^2
        None: no acceleration limit (full speed at once).
    dt_s : float
        Frame period, s.

    Returns
    -------
    ndarray, shape (n, k), rad
        Row ``i``: the posture at the end of frame ``i``, after one step towards
        ``q_cmd_rad[i]``. Finite differences over ``dt_s`` (from ``start_rad``
        at rest) stay within the speed limit and their differences within the
        acceleration limit. Without limits (None, None): ``q_cmd_rad`` itself.
    """
    q_cmd = np.ascontiguousarray(q_cmd_rad, dtype=np.float64)
    if q_cmd.ndim != 2:
        raise EvalInputError(f"q_cmd_rad must have shape (n, k), got {q_cmd.shape}")
    k = q_cmd.shape[1]
    if not (isinstance(dt_s, (int, float)) and math.isfinite(dt_s) and dt_s > 0):
        raise EvalInputError(f"dt_s must be a positive number of seconds, got {dt_s!r}")
    speed = _limit(max_speed_rad_s, "max_speed_rad_s", k, allow_none=True)
    accel = _limit(max_accel_rad_s2, "max_accel_rad_s2", k, allow_none=True)
    start = np.ascontiguousarray(np.broadcast_to(start_rad, (k,)), dtype=np.float64)
    out = np.empty_like(q_cmd)
    _follow_kernel(q_cmd, start, speed * dt_s, accel * dt_s * dt_s, out)
    return out


#: A step passing its target by at most this (rad, relative to 1 + |target|) is rounding.
_SNAP_RAD = 1e-14


@numba.njit(cache=True, fastmath=False)
def _braking_step(e: float, u: float) -> float:  # pragma: no cover - jitted
    """The largest step (>= 0) from which braking by ``u`` per frame stops within ``e`` >= 0.

    With ``n`` full decrements the distance covered is ``(n + 1) s - u n (n + 1) / 2``;
    ``n`` is the largest integer with ``u n (n + 1) / 2 <= e``.
    """
    if math.isinf(u):
        return e
    n = math.floor((math.sqrt(1.0 + 8.0 * e / u) - 1.0) / 2.0)
    while u * (n + 1) * (n + 2) / 2.0 <= e:
        n += 1
    while n > 0 and u * n * (n + 1) / 2.0 > e:
        n -= 1
    return e / (n + 1) + n * u / 2.0


@numba.njit(cache=True, fastmath=False)
def _follow_kernel(q_cmd, start, v_step, u_step, out):  # pragma: no cover - jitted
    """Per joint, frame by frame: step towards the command on the braking curve, within limits."""
    n, k = q_cmd.shape
    for j in range(k):
        q = start[j]
        s_prev = 0.0
        v = v_step[j]
        u = u_step[j]
        for i in range(n):
            e = q_cmd[i, j] - q
            g = _braking_step(abs(e), u)
            if e < 0.0:
                g = -g
            s = min(max(g, s_prev - u), s_prev + u)
            s = min(max(s, -v), v)
            target = q_cmd[i, j]
            q = q + s
            # the braking curve never passes a target but by rounding (a few ulps): snap
            # onto it; a step braking after a jump behind the arm passes it as it must
            passed = (e >= 0.0 and q > target) or (e <= 0.0 and q < target)
            if s == e or (passed and abs(q - target) <= _SNAP_RAD * (1.0 + abs(target))):
                q = target
            out[i, j] = q
            s_prev = s


__all__ = ["ARM_MOTIONS", "BABBLING_MAX_ACCEL_RAD_S2", "BABBLING_MAX_SPEED_RAD_S",
           "DEFAULT_ARM_MOTION", "ArmMotion", "follow"]
