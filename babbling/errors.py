"""Exceptions of the ``babbling`` package.

Every error raised on purpose by ``babbling`` derives from
:class:`BabblingError`; the subclasses also derive from the matching built-in
(``ValueError``, ``OSError``) so that generic handlers keep working. Messages
say what was wrong and how to fix it.
"""


class BabblingError(Exception):
    """Base class of every error raised by ``babbling``; the message says what to fix."""


class ConfigError(BabblingError, ValueError):
    """A configuration value is out of range, of the wrong type, or names an unknown option."""


class DataError(BabblingError, ValueError):
    """Arrays or a CSV log given to a dataset have the wrong shape, units, order or values."""


class DatasetFileError(BabblingError, OSError):
    """A dataset file cannot be read or written (missing, not a file, no permission)."""


class CorruptFileError(DatasetFileError):
    """A dataset file that starts as Parquet but is truncated or damaged."""


class ForeignFileError(DatasetFileError):
    """A file that is not a ``babbling`` dataset: not Parquet, or without its metadata, columns."""


class SchemaVersionError(DatasetFileError):
    """A ``babbling`` dataset written with another schema version than this package reads."""
