"""Where the project's URDF lives, from a checkout or an installed wheel."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

URDF_FILE = "nao_v5.urdf"


def default_urdf_path() -> Path:
    """Path of ``nao_v5.urdf`` shipped in the ``urdf`` data package."""
    return Path(str(resources.files("urdf").joinpath(URDF_FILE)))
