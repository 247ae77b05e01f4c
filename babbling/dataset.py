"""The babbling dataset: every frame of a session, and the training pairs ``X``, ``Y``.

``X`` are the camera's estimates of the marker position (torso frame, m) in
the frames where the marker was detected, in time order; ``Y`` the four arm
joints *measured* by the encoders in the same frames (rad), which is what the
robot logs beside each detection (the commanded angles lag the arm and are
kept per frame for reference, but never used as ``Y``).
"""

from __future__ import annotations

import hashlib
import json
import math
import numbers
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from babbling.config import BabblingConfig
from babbling.errors import DataError
from babbling.frames import Frames
from babbling.observation import FrameStatus
from babbling.strategies import StrategyConfig, strategy_to_dict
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


@dataclass(frozen=True, eq=False, repr=False)
class BabblingDataset:
    """Every frame of a babbling session (synthetic or a robot's log) and its training pairs.

    Make one with :func:`babbling.babble`, :meth:`from_arrays`,
    :meth:`from_csv` or :meth:`load`.

    Attributes
    ----------
    frames : Frames
        One record per camera frame, detected or not.
    config : BabblingConfig or None
        The session's configuration (None for a real log).
    strategy : StrategyConfig or None
        The babbling strategy (None for a real log).
    seed : int or None
        The seed it was generated with (None for a real log).
    minutes : float or None
        The requested duration.
    source : {"synthetic", "real"}
    """

    frames: Frames
    config: BabblingConfig | None = None
    strategy: StrategyConfig | None = None
    seed: int | None = None
    minutes: float | None = None
    source: str = "synthetic"

    def __post_init__(self) -> None:
        if not isinstance(self.frames, Frames):
            raise DataError(f"frames must be Frames, got {type(self.frames).__name__}")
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
            f"BabblingDataset(source={self.source!r}, strategy={name!r}, seed={self.seed}, "
            f"n_frames={self.n_frames}, n_detections={self.n_detections})"
        )

    # ----------------------------------------------------------------- data
    @property
    def X(self) -> np.ndarray:
        """Estimated marker positions of the detected frames, shape (n, 3), m, torso frame."""
        return self._X

    @property
    def Y(self) -> np.ndarray:
        """Measured arm joints of the same frames, shape (n, 4), rad (ARM_JOINTS order)."""
        return self._Y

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
        if isinstance(fraction, bool) or not isinstance(fraction, numbers.Real) or not (
            0 < fraction <= 1
        ):
            raise DataError(f"fraction must be a number in (0, 1], got {fraction!r}")
        if self.n_detections == 0:
            raise DataError("the dataset has no detections to take a fraction of")
        keep = max(1, int(round(fraction * self.n_detections)))
        last = np.flatnonzero(self.frames.detected)[keep - 1]
        return BabblingDataset(
            self.frames.take(slice(0, last + 1)), config=self.config, strategy=self.strategy,
            seed=self.seed, minutes=self.minutes, source=self.source,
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
        )

    # ------------------------------------------------------------- metadata
    def metadata(self) -> dict:
        """The provenance stored with the data: source, seed, minutes, config, strategy."""
        return {
            "source": self.source,
            "seed": self.seed,
            "minutes": self.minutes,
            "config": None if self.config is None else self.config.to_dict(),
            "strategy": None if self.strategy is None else strategy_to_dict(self.strategy),
        }

    def fingerprint(self) -> str:
        """SHA-256 (hex) of every frame's bytes and the metadata: equal iff bit-identical."""
        h = hashlib.sha256(self.frames.digest().encode())
        h.update(json.dumps(self.metadata(), sort_keys=True).encode())
        return h.hexdigest()

    # ------------------------------------------------------------------ I/O
    def save(self, path: str | Path) -> Path:
        """Write to Parquet atomically (see :func:`babbling.io.save`); returns the path."""
        from babbling.io import save

        return save(self, path)

    @classmethod
    def load(cls, path: str | Path) -> BabblingDataset:
        """Read a file written by :meth:`save` (see :func:`babbling.io.load`)."""
        from babbling.io import load

        return load(path)

    @classmethod
    def from_arrays(cls, marker_xyz: object, joints: object, t: object | None = None,
                    **kwargs: object) -> BabblingDataset:
        """A dataset from a robot's log; see :func:`babbling.logs.from_arrays`."""
        from babbling.logs import from_arrays

        return from_arrays(marker_xyz, joints, t, **kwargs)

    @classmethod
    def from_csv(cls, path: str | Path, columns: dict | None = None,
                 **kwargs: object) -> BabblingDataset:
        """A dataset from a robot's CSV log; see :func:`babbling.logs.from_csv`."""
        from babbling.logs import from_csv

        return from_csv(path, columns, **kwargs)
