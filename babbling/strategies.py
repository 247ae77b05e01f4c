"""Motor babbling strategies: how the commanded arm posture evolves, frame by frame.

A strategy is a frozen configuration dataclass (a :class:`StrategyConfig`)
whose :meth:`~StrategyConfig.trajectory` turns a number of frames, the frame
rate, a ``numpy.random.Generator`` and the body into the commanded postures
``(n_frames, body.n_arm)`` (rad, in ``body.arm_joints`` order). A strategy
holds no body: ``ranges_rad=None`` means the body's babbling ranges
(``body.babbling_ranges_rad``), a single number in a per-joint field means the
same for every joint, and :meth:`~StrategyConfig.bind` resolves both for one
body, checking every value against its joints and limits (the bound strategy
is what a dataset stores). Strategies are looked up by name in a small
registry, so that new ones plug in with :func:`register_strategy` and are then
usable everywhere a name is accepted (``babble(strategy=...)``,
``nao-pointing babble --strategy``, dataset files).

Built in:

``random_targets`` (the paper's)
    For each joint a random target angle within a sub-range of its limits;
    the joints move there under per-joint speed and acceleration limits and a
    new target is drawn when the old one is reached. Consecutive frames are
    correlated, so the first minutes cover only part of the workspace.
``uniform``
    Independent postures, uniform in the ranges: the control without time
    correlation (as if each frame were taken at rest; no motion blur).
``random_walk``
    Smooth random walk: velocities follow an Ornstein-Uhlenbeck process,
    clipped to the speed limits, reflected at the range bounds.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from babbling import _motion
from babbling._validate import (
    check_bool,
    check_float,
    check_per_joint,
    check_posture,
    check_ranges,
    per_joint_for_body,
    posture_for_body,
    ranges_for_body,
)
from babbling.config import Config
from babbling.errors import ConfigError
from nao_kin.body import Body

_REGISTRY: dict[str, type[StrategyConfig]] = {}


class StrategyConfig(Config):
    """Base of the strategy configurations.

    Subclasses are frozen dataclasses with a class attribute ``name`` (the
    registry key) and ``continuous`` (False when consecutive frames are not
    a continuous motion, which switches off motion blur), and implement
    :meth:`trajectory`. The body-dependent fields they may have are handled
    by :meth:`bind`: ``ranges_rad`` (None: the body's), ``start_rad`` and the
    per-joint fields named in ``per_joint`` (a number or one per joint).
    """

    name: ClassVar[str] = ""
    continuous: ClassVar[bool] = True
    #: Fields holding one number per arm joint (or one for all), with their upper bound.
    per_joint: ClassVar[dict[str, float]] = {}

    def trajectory(self, n_frames: int, frame_rate_hz: float, rng: np.random.Generator,
                   body: Body) -> np.ndarray:
        """Commanded arm postures.

        Parameters
        ----------
        n_frames : int
        frame_rate_hz : float
        rng : numpy.random.Generator
            The only source of randomness.
        body : nao_kin.body.Body
            The body whose arm babbles.

        Returns
        -------
        ndarray, shape (n_frames, body.n_arm), rad, within the arm's joint limits
        """
        raise NotImplementedError

    def trajectory_free(self, n_frames: int, frame_rate_hz: float, rng: np.random.Generator,
                        body: Body, guard: object) -> tuple[np.ndarray, int]:
        """Commanded arm postures kept clear of self-collision, and how many draws were skipped.

        Takes :meth:`trajectory`'s arguments and a
        :class:`~babbling._selfcollision.PathGuard`. Strategies that cannot
        keep their motion clear raise :class:`ConfigError` (the default).
        """
        raise ConfigError(f"strategy {self.name!r} does not support self_collision yet; "
                          f"use random_targets (synchronized), uniform or goal, or switch "
                          f"self_collision off")

    def bind(self, body: Body) -> StrategyConfig:
        """This strategy for ``body``: ranges and per-joint values resolved and checked.

        Raises
        ------
        ConfigError
            Naming the body, the field and the joint that do not fit.
        """
        changes = {}
        joints = body.arm_joints
        if hasattr(self, "ranges_rad"):
            ranges = self.ranges_rad
            if ranges is None:
                ranges = tuple(tuple(float(v) for v in r) for r in body.babbling_ranges_rad)
                changes["ranges_rad"] = ranges
            ranges_for_body(ranges, "ranges_rad", joints, body.arm_lower, body.arm_upper,
                            body.name)
        for name in self.per_joint:
            value = getattr(self, name)
            if value is not None:
                full = per_joint_for_body(value, name, joints, body.name)
                if full != value:
                    changes[name] = full
        if getattr(self, "start_rad", None) is not None:
            low, high = zip(*changes.get("ranges_rad", self.ranges_rad), strict=True)
            posture_for_body(self.start_rad, "start_rad", joints, low, high, body.name,
                             bounds="ranges_rad")
        return self.replace(**changes) if changes else self

    def check_common(self) -> None:
        """Check and canonicalize ``ranges_rad``, ``start_rad`` and the :attr:`per_joint` fields.

        Call it from ``__post_init__``; fields a strategy does not have are skipped.
        """
        if getattr(self, "ranges_rad", None) is not None:
            self._set("ranges_rad", check_ranges(self.ranges_rad, "ranges_rad"))
        for name in self.per_joint:
            if getattr(self, name) is not None:
                self._set(name, check_per_joint(getattr(self, name), name, 0,
                                                self.per_joint[name]))
        if getattr(self, "start_rad", None) is not None:
            self._set("start_rad", check_posture(self.start_rad, "start_rad"))

    @property
    def low(self) -> np.ndarray:
        """Lower ends of the ranges, shape (n_arm,), rad (of a bound strategy)."""
        return np.array([r[0] for r in self._ranges()])

    @property
    def high(self) -> np.ndarray:
        """Upper ends of the ranges, shape (n_arm,), rad (of a bound strategy)."""
        return np.array([r[1] for r in self._ranges()])

    def _ranges(self) -> tuple[tuple[float, float], ...]:
        if self.ranges_rad is None:
            raise ConfigError(f"strategy {self.name!r} has ranges_rad=None (the body's ranges): "
                              "bind it to a body first, strategy.bind(body)")
        return self.ranges_rad

    def _start(self, start: tuple[float, ...] | None) -> np.ndarray:
        return 0.5 * (self.low + self.high) if start is None else np.array(start)


def check_start_free(guard: object, start: np.ndarray) -> None:
    """Raise :class:`ConfigError` if ``start`` (n_arm,), rad, is within ``guard``'s margin."""
    if not guard.postures_free(np.asarray(start, dtype=np.float64)[None])[0]:
        raise ConfigError(f"the start posture {tuple(float(v) for v in start)} is within the "
                          f"self-collision margin; give start_rad clear of the body")


def register_strategy(cls: type[StrategyConfig]) -> type[StrategyConfig]:
    """Class decorator: make a :class:`StrategyConfig` subclass available by its ``name``.

    Raises
    ------
    ConfigError
        If ``cls`` is not a StrategyConfig with a non-empty ``name``, or the
        name is taken by another class.
    """
    if not (isinstance(cls, type) and issubclass(cls, StrategyConfig) and cls.name):
        raise ConfigError(f"{cls!r} must subclass StrategyConfig and set a class attribute name")
    other = _REGISTRY.get(cls.name)
    if other is not None and other.__qualname__ != cls.__qualname__:
        raise ConfigError(f"strategy name {cls.name!r} is already registered by {other!r}")
    _REGISTRY[cls.name] = cls
    return cls


#: The package's strategies defined in modules of their own, which register them when
#: imported: imported here when a name is asked for (``import babbling`` defers them).
_BUILT_IN_MODULES = ("babbling.goal",)


def _load_built_ins() -> None:
    import importlib

    for module in _BUILT_IN_MODULES:
        importlib.import_module(module)


def strategy_names() -> list[str]:
    """The registered strategy names, sorted (the package's own always among them)."""
    _load_built_ins()
    return sorted(_REGISTRY)


def get_strategy(strategy: str | StrategyConfig, **params: object) -> StrategyConfig:
    """A strategy configuration from a name (with parameters) or an instance.

    Raises
    ------
    ConfigError
        On an unknown name (listing the known ones), bad parameters, or
        parameters given together with an instance.
    """
    if isinstance(strategy, StrategyConfig):
        if params:
            raise ConfigError("pass parameters with a strategy name, not with a configuration")
        return strategy
    if isinstance(strategy, str) and strategy not in _REGISTRY:
        _load_built_ins()
    if not isinstance(strategy, str) or strategy not in _REGISTRY:
        raise ConfigError(f"unknown strategy {strategy!r}; choose one of {strategy_names()}")
    return _REGISTRY[strategy].from_dict(params)


def strategy_to_dict(strategy: StrategyConfig) -> dict:
    """``{"name": ..., "params": {...}}``, the stored form of a strategy."""
    return {"name": strategy.name, "params": strategy.to_dict()}


def strategy_from_dict(d: Mapping) -> StrategyConfig:
    """Inverse of :func:`strategy_to_dict`."""
    if not isinstance(d, Mapping) or set(d) != {"name", "params"}:
        raise ConfigError(f"a stored strategy is {{'name': ..., 'params': {{...}}}}, got {d!r}")
    return get_strategy(d["name"], **d["params"])


@register_strategy
@dataclass(frozen=True)
class RandomTargets(StrategyConfig):
    """The paper's babbling: random joint targets reached under speed/acceleration limits.

    Attributes
    ----------
    ranges_rad : n_arm (low, high) pairs, rad, or None
        Targets are uniform in these sub-ranges of the joint limits; None: the
        body's babbling ranges.
    max_speed_rad_s : float or n_arm floats
        Per-joint speed limits (the Nao's motors allow about 7-8 rad/s).
    max_accel_rad_s2 : float, n_arm floats, or None
        Per-joint acceleration limits; None moves at full speed at once.
    synchronized : bool
        True: one posture target for all joints, which start and arrive
        together (the slowest joint sets the pace). False: each joint has its
        own target and draws a new one when it arrives.
    dwell_s : float
        Rest at each reached target before the next one (>= 0).
    start_rad : n_arm floats or None
        Initial posture; None starts in the middle of the ranges.
    """

    name: ClassVar[str] = "random_targets"
    per_joint: ClassVar[dict[str, float]] = {"max_speed_rad_s": 100.0,
                                             "max_accel_rad_s2": 1e4}

    ranges_rad: tuple[tuple[float, float], ...] | None = None
    max_speed_rad_s: float | tuple[float, ...] = 0.5
    max_accel_rad_s2: float | tuple[float, ...] | None = 2.0
    synchronized: bool = True
    dwell_s: float = 0.0
    start_rad: tuple[float, ...] | None = None

    #: Targets are drawn in blocks of this many (fixed, so draws do not depend on n_frames).
    _BLOCK: ClassVar[int] = 256

    def __post_init__(self) -> None:
        self.check_common()
        self._set("synchronized", check_bool(self.synchronized, "synchronized"))
        self._set("dwell_s", check_float(self.dwell_s, "dwell_s", 0, 3600, low_open=False))

    def trajectory(self, n_frames, frame_rate_hz, rng, body):
        s = self.bind(body)
        k_arm = body.n_arm
        t_s = np.arange(n_frames) / frame_rate_hz
        v = np.array(s.max_speed_rad_s)
        a = None if s.max_accel_rad_s2 is None else np.array(s.max_accel_rad_s2)
        waypoints = s._start(s.start_rad)[None, :]
        tracks = [slice(None)] if s.synchronized else [slice(k, k + 1) for k in range(k_arm)]
        need = t_s[-1]
        out = np.empty((n_frames, k_arm))
        while True:
            block = rng.uniform(s.low, s.high, (s._BLOCK, k_arm))
            waypoints = np.concatenate([waypoints, block])
            profiles = [_motion.segment_profiles(waypoints[:, k], v[k], a if a is None else a[k])
                        for k in tracks]
            if all(np.sum(T + s.dwell_s) > need for _, _, T in profiles):
                break
        for k, (V, A, T) in zip(tracks, profiles, strict=True):
            out[:, k] = _motion.sample_segments(waypoints[:, k], V, A, T, s.dwell_s, t_s)
        return out

    #: Candidate targets checked per call of the guard.
    _WINDOW: ClassVar[int] = 32

    def trajectory_free(self, n_frames, frame_rate_hz, rng, body, guard):
        """Targets whose straight path comes within the margin are skipped (the next drawn).

        Deterministic by ``rng``: the same draws as :meth:`trajectory`, some of them
        skipped. The count returned is of the skipped targets the session reached.
        """
        s = self.bind(body)
        if not s.synchronized:
            raise ConfigError("self_collision needs random_targets with synchronized=True: "
                              "with synchronized=False each joint runs to its own targets, "
                              "so a path between posture targets is not one straight segment "
                              "that could be checked and skipped (not supported yet)")
        t_s = np.arange(n_frames) / frame_rate_hz
        v = np.array(s.max_speed_rad_s)
        a = None if s.max_accel_rad_s2 is None else np.array(s.max_accel_rad_s2)
        start = s._start(s.start_rad)
        check_start_free(guard, start)
        accepted, skipped_at = [start], []
        while True:
            block = rng.uniform(s.low, s.high, (s._BLOCK, body.n_arm))
            j = 0
            while j < len(block):
                cand = block[j:j + s._WINDOW]
                free = guard.segments_free(np.vstack([accepted[-1][None], cand]))
                f = int(np.argmin(free)) if not free.all() else len(cand)
                accepted.extend(cand[:f])
                if f < len(cand):
                    skipped_at.append(len(accepted) - 1)  # the segment from this waypoint
                    f += 1
                j += f
            waypoints = np.array(accepted)
            V, A, T = _motion.segment_profiles(waypoints, v, a)
            if np.sum(T + s.dwell_s) > t_s[-1]:
                break
        starts = np.cumsum(T + s.dwell_s)
        last = int(np.searchsorted(starts, t_s[-1], side="right"))  # the last segment used
        out = _motion.sample_segments(waypoints, V, A, T, s.dwell_s, t_s)
        return out, int(np.sum(np.array(skipped_at, dtype=np.int64) <= last))


# The two controls without targets live in their own module; imported here (after the
# registry and the base class exist) so that every built-in name resolves at once.
from babbling.strategy_controls import RandomWalk, Uniform  # noqa: E402

__all__ = [
    "RandomTargets",
    "RandomWalk",
    "StrategyConfig",
    "Uniform",
    "check_start_free",
    "get_strategy",
    "register_strategy",
    "strategy_from_dict",
    "strategy_names",
    "strategy_to_dict",
]
