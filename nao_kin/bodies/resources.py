"""Where example-robot-data's URDFs and meshes live in this environment."""

from __future__ import annotations

import importlib
import sys
from pathlib import Path

from nao_kin.errors import URDFError

#: The folder name the URDFs' ``package://example-robot-data/...`` mesh paths start with.
PACKAGE_NAME = "example-robot-data"


def example_robot_data_path(relative: str) -> Path:
    """A file of the installed example-robot-data, e.g. ``"romeo_description/urdf/romeo.urdf"``.

    Uses the ``example_robot_data`` module when it imports, otherwise looks
    for the cmeel prefix (``cmeel.prefix/share/example-robot-data/robots``)
    on ``sys.path`` and under ``sys.prefix``.

    Raises
    ------
    URDFError
        If the file is not installed (with the pip package to install).
    """
    roots = []
    try:
        erd = importlib.import_module("example_robot_data")
        roots.append(Path(erd.getModelPath(relative)))
    except (ImportError, AttributeError, OSError, ValueError):
        pass
    bases = [Path(p) for p in sys.path if p] + [Path(sys.prefix)]
    for base in bases:
        roots.append(base / "cmeel.prefix" / "share" / PACKAGE_NAME / "robots")
    for root in roots:
        candidate = root / relative
        if candidate.is_file():
            return candidate
    raise URDFError(
        f"example-robot-data's {relative!r} is not installed; pip install example-robot-data"
    )


def package_dirs_for(urdf_path: Path) -> tuple[Path, ...]:
    """The folders the URDF's ``package://`` mesh paths resolve against.

    example-robot-data's URDFs name their meshes
    ``package://example-robot-data/robots/...``: the folder holding
    ``example-robot-data`` resolves them. Empty for a URDF elsewhere.
    """
    for parent in Path(urdf_path).resolve().parents:
        if parent.name == PACKAGE_NAME:
            return (parent.parent,)
    return ()


__all__ = ["PACKAGE_NAME", "example_robot_data_path", "package_dirs_for"]
