"""Exceptions of the ``babbling`` package."""


class BabblingError(Exception):
    """Base class of every error raised by ``babbling``; the message says what to fix."""
