"""Exceptions of the ``som`` package.

Every error raised on purpose by ``som`` derives from :class:`SomError`; the
subclasses also derive from the matching built-in (``ValueError``, ``OSError``,
...) so that generic handlers keep working.
"""


class SomError(Exception):
    """Base class of every error raised by ``som``; the message says what to fix."""


class SomParameterError(SomError, ValueError):
    """A constructor parameter is out of range or names an unknown option."""


class SomDataError(SomError, ValueError):
    """Training or query data is empty, non-finite or of the wrong shape."""


class NotFittedError(SomError, AttributeError):
    """A method needs learned state, but ``fit`` (or ``load``) has not run yet."""


class SomTrainingError(SomError, RuntimeError):
    """Training produced unusable state (e.g. the printed update rule diverged)."""


class UnlinkedUnitError(SomError, LookupError):
    """An input unit has no Hebbian link and ``unlinked="raise"`` was chosen."""


class SomFileError(SomError, OSError):
    """A model file cannot be read or written (missing, not a file, no permission)."""


class SomFormatError(SomError, ValueError):
    """A model file is readable but not a valid ``som`` model of the expected kind."""
