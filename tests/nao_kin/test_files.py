"""nao_kin.files.atomic_write: the umask's mode, the old file or the new one, no temporary left."""

import os
import stat

import pytest

from nao_kin.files import atomic_write


@pytest.mark.parametrize("umask, mode", [(0o022, 0o644), (0o077, 0o600), (0o002, 0o664)])
def test_a_written_file_has_the_umask_mode_even_over_an_older_one(tmp_path, umask, mode):
    path = tmp_path / "data.bin"
    path.write_bytes(b"old")
    os.chmod(path, 0o400)  # the old file's mode is not carried over
    old = os.umask(umask)
    try:
        atomic_write(path, lambda f: f.write(b"new"))
    finally:
        os.umask(old)
    assert path.read_bytes() == b"new" and stat.S_IMODE(path.stat().st_mode) == mode
    assert [p.name for p in tmp_path.iterdir()] == ["data.bin"]


def test_a_failed_write_keeps_the_old_file_and_leaves_no_temporary(tmp_path):
    path = tmp_path / "data.bin"
    path.write_bytes(b"old")

    def fail(f):
        f.write(b"half")
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        atomic_write(path, fail)
    assert path.read_bytes() == b"old" and [p.name for p in tmp_path.iterdir()] == ["data.bin"]
