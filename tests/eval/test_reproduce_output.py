"""reproduce's output folder: checked before computing, all or nothing, with a manifest."""

import hashlib
import importlib
import json
import shutil

import pytest

from babbling.person import PersonConfig
from eval.cli import main
from eval.io import MANIFEST, MANIFEST_FORMAT
from eval.report import figures
from nao_kin.files import package_version

rep = importlib.import_module("eval.experiments.reproduce")  # the package's name is the function

TINY = rep.ReproduceConfig(seeds=0, train_minutes=3.0, test_minutes=1.0, n_iterations=300,
                           person=PersonConfig(duration_s=10.0, n_frames=50))
FLAGS = ["--seeds", "0", "--train-minutes", "3", "--test-minutes", "1", "--iterations", "300",
         "--pointing-frames", "50", "--quiet", "--jobs", "1"]


@pytest.fixture(scope="module")
def earlier(tmp_path_factory):
    """A real run (its folder and its seeds' results, to redo the write phase quickly)."""
    out = tmp_path_factory.mktemp("earlier") / "report"
    result = rep.reproduce(TINY, out, progress=False, jobs=1)
    return out, result.seeds


@pytest.fixture
def cached(earlier, monkeypatch):
    """reproduce with the seeds' results of ``earlier`` (only the write phase runs)."""
    calls = []

    def run_seeds(cfg, *, jobs=None, on_seed=None, on_stage=None):
        calls.append(cfg)
        return earlier[1]

    monkeypatch.setattr(rep, "run_seeds", run_seeds)
    return calls


def snapshot(folder, manifest=True):
    """Every file's bytes by its path in ``folder`` (without the manifest if not ``manifest``)."""
    return {p.relative_to(folder).as_posix(): p.read_bytes()
            for p in sorted(folder.rglob("*"))
            if p.is_file() and (manifest or p.name != MANIFEST)}


def test_manifest_lists_every_file_with_its_digest(earlier):
    out = earlier[0]
    manifest = json.loads((out / MANIFEST).read_text())
    assert manifest["format"] == MANIFEST_FORMAT
    assert manifest["version"] == package_version()
    assert manifest["command"].startswith("nao-pointing reproduce --seeds 0 ")
    listed = {e["path"]: e for e in manifest["files"]}
    on_disk = {p.name for p in out.iterdir()} - {MANIFEST}
    assert set(listed) == on_disk and "summary.json" in on_disk
    for name, entry in listed.items():
        data = (out / name).read_bytes()
        assert entry["bytes"] == len(data)
        assert entry["sha256"] == hashlib.sha256(data).hexdigest()
    assert sorted(p.name for p in out.parent.iterdir()) == ["report"]


def test_interrupt_while_writing_leaves_the_old_folder_as_it_was(earlier, cached, tmp_path,
                                                                 monkeypatch):
    out = tmp_path / "report"
    shutil.copytree(earlier[0], out)
    (out / "table1.md").write_text("an older run's table\n")  # the old run differs from the new
    before = snapshot(out)

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(figures, "errors_figure", interrupted)  # after the first figures
    with pytest.raises(KeyboardInterrupt):
        rep.reproduce(TINY, out, progress=False, jobs=1)
    assert cached, "the write phase ran"
    assert snapshot(out) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["report"]


def test_a_new_run_replaces_an_earlier_one_whole(earlier, cached, tmp_path):
    out = tmp_path / "report"
    shutil.copytree(earlier[0], out)
    (out / "stale.txt").write_text("from an older version\n")
    rep.reproduce(TINY, out, progress=False, jobs=1)
    assert snapshot(out, False) == snapshot(earlier[0], False)
    assert str(out) in json.loads((out / MANIFEST).read_text())["command"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["report"]


@pytest.mark.parametrize("case", ["file", "under_file", "foreign"])
def test_refused_outputs_one_line_exit_2_nothing_computed(case, cached, tmp_path, capsys):
    (tmp_path / "a.txt").write_text("not a folder\n")
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "notes.txt").write_text("a researcher's notes\n")
    out = {"file": tmp_path / "a.txt", "under_file": tmp_path / "a.txt" / "report",
           "foreign": tmp_path / "mine"}[case]
    before = snapshot(tmp_path)
    assert main(["reproduce", "--out", str(out), *FLAGS]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and str(out) in err, err
    assert "Traceback" not in err
    if case == "foreign":
        assert "--force" in err
    assert cached == []
    assert snapshot(tmp_path) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt", "mine"]


def test_force_replaces_a_foreign_folder(earlier, cached, tmp_path, capsys):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "notes.txt").write_text("a researcher's notes\n")
    assert main(["reproduce", "--out", str(out), *FLAGS, "--force"]) == 0
    capsys.readouterr()
    assert set(snapshot(out)) == set(snapshot(earlier[0]))  # the CLI's person differs from TINY
    assert not (out / "notes.txt").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mine"]
