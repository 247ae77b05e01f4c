"""Building a Pinocchio model from a URDF file, with the package's own errors."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin

from nao_kin.errors import URDFError


def build_model(urdf_path: str | Path) -> pin.Model:
    """The Pinocchio model of ``urdf_path``.

    Raises
    ------
    URDFError
        If the file does not exist or cannot be parsed.
    """
    path = Path(urdf_path)
    if not path.is_file():
        raise URDFError(f"URDF file {str(path)!r} does not exist; pass an existing path")
    try:
        return pin.buildModelFromUrdf(str(path))
    except (RuntimeError, ValueError) as exc:
        raise URDFError(f"cannot parse URDF {str(path)!r}: {exc}") from None


def joint_limits(model: pin.Model, names: tuple[str, ...]) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper position limits (rad) of the named one-dof joints, each ``(len(names),)``."""
    idx = [model.joints[model.getJointId(n)].idx_q for n in names]
    return model.lowerPositionLimit[idx].copy(), model.upperPositionLimit[idx].copy()
