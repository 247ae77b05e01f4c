"""Exceptions of the ``eval`` package."""


class EvalError(Exception):
    """Base class of every error raised by ``eval``; the message says what to fix."""


class EvalInputError(EvalError, ValueError):
    """An argument or a file given to an experiment is not usable."""


class EvalFileError(EvalError, OSError):
    """A result file could not be written; the message names the path."""
