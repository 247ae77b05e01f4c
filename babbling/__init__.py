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

from nao_kin import _lazy

__getattr__, __dir__ = _lazy.exports(__name__, {
    "babbling.config": ("BabblingConfig", "Config", "ObservationConfig", "SelfCollisionConfig",
                        "TrackingConfig"),
    "babbling.dataset": ("BabblingDataset", "DatasetSummary"),
    "babbling.errors": ("BabblingError", "ConfigError", "CorruptFileError", "DataError",
        "DatasetFileError", "ForeignFileError", "SchemaVersionError"),
    "babbling.frames": ("NAO_LAYOUT", "BodyLayout", "Frames"),
    "babbling.goal": ("GoalBabbling", "GoalRollout"),
    "babbling.io": ("SCHEMA_VERSION", "load", "read_metadata", "save"),
    "babbling.observation": ("FrameStatus", "Observation", "ObservationNoise", "Observer"),
    "babbling.session": ("babble",),
    "babbling.strategies": ("RandomTargets", "RandomWalk", "StrategyConfig", "Uniform",
        "get_strategy", "register_strategy", "strategy_names"),
    "babbling.workspace": ("bounding_box", "occupied_voxels"),
})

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
    "SelfCollisionConfig",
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
