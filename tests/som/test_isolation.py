"""``som`` is robot-independent: importing it pulls in none of the other packages."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_import_som_does_not_import_robot_packages() -> None:
    code = (
        "import json, pkgutil, importlib, sys; import som; "
        "[importlib.import_module(m.name) for m in pkgutil.walk_packages(som.__path__, 'som.')]; "
        "print(json.dumps(sorted(m for m in sys.modules "
        "if m.split('.')[0] in ('pinocchio', 'nao_kin', 'babbling', 'eval', 'minisom'))))"
    )
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True,
                         text=True, check=True)
    assert json.loads(out.stdout) == []


def test_public_surface_is_sorted_and_complete() -> None:
    import som

    assert som.__all__ == sorted(som.__all__)
    for name in som.__all__:
        assert hasattr(som, name), name
    assert issubclass(som.NotFittedError, som.SomError)
