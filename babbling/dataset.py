"""The babbling dataset: every frame of a session, and the training pairs ``X``, ``Y``.

``X`` are the camera's estimates of the marker position (the body's base
frame, m) in the frames where the marker was detected, in time order; ``Y``
the arm joints *measured* by the encoders in the same frames (rad, in the
body's arm-joint order), which is what the robot logs beside each detection
(the commanded angles lag the arm and are kept per frame for reference, but
never used as ``Y``). A dataset carries its body's names (:class:`BodyLayout`),
never the body itself: it loads without one, and whoever needs the body gets
it from the registry by name (``nao_kin.bodies.get_body(dataset.body_name)``).

Files: :meth:`BabblingDataset.save` and :meth:`BabblingDataset.load` go
through :mod:`babbling.schema`; real logs come in through
:meth:`BabblingDataset.from_arrays` and :meth:`BabblingDataset.from_csv`
(:mod:`babbling.logs`). Neither module imports this one.
"""

from __future__ import annotations

import hashlib
import json
import math
import numbers
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from babbling import logs, schema
from babbling._validate import check_float
from babbling.config import BabblingConfig
from babbling.detector_fields import DetectorFields
from babbling.errors import BabblingError, CorruptFileError, DataError
from babbling.frames import DETECTED_COLUMN, NAO_LAYOUT, BodyLayout, Frames
from babbling.observation import FrameStatus
from babbling.strategies import StrategyConfig, strategy_from_dict, strategy_to_dict
from babbling.workspace import bounding_box, occupied_voxels

#: Where a dataset came from.
SOURCES = ("synthetic", "real")


@dataclass(frozen=True)
class DatasetSummary:
    """The figures ``nao-pointing babble`` prints.

    Attributes
    ----------
    n_frames, n_detections : int
    detection_rate : float
        Detections per frame.
    duration_s : float
    bbox_min_m, bbox_max_m : tuple of 3 floats
        Bounding box of ``X`` (NaN without detections).
    n_voxels_1cm : int
        Occupied 1 cm voxels of ``X``.
    status_counts : dict
        Frames per :class:`~babbling.observation.FrameStatus` name.
    """

    n_frames: int
    n_detections: int
    detection_rate: float
    duration_s: float
    bbox_min_m: tuple[float, float, float]
    bbox_max_m: tuple[float, float, float]
    n_voxels_1cm: int
    status_counts: dict = field(default_factory=dict)
    self_collision_skipped: int | None = None


@dataclass(frozen=True, eq=False, repr=False)
class BabblingDataset:
    """Every frame of a babbling session (synthetic or a robot's log) and its training pairs.

    Make one with :func:`babbling.babble`, :meth:`from_arrays`,
    :meth:`from_csv` or :meth:`load`.

    Attributes
    ----------
    frames : Frames
        One record per camera frame, detected or not.
    layout : BodyLayout
        The body's names (registry name, arm joints, head joints); the Nao's
        by default.
    config : BabblingConfig or None
        The session's configuration (None for a real log).
    strategy : StrategyConfig or None
        The babbling strategy (None for a real log).
    seed : int or None
        The seed it was generated with (None for a real log).
    minutes : float or None
        The requested duration.
    source : {"synthetic", "real"}
    self_collision_skipped : int or None
        Targets (or postures) the arm-collision protection skipped in the
        session (:class:`~babbling.config.SelfCollisionConfig`); None when it
        was off.
    detector : DetectorFields or None
        The fiducial detector's corners and reprojection error per frame, for a
        session watched by the rendered observer (:mod:`babbling.render`);
        None otherwise. Saved as the ``det_*`` columns.
    """

    frames: Frames
    config: BabblingConfig | None = None
    strategy: StrategyConfig | None = None
    seed: int | None = None
    minutes: float | None = None
    source: str = "synthetic"
    layout: BodyLayout = NAO_LAYOUT
    self_collision_skipped: int | None = None
    detector: DetectorFields | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.frames, Frames):
            raise DataError(f"frames must be Frames, got {type(self.frames).__name__}")
        if not isinstance(self.layout, BodyLayout):
            raise DataError(f"layout must be a BodyLayout, got {self.layout!r}")
        self.frames.check_layout(self.layout)
        if self.source not in SOURCES:
            raise DataError(f"source must be one of {SOURCES}, got {self.source!r}")
        if self.config is not None and not isinstance(self.config, BabblingConfig):
            raise DataError(f"config must be a BabblingConfig or None, got {self.config!r}")
        if self.strategy is not None and not isinstance(self.strategy, StrategyConfig):
            raise DataError(f"strategy must be a StrategyConfig or None, got {self.strategy!r}")
        if self.seed is not None and (
            isinstance(self.seed, bool) or not isinstance(self.seed, numbers.Integral)
        ):
            raise DataError(f"seed must be an int or None, got {self.seed!r}")
        if self.detector is not None and (not isinstance(self.detector, DetectorFields)
                                          or len(self.detector) != self.frames.n):
            raise DataError(f"detector must be DetectorFields of {self.frames.n} frames or "
                            f"None, got {self.detector!r}")
        det = self.frames.detected
        X = np.compress(det, self.frames.marker_est_m, axis=0)  # faster than [det] on 2-D
        Y = np.compress(det, self.frames.arm_meas_rad, axis=0)
        if not (np.isfinite(X).all() and np.isfinite(Y).all()):
            raise DataError("detected frames must have finite marker estimates and joints")
        if self.frames.n > 1 and not (np.diff(self.frames.t_s) > 0).all():
            raise DataError("frames must be in time order: t_s must increase strictly")
        X.flags.writeable = False
        Y.flags.writeable = False
        object.__setattr__(self, "_X", X)
        object.__setattr__(self, "_Y", Y)

    def __repr__(self) -> str:
        name = None if self.strategy is None else self.strategy.name
        return (
            f"BabblingDataset(body={self.body_name!r}, source={self.source!r}, "
            f"strategy={name!r}, seed={self.seed}, n_frames={self.n_frames}, "
            f"n_detections={self.n_detections})"
        )

    # ----------------------------------------------------------------- body
    @property
    def body_name(self) -> str:
        """The body's registry name (``nao_kin.bodies.get_body(body_name)``)."""
        return self.layout.name

    @property
    def arm_joints(self) -> tuple[str, ...]:
        """The arm joints, in the order of ``Y``'s columns."""
        return self.layout.arm_joints

    @property
    def head_joints(self) -> tuple[str, ...]:
        """The head joints (pan, tilt; empty for a fixed camera)."""
        return self.layout.head_joints

    # ----------------------------------------------------------------- data
    @property
    def X(self) -> np.ndarray:
        """Estimated marker positions of the detected frames, shape (n, 3), m, base frame."""
        return self._X

    @property
    def Y(self) -> np.ndarray:
        """Measured arm joints of the same frames, shape (n, n_arm), rad (:attr:`arm_joints`)."""
        return self._Y

    @property
    def outliers(self) -> np.ndarray:
        """Which rows of ``X`` are gross outliers (wrong detections), bool, shape (n,).

        All False unless ``ObservationConfig.outlier_rate`` was above 0.
        """
        return self.frames.outlier[self.frames.detected]

    @property
    def t_s(self) -> np.ndarray:
        """Times of the detections, shape (n,), s."""
        return self.frames.t_s[self.frames.detected]

    @property
    def n_frames(self) -> int:
        """Number of frames (detected or not)."""
        return self.frames.n

    @property
    def n_detections(self) -> int:
        """Number of detections: the rows of ``X`` and ``Y``."""
        return self._X.shape[0]

    @property
    def detection_rate(self) -> float:
        """Detections per frame, in [0, 1] (NaN for an empty dataset)."""
        return self.n_detections / self.n_frames if self.n_frames else math.nan

    @property
    def duration_s(self) -> float:
        """Time spanned by the frames, one frame period included (s)."""
        t = self.frames.t_s
        if t.shape[0] < 2:
            return 0.0
        return float(t[-1] - t[0] + np.median(np.diff(t)))

    def first_fraction(self, fraction: float) -> BabblingDataset:
        """The session up to its first ``fraction`` of detections, in time order.

        The paper trains on "the first 1% / 10% of the babbling data": the
        result holds the first ``round(fraction * n_detections)`` detections
        (at least one) and every frame up to the last of them.

        Raises
        ------
        DataError
            If ``fraction`` is not in (0, 1] or there are no detections.
        """
        check_float(fraction, "fraction", 0, 1, error=DataError)
        if self.n_detections == 0:
            raise DataError("the dataset has no detections to take a fraction of")
        keep = max(1, int(round(fraction * self.n_detections)))
        last = np.flatnonzero(self.frames.detected)[keep - 1]
        return BabblingDataset(
            self.frames.take(slice(0, last + 1)), config=self.config, strategy=self.strategy,
            seed=self.seed, minutes=self.minutes, source=self.source, layout=self.layout,
            detector=None if self.detector is None else self.detector.take(slice(0, last + 1)),
        )

    def summary(self, voxel_m: float = 0.01) -> DatasetSummary:
        """Frames, detections, rate, workspace box and occupied voxels of ``X``."""
        lo, hi = bounding_box(self._X)
        codes, counts = np.unique(self.frames.status, return_counts=True)
        return DatasetSummary(
            n_frames=self.n_frames,
            n_detections=self.n_detections,
            detection_rate=self.detection_rate,
            duration_s=self.duration_s,
            bbox_min_m=tuple(float(v) for v in lo),
            bbox_max_m=tuple(float(v) for v in hi),
            n_voxels_1cm=occupied_voxels(self._X, voxel_m),
            status_counts={FrameStatus(int(c)).name: int(k) for c, k in
                           zip(codes, counts, strict=True)},
            self_collision_skipped=self.self_collision_skipped,
        )

    # ------------------------------------------------------------- metadata
    def metadata(self) -> dict:
        """The provenance stored with the data: source, seed, minutes, config, strategy, body.

        ``body`` is ``{"name": ..., "arm_joints": [...], "head_joints": [...]}``.
        """
        return {
            "source": self.source,
            "seed": self.seed,
            "minutes": self.minutes,
            "config": None if self.config is None else self.config.to_dict(),
            "strategy": None if self.strategy is None else strategy_to_dict(self.strategy),
            "body": self.layout.to_dict(),
        }

    def fingerprint(self) -> str:
        """SHA-256 (hex) of every frame's bytes and the metadata: equal iff bit-identical.

        The body's names enter the hash unless they are the Nao's, so that a
        Nao dataset keeps the fingerprint it had under schema 1; so do
        configuration fields added later unless they differ from their defaults
        (:meth:`~babbling.config.Config.fingerprint_dict`), and the detector's
        fields when there are any.
        """
        meta = self.metadata()
        body = meta.pop("body")
        if self.config is not None:
            meta["config"] = self.config.fingerprint_dict()
        h = hashlib.sha256(self.frames.digest().encode())
        h.update(json.dumps(meta, sort_keys=True).encode())
        if self.layout != NAO_LAYOUT:
            h.update(json.dumps(body, sort_keys=True).encode())
        if self.detector is not None:
            for column in self.detector.columns().values():
                h.update(column.tobytes())
        return h.hexdigest()

    # ------------------------------------------------------------------ I/O
    def columns(self) -> dict[str, np.ndarray]:
        """The flat per-frame columns, named from the body's joints (as in the file)."""
        columns = self.frames.columns(self.layout)
        if self.detector is not None:
            columns.update(self.detector.columns())
        return columns

    def save(self, path: str | Path) -> Path:
        """Write to Parquet atomically (the format: :mod:`babbling.schema`); returns the path.

        Raises
        ------
        DatasetFileError
            If the folder does not exist or cannot be written.
        """
        return schema.write(path, self.columns(), self.layout,
                            {**self.metadata(),
                             "self_collision_skipped": self.self_collision_skipped})

    @classmethod
    def load(cls, path: str | Path) -> BabblingDataset:
        """Read a file written by :meth:`save` (any schema version this package reads).

        No body object is needed: the file names its body and joints.

        Raises
        ------
        DatasetFileError
            If the file does not exist.
        CorruptFileError
            If it is truncated or damaged, or its data do not decode or validate.
        ForeignFileError
            If it is Parquet but not ours (metadata or columns missing).
        SchemaVersionError
            If it was written with a schema version this package does not read.
        """
        columns, meta = schema.read(path)
        try:
            frames = Frames.from_columns(columns, meta["layout"])
            if not np.array_equal(columns[DETECTED_COLUMN], frames.detected):
                raise DataError("column 'detected' disagrees with 'status'")
            config = None if meta["config"] is None else BabblingConfig.from_dict(meta["config"])
            strategy = (None if meta["strategy"] is None
                        else strategy_from_dict(meta["strategy"]))
            return cls(frames, config=config, strategy=strategy, seed=meta["seed"],
                       minutes=meta["minutes"], source=meta["source"], layout=meta["layout"],
                       self_collision_skipped=meta["self_collision_skipped"],
                       detector=DetectorFields.from_columns(columns))
        except BabblingError as exc:
            raise CorruptFileError(f"{str(path)!r} holds invalid data: {exc}") from None

    @classmethod
    def from_arrays(cls, marker_xyz: object, joints: object, t: object | None = None,
                    **kwargs: object) -> BabblingDataset:
        """A dataset from a robot's logged arrays (``source="real"``).

        See :func:`babbling.logs.log_frames` for the parameters (units, the
        detected flags, the body's ``layout`` and optional joint limits) and
        the checks.
        """
        layout = kwargs.get("layout") or NAO_LAYOUT
        return cls(logs.log_frames(marker_xyz, joints, t, **kwargs), source="real",
                   layout=layout)

    @classmethod
    def from_csv(cls, path: str | Path, columns: Mapping[str, str] | None = None, *,
                 delimiter: str = ",", **kwargs: object) -> BabblingDataset:
        """A dataset from a robot's CSV log; see :func:`babbling.logs.read_csv_log`.

        ``kwargs`` go to :meth:`from_arrays` (``layout``, ``limits_rad``, units).
        """
        arrays = logs.read_csv_log(path, columns, delimiter=delimiter,
                                   layout=kwargs.get("layout"))
        return cls.from_arrays(**arrays, **kwargs)
