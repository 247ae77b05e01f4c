"""Exceptions of the ``som`` package."""


class SomError(Exception):
    """Base class of every error raised by ``som``; the message says what to fix."""
