"""Exceptions of the ``nao_kin`` package.

Every error derives from :class:`NaoKinError`; the input errors also derive
from :class:`ValueError` so that generic handlers keep working.
"""

from __future__ import annotations


class NaoKinError(Exception):
    """Base class of every error raised by ``nao_kin``; the message says what to fix."""


class InputError(NaoKinError, ValueError):
    """An array argument has the wrong shape, or holds NaN or inf."""


class JointLimitError(InputError):
    """A joint angle lies outside the joint's limits.

    Attributes
    ----------
    joint : str
        Name of the joint.
    value, lower, upper : float
        The offending angle and the limits (rad).
    """

    def __init__(self, joint: str, value: float, lower: float, upper: float, hint: str = ""):
        self.joint = joint
        self.value = float(value)
        self.lower = float(lower)
        self.upper = float(upper)
        msg = (
            f"{joint} = {self.value:.4f} rad is outside [{self.lower:.4f}, {self.upper:.4f}]"
        )
        super().__init__(msg + (f"; {hint}" if hint else ""))


class URDFError(NaoKinError):
    """The URDF file is missing, unreadable, or lacks a required joint or frame."""


class ViewerError(NaoKinError):
    """The meshcat viewer cannot start, reach its server, or write its output.

    Also raised when meshcat is not installed (the message says what to install)
    and when a closed viewer is used.
    """
