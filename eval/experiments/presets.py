"""Presets: the settings the paper leaves unstated, in one place, each value with its rationale.

The paper states its map sizes, its iterations, the learning rate and spread
of the hold phase and the Hebbian rate (:data:`som.PAPER_TRAINING`), but not
how fast the arm babbled, over which joint ranges, to which end values the
learning rate and spread anneal, or how noisy the marker was. A
:class:`Preset` names one choice of each of those; everything it does not
name stays at the configs' defaults.

- ``default``: the configs' defaults (:class:`babbling.strategies.RandomTargets`,
  :class:`babbling.ObservationConfig`, :data:`som.PAPER_TRAINING`, the body's
  babbling ranges), grounded in the robot's published facts; reproduce's
  numbers.
- ``paper-fit``: babbling and SOM settings fitted so that Table 1's
  quantization error matches the paper's. The fitted values are data, read
  from :data:`PAPER_FIT_FILE`, which ``nao-pointing sensitivity --fit``
  writes (:func:`eval.experiments.sensitivity.fit_paper`), with the fit's
  provenance (seeds, objective, bounds) beside them.
- ``detector-calibrated``: the observation model fitted to the rendered
  observer (OpenCV's ArUco on rendered frames): corner noise, outliers and
  the other :class:`babbling.ObservationConfig` fields of :attr:`Preset.observation`
  (gates, dropout, blur, lateral noise), read from :data:`CALIBRATED_FILE`,
  which ``nao-pointing calibrate-observer`` writes (docs/calibration.md).

Apply a preset to a run::

    preset = get_preset("paper-fit")
    strategy = preset.strategy(body)            # babble(..., strategy=strategy,
    config = preset.babbling_config()           #        config=config, body=body)
    model = train_pair(X, Y, size, training=preset.training())
"""

from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from babbling import BabblingConfig, ObservationConfig
from babbling.strategies import RandomTargets
from eval.errors import EvalInputError
from nao_kin.body import Body
from som import PAPER_TRAINING, TrainingConfig
from som.rules import ACTIVATIONS, HEBBIAN_RULES
from som.schedule import SCHEDULES

_TARGETS = RandomTargets()
_CAMERA = ObservationConfig()
_BABBLING = BabblingConfig()
#: The fitted values of ``paper-fit`` with their provenance (``sensitivity --fit`` writes it).
PAPER_FIT_FILE = Path(__file__).with_name("paper_fit.json")
#: The format of :data:`PAPER_FIT_FILE`.
PAPER_FIT_VERSION = 1
#: The fitted observation model of ``detector-calibrated`` (``calibrate-observer`` writes it).
CALIBRATED_FILE = Path(__file__).with_name("detector_calibrated.json")
#: The format of :data:`CALIBRATED_FILE`.
CALIBRATED_VERSION = 1
#: The preset's own observation fields: not in :attr:`Preset.observation`.
_OWN_OBSERVATION = ("corner_noise_px", "outlier_rate", "occlusion")

#: The numeric fields: (lower bound, upper bound) of a valid value.
BOUNDS: dict[str, tuple[float, float]] = {
    "max_speed_rad_s": (0.01, 7.0),
    "max_accel_rad_s2": (0.05, 100.0),
    "workspace_scale": (0.1, 3.0),
    "learning_rate_end": (1e-5, PAPER_TRAINING.learning_rate),
    "sigma_end": (1e-3, PAPER_TRAINING.sigma),
    "corner_noise_px": (0.0, 50.0),
    "outlier_rate": (0.0, 0.5),
}
#: The fields that name a choice: their valid values (som's own lists).
OPTIONS: dict[str, tuple[str, ...]] = {
    "schedule": tuple(SCHEDULES),
    "activation": tuple(sorted(ACTIVATIONS)),
    "hebbian_rule": tuple(HEBBIAN_RULES),
}
#: The on/off fields.
SWITCHES = ("standardize", "occlusion", "self_collision", "head_pitch_table")
#: The on/off fields of the body's geometry and motion: varied by ``nao-pointing realism``
#: (:mod:`eval.experiments.realism`), not by ``sensitivity``'s axes.
REALISM_FIELDS = ("occlusion", "self_collision", "head_pitch_table")
#: Every tunable field of a :class:`Preset`, in order.
FIELDS = (*BOUNDS, *OPTIONS, *SWITCHES)

#: Why the default of each field is what it is.
DEFAULT_RATIONALE: dict[str, str] = {
    "max_speed_rad_s": "RandomTargets' default: a moderate babble well under the Nao's "
                       "motor limits (about 7 rad/s); the paper gives no speed",
    "max_accel_rad_s2": "RandomTargets' default; the paper gives no acceleration",
    "workspace_scale": "1: the body's babbling ranges (nao_kin's spec: the arm in front of "
                       "the camera); the paper gives no ranges",
    "learning_rate_end": "som.PAPER_TRAINING: the paper anneals to an end value it does "
                         "not print",
    "sigma_end": "som.PAPER_TRAINING: the paper anneals to an end value it does not print",
    "corner_noise_px": "ObservationConfig's default: sub-pixel corner noise of a fiducial "
                       "tracker at the Nao camera's 640x480",
    "outlier_rate": "ObservationConfig's default, 0: the paper reports no gross "
                    "detection outliers and gives no rate",
    "schedule": "som.PAPER_TRAINING: the paper's hold-then-anneal schedule (the authors' "
                "library decays as 1/(1 + t/T))",
    "activation": "som.PAPER_TRAINING: the paper's printed 1/(1 + tanh d) (the authors' "
                  "library uses 1/(1 + 2 tanh |d|))",
    "hebbian_rule": "som.PAPER_TRAINING: the paper's positive rule on the winners (Oja's "
                    "rule is an option of the authors' library)",
    "standardize": "som.PAPER_TRAINING: off, the maps see raw metres and radians (the "
                   "authors' library standardizes; the paper does not say)",
    "occlusion": "ObservationConfig's default (docs/realism.md: chosen from the realism "
                 "study); the paper does not say whether the arm ever hid its marker",
    "self_collision": "BabblingConfig's default (docs/realism.md); the real robot's "
                      "arm-collision protection is on unless disabled",
    "head_pitch_table": "TrackingConfig's default (docs/realism.md); the real robot's "
                        "controller applies its anti-collision table",
}


@dataclass(frozen=True)
class Preset:
    """One choice of the unstated settings; validated on construction.

    Attributes
    ----------
    name : str
    max_speed_rad_s : float
        Babbling joint speed limit (:attr:`RandomTargets.max_speed_rad_s`), every joint.
    max_accel_rad_s2 : float
        Babbling joint acceleration limit, every joint.
    workspace_scale : float
        The body's babbling ranges scaled about their centres by this
        factor, clipped to the joint limits (1: the body's ranges).
    learning_rate_end, sigma_end : float
        The SOMs' annealing end values (:class:`som.TrainingConfig`).
    corner_noise_px : float
        Marker corner noise (:attr:`babbling.ObservationConfig.corner_noise_px`).
    outlier_rate : float
        Share of detections that are gross outliers
        (:attr:`babbling.ObservationConfig.outlier_rate`).
    schedule, activation, hebbian_rule : str
        The SOMs' schedule, the units' activation and the links' rule
        (:class:`som.TrainingConfig`; valid values :data:`OPTIONS`).
    standardize : bool
        Standard-score normalisation of both maps' inputs
        (:attr:`som.TrainingConfig.standardize`).
    occlusion : bool
        The body's collision geometry hides the marker
        (:attr:`babbling.ObservationConfig.occlusion`).
    self_collision : bool
        The arm-collision protection of the babbling
        (:attr:`babbling.BabblingConfig.self_collision`).
    head_pitch_table : bool
        The head's yaw-dependent pitch range in tracking
        (:attr:`babbling.TrackingConfig.yaw_dependent_pitch`).

    observation : tuple of (str, float)
        Other :class:`babbling.ObservationConfig` fields and their values
        (gates, dropout, blur, lateral noise, outlier scale), applied by
        :meth:`babbling_config`; empty (the defaults) but in
        ``detector-calibrated``. Not a tunable field of :data:`FIELDS`.
    rationale : dict
        Why each value is what it is (field name -> text).
    provenance : dict or None
        Where fitted values come from (the fit's seeds, objective, bounds, result).
    """

    name: str
    max_speed_rad_s: float = float(_TARGETS.max_speed_rad_s)
    max_accel_rad_s2: float = float(_TARGETS.max_accel_rad_s2)
    workspace_scale: float = 1.0
    learning_rate_end: float = PAPER_TRAINING.learning_rate_end
    sigma_end: float = PAPER_TRAINING.sigma_end
    corner_noise_px: float = _CAMERA.corner_noise_px
    outlier_rate: float = _CAMERA.outlier_rate
    schedule: str = PAPER_TRAINING.schedule
    activation: str = PAPER_TRAINING.activation
    hebbian_rule: str = PAPER_TRAINING.hebbian_rule
    standardize: bool = PAPER_TRAINING.standardize
    occlusion: bool = _CAMERA.occlusion
    self_collision: bool = _BABBLING.self_collision.enabled
    head_pitch_table: bool = _BABBLING.tracking.yaw_dependent_pitch
    observation: tuple = ()
    rationale: dict = field(default_factory=lambda: dict(DEFAULT_RATIONALE), compare=False)
    provenance: dict | None = field(default=None, compare=False)

    def __post_init__(self) -> None:
        for name in SWITCHES:
            if not isinstance(getattr(self, name), bool):
                raise EvalInputError(f"preset {self.name!r}: {name} must be true or false, "
                                     f"got {getattr(self, name)!r}")
        for name, valid in OPTIONS.items():
            if getattr(self, name) not in valid:
                raise EvalInputError(f"preset {self.name!r}: {name} must be one of "
                                     f"{list(valid)}, got {getattr(self, name)!r}")
        for name, (low, high) in BOUNDS.items():
            value = getattr(self, name)
            if (isinstance(value, bool) or not isinstance(value, (int, float))
                    or not math.isfinite(value) or not low <= value <= high):
                raise EvalInputError(f"preset {self.name!r}: {name} must be a number in "
                                     f"[{low:g}, {high:g}], got {value!r}")
            object.__setattr__(self, name, float(value))
        self._check_observation()

    def _check_observation(self) -> None:
        from babbling.errors import BabblingError

        pairs = tuple(sorted((str(k), v) for k, v in dict(self.observation).items()))
        own = sorted(set(dict(pairs)) & set(_OWN_OBSERVATION))
        if own:
            raise EvalInputError(f"preset {self.name!r}: observation must not set {own} "
                                 "(fields of the preset itself)")
        try:
            _CAMERA.replace(**dict(pairs))
        except (BabblingError, TypeError) as exc:
            raise EvalInputError(f"preset {self.name!r}: bad observation field: {exc}") from None
        object.__setattr__(self, "observation", pairs)

    def values(self) -> dict:
        """The tunable fields by name (:data:`FIELDS`), plain values."""
        return {name: getattr(self, name) for name in FIELDS}

    def replace(self, **changes: object) -> Preset:
        """A copy with some tunable fields changed (validated); named ``NAME+changed``."""
        unknown = sorted(set(changes) - set(FIELDS))
        if unknown:
            raise EvalInputError(f"unknown preset field(s) {unknown}; valid: {list(FIELDS)}")
        return dataclasses.replace(self, **changes)

    def ranges_rad(self, body: Body) -> tuple[tuple[float, float], ...] | None:
        """The babbling ranges: the body's scaled about their centres, clipped to the limits.

        None at scale 1 (the body's own ranges, exactly as the default babbling uses).
        """
        if self.workspace_scale == 1.0:
            return None
        r = np.asarray(body.babbling_ranges_rad, dtype=float)
        centre, half = r.mean(axis=1), 0.5 * (r[:, 1] - r[:, 0]) * self.workspace_scale
        low = np.maximum(centre - half, body.arm_lower)
        high = np.minimum(centre + half, body.arm_upper)
        return tuple((float(a), float(b)) for a, b in zip(low, high, strict=True))

    def strategy(self, body: Body) -> RandomTargets:
        """The paper's babbling strategy with this preset's speed, acceleration and ranges."""
        return _TARGETS.replace(max_speed_rad_s=self.max_speed_rad_s,
                                max_accel_rad_s2=self.max_accel_rad_s2,
                                ranges_rad=self.ranges_rad(body))

    def babbling_config(self) -> BabblingConfig:
        """The session's config: the defaults with this preset's marker noise, outliers and
        realism switches (occlusion, self-collision, head pitch table)."""
        default = _BABBLING
        return default.replace(
            observation=default.observation.replace(
                corner_noise_px=self.corner_noise_px, outlier_rate=self.outlier_rate,
                occlusion=self.occlusion, **dict(self.observation)),
            tracking=default.tracking.replace(yaw_dependent_pitch=self.head_pitch_table),
            self_collision=default.self_collision.replace(enabled=self.self_collision))

    def training(self, n_iterations: int = PAPER_TRAINING.n_iterations) -> TrainingConfig:
        """The paper's training settings with this preset's SOM fields (end values, rules)."""
        return dataclasses.replace(
            PAPER_TRAINING, n_iterations=n_iterations, learning_rate_end=self.learning_rate_end,
            sigma_end=self.sigma_end, schedule=self.schedule, activation=self.activation,
            hebbian_rule=self.hebbian_rule, standardize=self.standardize)

    def to_dict(self) -> dict:
        """Name, values, rationale and provenance (for JSON)."""
        return {"name": self.name, "values": self.values(),
                "observation": dict(self.observation), "rationale": dict(self.rationale),
                "provenance": self.provenance}


DEFAULT = Preset("default")


def _read_json(path: Path, what: str, command: str) -> object:
    """The JSON of a fitted preset's file; a missing or unreadable one says what to run."""
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise EvalInputError(f"the {what} values {str(path)!r} do not exist; run "
                             f"`nao-pointing {command}`") from None
    except (OSError, ValueError) as exc:
        raise EvalInputError(f"cannot read the {what} values {str(path)!r}: {exc}") from None


def read_fit(path: str | Path = PAPER_FIT_FILE) -> dict:
    """The fit file's content: ``{"version", "values", "rationale", "provenance"}``.

    Raises
    ------
    EvalInputError
        If the file is missing, not JSON, or not of :data:`PAPER_FIT_VERSION`;
        the message says to run ``nao-pointing sensitivity --fit``.
    """
    path = Path(path)
    data = _read_json(path, "paper-fit", "sensitivity --fit")
    if not isinstance(data, dict) or data.get("version") != PAPER_FIT_VERSION \
            or not isinstance(data.get("values"), dict):
        raise EvalInputError(f"{str(path)!r} is not a paper-fit file of version "
                             f"{PAPER_FIT_VERSION}; rerun `nao-pointing sensitivity --fit`")
    return data


def fitted_preset(path: str | Path = PAPER_FIT_FILE) -> Preset:
    """``paper-fit``: the default with the fitted values of ``path``.

    Raises
    ------
    EvalInputError
        If the file is unusable (:func:`read_fit`) or names unknown fields or bad values.
    """
    return _from_file(read_fit(path), path, "paper-fit")


def _from_file(data: dict, path: str | Path, name: str, **extra: object) -> Preset:
    """The default with a file's ``values``, ``rationale`` and ``provenance`` (and ``extra``)."""
    rationale = dict(DEFAULT_RATIONALE)
    rationale.update({k: str(v) for k, v in dict(data.get("rationale") or {}).items()})
    try:
        preset = DEFAULT.replace(**data["values"])
    except TypeError as exc:
        raise EvalInputError(f"{str(path)!r}: {exc}") from None
    return dataclasses.replace(preset, name=name, rationale=rationale,
                               provenance=data.get("provenance"), **extra)


def calibrated_preset(path: str | Path = CALIBRATED_FILE) -> Preset:
    """``detector-calibrated``: the default with the observation model fitted to ArUco.

    ``path`` is a file of ``nao-pointing calibrate-observer`` (version
    :data:`CALIBRATED_VERSION`): ``values`` (the preset's own fields),
    ``observation`` (other ObservationConfig fields), ``rationale``, ``provenance``.

    Raises
    ------
    EvalInputError
        If the file is missing, unreadable, of another version, or holds bad values.
    """
    path = Path(path)
    data = _read_json(path, "detector-calibrated", "calibrate-observer")
    if not isinstance(data, dict) or data.get("version") != CALIBRATED_VERSION \
            or not isinstance(data.get("values"), dict) \
            or not isinstance(data.get("observation"), dict):
        raise EvalInputError(f"{str(path)!r} is not a detector-calibrated file of version "
                             f"{CALIBRATED_VERSION}; rerun `nao-pointing calibrate-observer`")
    return _from_file(data, path, "detector-calibrated",
                      observation=tuple(data["observation"].items()))


_PRESETS = {"default": lambda: DEFAULT, "paper-fit": fitted_preset,
            "detector-calibrated": calibrated_preset}


def preset_names() -> tuple[str, ...]:
    """The preset names, ``default`` first."""
    return tuple(_PRESETS)


def get_preset(name: str) -> Preset:
    """The preset called ``name`` (:func:`preset_names`).

    Raises
    ------
    EvalInputError
        On an unknown name (listing the valid ones), or if a fitted preset's file is unusable.
    """
    if name not in _PRESETS:
        raise EvalInputError(f"unknown preset {name!r}; choose one of {list(preset_names())}")
    return _PRESETS[name]()


__all__ = ["BOUNDS", "CALIBRATED_FILE", "CALIBRATED_VERSION", "DEFAULT", "DEFAULT_RATIONALE",
           "FIELDS", "OPTIONS", "PAPER_FIT_FILE", "PAPER_FIT_VERSION", "REALISM_FIELDS",
           "SWITCHES", "Preset", "calibrated_preset", "fitted_preset", "get_preset",
           "preset_names", "read_fit"]
