"""eval's file writes: all or nothing, the umask's mode, and errors that name the path."""

from __future__ import annotations

import json
import os
import stat

import pytest

from eval.errors import EvalError, EvalFileError
from eval.io import atomic_write, write_json, write_text


def test_text_and_json_round_trip_without_temporary_files(tmp_path):
    write_text(tmp_path / "a.md", "héllo\n")
    write_json(tmp_path / "b.json", {"x": float("nan"), "y": [1, 2.5]})
    assert (tmp_path / "a.md").read_text(encoding="utf-8") == "héllo\n"
    assert json.loads((tmp_path / "b.json").read_text()) == {"x": None, "y": [1, 2.5]}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.md", "b.json"]


def test_files_get_the_umask_mode(tmp_path):
    old = os.umask(0o027)
    try:
        path = write_text(tmp_path / "r.txt", "x")
    finally:
        os.umask(old)
    assert stat.S_IMODE(path.stat().st_mode) == 0o640


def test_a_failed_write_leaves_the_old_file(tmp_path):
    path = write_text(tmp_path / "r.txt", "old")

    def broken(f):
        f.write(b"half")
        raise RuntimeError("writer failed")

    with pytest.raises(RuntimeError, match="writer failed"):
        atomic_write(path, broken)
    assert path.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["r.txt"]


def test_a_missing_folder_is_an_eval_error_naming_the_path(tmp_path):
    target = tmp_path / "missing" / "table1.csv"
    with pytest.raises(EvalFileError, match="missing/table1.csv.*create the folder") as info:
        write_text(target, "x")
    assert isinstance(info.value, EvalError) and isinstance(info.value.__cause__, OSError)
