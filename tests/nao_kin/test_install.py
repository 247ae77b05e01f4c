"""The URDF ships inside the package: found from any working directory."""

import subprocess
import sys

from nao_kin import NaoModel, default_urdf_path


def test_default_urdf_is_packaged_file():
    path = default_urdf_path()
    assert path.is_file() and path.name == "nao_v5.urdf"
    assert NaoModel.load().urdf_path == path


def test_found_from_another_directory(tmp_path):
    code = (
        "import nao_kin; n = nao_kin.NaoModel.load(); "
        "print(n.urdf_path); print(n.hand_position([0.0, 0.0, 0.0, -0.5]).tolist())"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, check=True
    )
    path = out.stdout.splitlines()[0]
    assert path.endswith("urdf/nao_v5.urdf")
