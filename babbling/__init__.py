"""The experience: motor babbling, the camera that watches it, and the datasets it yields.

``babble(minutes, seed, strategy, body, config)`` simulates a session of a
body's arm babbling while its head (if it has one) tracks the marker on its
hand, the same pipeline for every body (``body=None`` is the Nao), and returns
a :class:`BabblingDataset` whose ``X`` (estimated marker positions, the body's
base frame, m) and ``Y`` (measured arm joints, rad) train the maps. Datasets
carry the body's name and joint names and are saved as Parquet with their
provenance (:mod:`babbling.schema`); real robot logs enter through
:meth:`BabblingDataset.from_arrays` and :meth:`BabblingDataset.from_csv`.
See ``docs/babbling.md``.
"""

from babbling.config import BabblingConfig, Config, ObservationConfig, TrackingConfig
from babbling.dataset import BabblingDataset, DatasetSummary
from babbling.errors import (
    BabblingError,
    ConfigError,
    CorruptFileError,
    DataError,
    DatasetFileError,
    ForeignFileError,
    SchemaVersionError,
)
from babbling.frames import NAO_LAYOUT, BodyLayout, Frames
from babbling.goal import GoalBabbling, GoalRollout
from babbling.io import SCHEMA_VERSION, load, read_metadata, save
from babbling.observation import FrameStatus, Observation, ObservationNoise, Observer
from babbling.session import babble
from babbling.strategies import (
    RandomTargets,
    RandomWalk,
    StrategyConfig,
    Uniform,
    get_strategy,
    register_strategy,
    strategy_names,
)
from babbling.workspace import bounding_box, occupied_voxels

__all__ = [
    "NAO_LAYOUT",
    "SCHEMA_VERSION",
    "BabblingConfig",
    "BabblingDataset",
    "BabblingError",
    "BodyLayout",
    "Config",
    "ConfigError",
    "CorruptFileError",
    "DataError",
    "DatasetFileError",
    "DatasetSummary",
    "ForeignFileError",
    "FrameStatus",
    "Frames",
    "GoalBabbling",
    "GoalRollout",
    "Observation",
    "ObservationConfig",
    "ObservationNoise",
    "Observer",
    "RandomTargets",
    "RandomWalk",
    "SchemaVersionError",
    "StrategyConfig",
    "TrackingConfig",
    "Uniform",
    "babble",
    "bounding_box",
    "get_strategy",
    "load",
    "occupied_voxels",
    "read_metadata",
    "register_strategy",
    "save",
    "strategy_names",
]
