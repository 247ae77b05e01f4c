"""``nao-pointing view``: the static path, the inputs it draws, and a clean stop on a signal."""

import csv
import os
import queue
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("meshcat", reason="the viewer needs meshcat: pip install 'meshcat>=0.3.2'")

from eval.cli import main  # noqa: E402
from eval.report.scene import LABELS  # noqa: E402
from nao_kin import NaoModel, get_body  # noqa: E402
from nao_kin.viewer import scene_commands  # noqa: E402
from nao_kin.viewer.legend import LEGEND_PATH  # noqa: E402

#: Model tags of pointing.csv: as the first release wrote them, and as reproduce writes
#: them now (map labels, the driving model first).
OLD_TAGS = ("som15", "som5", "ik")
TAGS = ("12x12", "7x7", "ik")


def objects(html_path: Path) -> dict[str, dict]:
    cmds = scene_commands(html_path.read_text())
    return {c["path"]: c for c in cmds if c["type"] == "set_object"}


def positions(cmd: dict) -> np.ndarray:
    """The points of a drawn cloud, (n, 3) float32."""
    array = cmd["object"]["geometries"][0]["data"]["attributes"]["position"]["array"]
    return np.frombuffer(array.data, np.float32).reshape(-1, 3)


def n_points(cmd: dict) -> int:
    return len(positions(cmd))


def legend_labels(html_path: Path) -> list[str]:
    cmds = scene_commands(html_path.read_text())
    entries = [c for c in cmds if c["type"] == "set_property" and c["path"] == LEGEND_PATH]
    return [e["label"] for e in entries[-1]["value"]]


def animation(html_path: Path) -> dict[str, dict]:
    cmds = scene_commands(html_path.read_text())
    anims = [c for c in cmds if c["type"] == "set_animation"]
    return {a["path"]: a["clip"] for a in anims[-1]["animations"]} if anims else {}


def write_pointing_csv(directory: Path, n: int = 20, tags: tuple = TAGS) -> np.ndarray:
    """A pointing.csv as reproduce writes it; returns the postures of the first model."""
    nao = NaoModel.load()
    rng = np.random.default_rng(3)
    postures = {tag: rng.uniform(nao.arm_lower, nao.arm_upper, (n, 4)) for tag in tags}
    q = postures[tags[0]]  # each model its own postures: the view must pick the first's
    hand = nao.hand_position(q)
    target = hand + rng.normal(0.0, 0.01, (n, 3))
    header = ["t_s", "target_x_m", "target_y_m", "target_z_m", "reachable"]
    for tag in tags:
        header += [f"{tag}_q{k}" for k in range(4)]
        header += [f"{tag}_hand_x_m", f"{tag}_hand_y_m", f"{tag}_hand_z_m",
                   f"{tag}_error_mm", f"{tag}_pointing_deg"]
    with (directory / "pointing.csv").open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for i in range(n):
            row = [i / 10.0, *target[i], int(i % 5 != 0)]
            for tag in tags:
                if tag == "ik" and i % 5 == 0:  # no IK answer for an unreachable target
                    row += ["nan"] * 9
                else:
                    row += [*postures[tag][i], *hand[i], 12.5, 3.0]
            w.writerow(row)
    return q


def test_static_writes_the_page_and_prints_its_path(tmp_path, capsys):
    out = tmp_path / "view.html"
    assert main(["view", "--static", str(out)]) == 0
    assert capsys.readouterr().out.strip() == str(out)
    objs = objects(out)
    assert "/meshcat/nao/visuals/LBicep_0/shape" in objs
    assert "/meshcat/overlays/frustum/lines" in objs


@pytest.fixture
def no_server(monkeypatch):
    """Make any meshcat server, ZMQ socket or live window raise."""
    import meshcat.visualizer
    import zmq

    from nao_kin.viewer import connection

    def refuse(*args, **kwargs):
        raise AssertionError("a server, a window or a socket was made")

    monkeypatch.setattr(connection, "MeshcatServer", refuse)
    monkeypatch.setattr(meshcat.visualizer, "ViewerWindow", refuse)
    monkeypatch.setattr(meshcat.visualizer, "start_zmq_server_as_subprocess", refuse)
    monkeypatch.setattr(zmq.Context, "socket", refuse)


def test_static_starts_no_server_and_writes_a_whole_page(tmp_path, capsys, no_server):
    out = tmp_path / "view.html"
    old_umask = os.umask(0o022)
    try:
        assert main(["view", "--static", str(out)]) == 0
    finally:
        os.umask(old_umask)
    captured = capsys.readouterr()
    assert captured.out.strip() == str(out) and "http" not in captured.out + captured.err
    html = out.read_text()
    assert html.lstrip().startswith("<!DOCTYPE html>") and html.rstrip().endswith("</html>")
    assert "MeshCat.Viewer" in html and "nao-legend" in html
    assert "/meshcat/nao/visuals/LBicep_0/shape" in objects(out)
    assert out.stat().st_mode & 0o777 == 0o644
    assert sorted(p.name for p in tmp_path.iterdir()) == ["view.html"]  # no temporary left


def test_static_refuses_a_file_that_is_not_a_page_of_ours_unless_forced(tmp_path, capsys,
                                                                          no_server):
    notes = tmp_path / "notes.html"
    notes.write_text("<p>a researcher's notes</p>\n")
    assert main(["view", "--static", str(notes)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--force" in err and str(notes) in err
    assert notes.read_text() == "<p>a researcher's notes</p>\n"
    (tmp_path / "folder.html").mkdir()
    assert main(["view", "--static", str(tmp_path / "folder.html")]) == 2
    assert capsys.readouterr().err.count("\n") == 1
    assert main(["view", "--static", str(notes), "--force"]) == 0
    assert "MeshCat.Viewer" in notes.read_text()
    capsys.readouterr()
    assert main(["view", "--static", str(notes), "--robot", "pr2"]) == 0  # ours now: replaced
    assert any(p.startswith("/meshcat/pr2/visuals/") for p in objects(notes))


@pytest.mark.parametrize("tags", [TAGS, OLD_TAGS], ids=["labels", "old-tags"])
def test_pointing_run_is_animated_with_target_and_ray(tmp_path, tags):
    q = write_pointing_csv(tmp_path, tags=tags)
    out = tmp_path / "pointing.html"
    assert main(["view", "--pointing", str(tmp_path), "--static", str(out)]) == 0
    objs = objects(out)
    assert n_points(objs["/meshcat/overlays/target_path/cloud"]) == len(q)
    assert LABELS["target_path"] in legend_labels(out)
    assert {"/meshcat/overlays/target/sphere", "/meshcat/overlays/ray/line"} <= set(objs)
    clips = animation(out)
    hand = {t["name"]: t["keys"] for t in clips["/meshcat/nao/visuals/LHand_0"]["tracks"]}
    np.testing.assert_allclose([k["value"] for k in hand[".position"]],
                               NaoModel.load().hand_position(q), atol=1e-6)
    assert clips["/meshcat/nao/visuals/LHand_0"]["fps"] == pytest.approx(10.0)
    assert "/meshcat/overlays/ray" in clips and "/meshcat/overlays/target" in clips


@pytest.mark.parametrize("content, match", [
    (None, "does not exist"),
    ("t_s,target_x_m\n0,0\n", "lacks the column"),
])
def test_bad_pointing_folder_exits_2(tmp_path, capsys, content, match):
    if content is not None:
        (tmp_path / "pointing.csv").write_text(content)
    assert main(["view", "--pointing", str(tmp_path), "--static", str(tmp_path / "x.html")]) == 2
    assert match in capsys.readouterr().err
    assert not (tmp_path / "x.html").exists()


def test_dataset_is_drawn(tmp_path):
    babbling = pytest.importorskip("babbling", reason="--dataset needs the babbling package")
    if not (hasattr(babbling, "babble") and hasattr(babbling.BabblingDataset, "save")):
        pytest.skip("babbling.babble / BabblingDataset.save not importable (not written yet, "
                    "or a stale editable install sees babbling as a namespace package)")
    ds = babbling.babble(minutes=0.1, seed=0)
    path = ds.save(tmp_path / "babble.parquet")
    out = tmp_path / "dataset.html"
    assert main(["view", "--dataset", str(path), "--static", str(out)]) == 0
    objs = objects(out)
    assert n_points(objs["/meshcat/overlays/babbling/cloud"]) == len(ds.X)
    missed = int((~np.asarray(ds.frames.detected)).sum())
    if missed:
        assert "/meshcat/overlays/missed/cloud" in objs
    assert "/meshcat/nao/visuals/LHand_0" in animation(out)
    assert "/meshcat/overlays/babbling/path" not in objs  # trajectories are asked for
    assert legend_labels(out)[:3] == ["robot (nao)", "camera's view", LABELS["babbling"]]


def test_model_lattices_are_drawn(tmp_path):
    som = pytest.importorskip("som", reason="--model needs the som package")
    if not hasattr(som, "HebbianAssociation") or not hasattr(som, "SelfOrganizingMap"):
        pytest.skip("som.HebbianAssociation is not there yet")
    nao = NaoModel.load()
    rng = np.random.default_rng(4)
    Y = rng.uniform(nao.arm_lower, nao.arm_upper, (300, 4))
    X = nao.hand_position(Y)
    model = som.HebbianAssociation(
        som.SelfOrganizingMap(3, 4, n_iterations=300, random_state=0),
        som.SelfOrganizingMap(2, 5, n_iterations=300, random_state=1), random_state=0,
    ).fit(X, Y)
    path = model.save(tmp_path / "model.npz")
    out = tmp_path / "model.html"
    assert main(["view", "--model", str(path), "--static", str(out)]) == 0
    objs = objects(out)
    assert n_points(objs["/meshcat/overlays/input_map/units"]) == 12
    assert n_points(objs["/meshcat/overlays/output_map/units"]) == 10
    assert n_points(objs["/meshcat/overlays/input_map/edges"]) == 2 * (3 * 3 + 2 * 4)
    # the output map's postures are drawn where they put the marker: in the input map's space
    np.testing.assert_allclose(positions(objs["/meshcat/overlays/output_map/units"]),
                               nao.marker_position(model.output_weights_, clip=True), atol=1e-6)
    assert {LABELS["input_map"], LABELS["output_map"]} <= set(legend_labels(out))


# ------------------------------------------------------------------ bodies
@pytest.fixture(scope="module")
def tiago_files(tmp_path_factory):
    """A TIAGo dataset and a model trained on it, and a Nao model."""
    import babbling
    from eval.experiments.training import save_model, train_pair
    from som import TrainingConfig

    d = tmp_path_factory.mktemp("tiago")
    files = {}
    for name in ("tiago", "nao"):
        ds = babbling.babble(0.2, 1, body=get_body(name))
        files[f"{name}_data"] = ds.save(d / f"{name}.parquet")
        model = train_pair(ds.X, ds.Y, "3x3", seed=0, training=TrainingConfig(n_iterations=300))
        files[f"{name}_model"] = save_model(model, d / f"{name}.npz", ds.layout)
    return files


def test_the_files_body_is_drawn_with_trajectories(tmp_path, tiago_files):
    out = tmp_path / "tiago.html"
    assert main(["view", "--dataset", str(tiago_files["tiago_data"]), "--model",
                 str(tiago_files["tiago_model"]), "--trajectories", "--static", str(out)]) == 0
    objs = objects(out)
    assert any(p.startswith("/meshcat/tiago/visuals/") for p in objs)
    assert not any(p.startswith("/meshcat/nao/") for p in objs)
    cloud = positions(objs["/meshcat/overlays/babbling/cloud"])
    path = positions(objs["/meshcat/overlays/babbling/path"])  # a line through the samples
    np.testing.assert_array_equal(path, cloud)
    labels = legend_labels(out)
    assert labels[0] == "robot (tiago)"
    assert [LABELS[k] for k in ("babbling", "input_map", "output_map")] == \
        [x for x in labels if x in (LABELS["babbling"], LABELS["input_map"], LABELS["output_map"])]
    clips = animation(out)
    assert any(p.startswith("/meshcat/tiago/visuals/") for p in clips)
    assert "/meshcat/overlays/frustum" in clips  # the camera follows TIAGo's head


def test_robot_alone_draws_that_body(tmp_path):
    out = tmp_path / "pr2.html"
    assert main(["view", "--robot", "pr2", "--static", str(out)]) == 0
    assert any(p.startswith("/meshcat/pr2/visuals/") for p in objects(out))


@pytest.mark.parametrize("args, match", [
    (["--dataset", "tiago_data", "--model", "nao_model"], "different bodies"),
    (["--dataset", "tiago_data", "--robot", "romeo"], "--robot says 'romeo'"),
    (["--model", "nao_model", "--robot", "talos"], "'nao'"),
])
def test_files_of_different_bodies_exit_2(tmp_path, tiago_files, capsys, args, match):
    argv = [str(tiago_files.get(a, a)) for a in args]
    out = tmp_path / "x.html"
    assert main(["view", *argv, "--static", str(out)]) == 2
    err = capsys.readouterr().err
    assert match in err and err.count("\n") == 1
    assert not out.exists()


# ------------------------------------------------------------------ signals
def children(pid: int) -> list[int]:
    """Process ids whose parent is ``pid`` (Linux /proc)."""
    out = []
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                with open(f"/proc/{entry}/stat") as f:
                    fields = f.read().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[1]) == pid and fields[0] not in ("Z", "X"):
                out.append(int(entry))
    return out


def gone(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] in ("Z", "X")
    except OSError:
        return True


@pytest.mark.skipif(not os.path.isdir("/proc"), reason="reads child processes from /proc")
@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGINT], ids=["SIGTERM", "SIGINT"])
def test_signal_stops_the_live_viewer_and_its_server(tmp_path, signum):
    err = (tmp_path / "stderr.txt").open("w")
    proc = subprocess.Popen([sys.executable, "-m", "eval.cli", "view"], stdout=subprocess.PIPE,
                            stderr=err, stdin=subprocess.DEVNULL, text=True)
    lines: queue.Queue = queue.Queue()
    threading.Thread(target=lambda: lines.put(proc.stdout.readline()), daemon=True).start()
    servers: list[int] = []
    try:
        url = lines.get(timeout=90)
        assert url.startswith("http://"), (url, (tmp_path / "stderr.txt").read_text())
        servers = children(proc.pid)
        assert len(servers) == 1, "the live viewer should run one meshcat server"
        proc.send_signal(signum)
        assert proc.wait(timeout=30) == 128 + signum
        deadline = time.monotonic() + 10
        while not gone(servers[0]) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert gone(servers[0]), "the meshcat server outlived the command"
        assert signal.Signals(signum).name in (tmp_path / "stderr.txt").read_text()
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        for pid in servers:
            if not gone(pid):
                os.kill(pid, signal.SIGKILL)
        err.close()
