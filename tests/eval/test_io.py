"""eval's file writes: all or nothing, the umask's mode, and errors that name the path."""

from __future__ import annotations

import json
import os
import shutil
import stat
import subprocess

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


def _files(folder):
    return {p.relative_to(folder).as_posix(): p.read_bytes()
            for p in folder.rglob("*") if p.is_file()}


def test_result_folder_swaps_in_whole_with_a_manifest(tmp_path):
    from eval.io import MANIFEST, ResultFolder

    out = tmp_path / "a" / "run"
    with ResultFolder(out, "nao-pointing x --out a/run") as tmp:
        assert tmp.parent == out.parent and tmp.name.startswith(".run.tmp-")
        write_text(tmp / "t.txt", "one\n")
        (tmp / "sub").mkdir()
        write_text(tmp / "sub" / "u.txt", "two\n")
    manifest = json.loads((out / MANIFEST).read_text())
    assert [e["path"] for e in manifest["files"]] == ["sub/u.txt", "t.txt"]
    assert manifest["command"] == "nao-pointing x --out a/run"
    assert sorted(p.name for p in out.parent.iterdir()) == ["run"]
    with ResultFolder(out, "again") as tmp:  # ours: replaced without --force
        write_text(tmp / "v.txt", "three\n")
    assert sorted(_files(out)) == [MANIFEST, "v.txt"]


def test_result_folder_failure_leaves_the_old_folder(tmp_path):
    from eval.io import ResultFolder

    out = tmp_path / "run"
    with ResultFolder(out, "first") as tmp:
        write_text(tmp / "t.txt", "old\n")
    before = _files(out)
    for exc in (KeyboardInterrupt, RuntimeError):
        with pytest.raises(exc), ResultFolder(out, "second") as tmp:
            write_text(tmp / "t.txt", "new\n")
            raise exc
        assert _files(out) == before
        assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]


def test_result_folder_gets_the_umask_mode(tmp_path):
    from eval.io import ResultFolder

    old = os.umask(0o027)
    try:
        with ResultFolder(tmp_path / "run", "x") as tmp:
            write_text(tmp / "t.txt", "x")
    finally:
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "run").stat().st_mode) == 0o750
    assert stat.S_IMODE((tmp_path / "run" / "MANIFEST.json").stat().st_mode) == 0o640


def test_result_folder_refuses_what_is_not_ours(tmp_path):
    from eval.io import ResultFolder, check_output_folder

    (tmp_path / "f").write_text("x")
    (tmp_path / "foreign").mkdir()
    (tmp_path / "foreign" / "notes").write_text("keep me")
    (tmp_path / "empty").mkdir()
    for path in (tmp_path / "f", tmp_path / "f" / "sub", tmp_path / "foreign"):
        with pytest.raises(EvalFileError, match=str(path)):
            ResultFolder(path, "x")
    assert check_output_folder(tmp_path / "empty") == tmp_path / "empty"
    assert check_output_folder(tmp_path / "foreign", force=True) == tmp_path / "foreign"
    (tmp_path / "link").symlink_to(tmp_path / "empty")
    with pytest.raises(EvalFileError, match="symbolic link"):
        check_output_folder(tmp_path / "link")
    assert (tmp_path / "foreign" / "notes").read_text() == "keep me"


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_result_folder_refuses_a_read_only_parent(tmp_path):
    from eval.io import check_output_folder

    (tmp_path / "ro").mkdir()
    os.chmod(tmp_path / "ro", 0o500)
    try:
        with pytest.raises(EvalFileError, match="permission denied"):
            check_output_folder(tmp_path / "ro" / "run")
    finally:
        os.chmod(tmp_path / "ro", 0o700)


# ------------------------------------------------------- what a killed run leaves
def _dead_pid() -> int:
    proc = subprocess.Popen(["true"])
    proc.wait()
    return proc.pid


def _marker(folder, name, pid):
    from eval.io import MANIFEST_FORMAT

    (folder / name).write_text(json.dumps({"format": MANIFEST_FORMAT, "pid": pid}))


def _earlier_run(out, text="old\n"):
    from eval.io import ResultFolder

    with ResultFolder(out, "first") as tmp:
        write_text(tmp / "t.txt", text)
    return _files(out)


def test_the_next_run_removes_our_leftovers_and_nothing_else(tmp_path):
    from eval.io import DISCARD, INCOMPLETE, MANIFEST, ResultFolder, clean_leftovers

    out = tmp_path / "run"
    before = _earlier_run(out)
    killed = tmp_path / ".run.tmp-0badcafe"  # killed while writing its files
    killed.mkdir()
    _marker(killed, INCOMPLETE, _dead_pid())
    write_text(killed / "fig.png", "half")
    swapped = tmp_path / ".run.tmp-1badcafe"  # killed after its manifest, before the swap
    shutil.copytree(out, swapped)
    deleting = tmp_path / ".run.old-2badcafe"  # killed while deleting the replaced run
    deleting.mkdir()
    _marker(deleting, DISCARD, _dead_pid())
    (tmp_path / ".run.tmp-3badcafe").mkdir()  # killed between its last two steps: empty
    mine = tmp_path / ".run.tmp-mine"  # a user's folder of the same shape: kept
    mine.mkdir()
    (mine / "notes.txt").write_text("keep me")
    building = tmp_path / ".run.tmp-4badcafe"  # another run, alive, building its folder
    building.mkdir()
    _marker(building, INCOMPLETE, os.getppid())
    other = tmp_path / ".runs.tmp-5badcafe"  # another output's
    shutil.copytree(out, other)
    removed = clean_leftovers(out)
    assert sorted(p.name for p in removed) == sorted([killed.name, swapped.name, deleting.name,
                                                      ".run.tmp-3badcafe"])
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        ["run", mine.name, building.name, other.name])
    assert (mine / "notes.txt").read_text() == "keep me" and _files(out) == before
    with ResultFolder(out, "second") as tmp:
        write_text(tmp / "t.txt", "new\n")
    assert (out / "t.txt").read_text() == "new\n" and (out / MANIFEST).exists()
    assert building.exists() and other.exists() and mine.exists()


def test_an_old_run_moved_aside_is_moved_back_before_anything_else(tmp_path):
    from eval.io import DISCARD, ResultFolder

    out = tmp_path / "run"
    before = _earlier_run(out)
    aside = tmp_path / ".run.old-0badcafe"  # killed between the two renames of the swap
    os.rename(out, aside)
    _marker(aside, DISCARD, _dead_pid())  # even if its deletion had been about to start
    new = tmp_path / ".run.tmp-1badcafe"
    new.mkdir()
    folder = ResultFolder(out, "second")  # before any computing: the old run is back
    assert _files(out) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]
    with pytest.raises(KeyboardInterrupt), folder as tmp:
        write_text(tmp / "t.txt", "new\n")
        raise KeyboardInterrupt
    assert _files(out) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]


def test_a_foreign_folder_moved_aside_with_force_is_moved_back_too(tmp_path):
    from eval.io import ResultFolder

    out = tmp_path / "mine"
    aside = tmp_path / ".mine.old-0badcafe"
    aside.mkdir()
    (aside / "notes.txt").write_text("keep me")  # no manifest: never deleted, only moved back
    ResultFolder(out, "x", force=True)
    assert (out / "notes.txt").read_text() == "keep me"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mine"]


def test_result_folder_with_umask_022_is_0755_and_its_files_0644(tmp_path):
    from eval.io import ResultFolder

    old = os.umask(0o022)
    try:
        with ResultFolder(tmp_path / "run", "x") as tmp:
            (tmp / "sub").mkdir()
            write_text(tmp / "sub" / "t.txt", "x")
    finally:
        os.umask(old)
    modes = {p.relative_to(tmp_path).as_posix(): stat.S_IMODE(p.stat().st_mode)
             for p in [tmp_path / "run", *(tmp_path / "run").rglob("*")]}
    assert modes == {"run": 0o755, "run/sub": 0o755, "run/sub/t.txt": 0o644,
                     "run/MANIFEST.json": 0o644}
