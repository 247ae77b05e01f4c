"""The optional OpenCV import: only :mod:`babbling.render` needs it.

OpenCV (``opencv-python-headless``) is the ``render`` extra; the rest of
``babbling`` imports without it. :func:`cv2` imports it on first use and
turns its absence into a :class:`~babbling.errors.ConfigError` that says how
to install it.
"""

from __future__ import annotations

from types import ModuleType

from babbling.errors import ConfigError

_MODULE: list[ModuleType] = []

INSTALL_HINT = 'pip install "nao-pointing[render]"'


def cv2() -> ModuleType:
    """The ``cv2`` module (imported once).

    Raises
    ------
    ConfigError
        If OpenCV is not installed (the message names the ``render`` extra).
    """
    if not _MODULE:
        try:
            import cv2 as module
        except ImportError:
            raise ConfigError(
                "the rendered observer needs OpenCV (opencv-python-headless); "
                f"install it with: {INSTALL_HINT}") from None
        _MODULE.append(module)
    return _MODULE[0]


__all__ = ["INSTALL_HINT", "cv2"]
