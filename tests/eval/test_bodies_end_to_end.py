"""Every body of the registry end to end: babble, save, load, train, evaluate, view.

Once from Python and once from the command line, for each name of
``available_bodies()``: a minute of babbling saved and loaded back with the
body's names, a small pair of maps (4x4, 2,000 iterations) saved with its
body, evaluated on a few hundred test targets against the body's IK (the
Nao's closed form, a numerical solve for the others), and a static scene of
the body with the data and the legend. The test sets are short so that the
numerical IK stays fast.
"""

import json

import numpy as np
import pytest

pytest.importorskip("meshcat", reason="the viewer needs meshcat: pip install 'meshcat>=0.3.2'")

import babbling  # noqa: E402
from babbling import BabblingDataset, BodyLayout  # noqa: E402
from eval.cli import main  # noqa: E402
from eval.experiments.metrics import ik_errors, model_errors  # noqa: E402
from eval.experiments.training import load_model, save_model, train_pair  # noqa: E402
from eval.report.scene import LABELS  # noqa: E402
from nao_kin import ArmViewer, available_bodies, get_body  # noqa: E402
from nao_kin.viewer import scene_commands, time_colors  # noqa: E402
from nao_kin.viewer.legend import LEGEND_PATH  # noqa: E402
from som import TrainingConfig  # noqa: E402

MAP = "4x4"
ITERATIONS = 2000
#: Test targets per body: a few hundred, so that the numerical IK stays quick.
N_TEST = 200
#: A test session long enough for N_TEST detections at 30 Hz.
TEST_MINUTES = 0.15


def drawn(html: str, name: str) -> tuple[set[str], list[str]]:
    """The paths of the body's drawn parts, and the legend's labels, of a static page."""
    cmds = scene_commands(html)
    parts = {c["path"] for c in cmds if c["type"] == "set_object"
             and c["path"].startswith(f"/meshcat/{name}/visuals/")}
    legends = [c["value"] for c in cmds if c["type"] == "set_property" and c["path"] == LEGEND_PATH]
    return parts, [entry["label"] for entry in legends[-1]]


def check_dataset(ds: BabblingDataset, body) -> None:
    assert ds.body_name == body.name
    assert ds.arm_joints == body.arm_joints and ds.head_joints == body.head_joints
    assert ds.Y.shape == (ds.n_detections, body.n_arm) and ds.n_detections > 0


def check_scene(path, body) -> list[str]:
    parts, labels = drawn(path.read_text(), body.name)
    assert parts, f"the page does not draw {body.name}"
    assert labels[:2] == [f"robot ({body.name})", "camera's view"]
    return labels


@pytest.mark.parametrize("name", available_bodies())
def test_from_python(name, tmp_path):
    body = get_body(name)
    train = babbling.babble(1.0, 0, body=body)
    back = BabblingDataset.load(train.save(tmp_path / "train.parquet"))
    assert back.fingerprint() == train.fingerprint()
    check_dataset(back, body)
    X_test = babbling.babble(TEST_MINUTES, 1, body=body).X[:N_TEST]
    assert len(X_test) >= N_TEST // 2

    model = train_pair(back.X, back.Y, MAP, seed=0,
                       training=TrainingConfig(n_iterations=ITERATIONS))
    model, layout = load_model(save_model(model, tmp_path / "model.npz", back.layout))
    assert layout == BodyLayout.of(body)

    maps = model_errors(body, model, X_test)
    ik, status = ik_errors(body, X_test)
    for errors in (maps, ik):
        assert np.isfinite(errors.reach_mm).all() and np.isfinite(errors.pointing_deg).all()
    assert np.isfinite(maps.quantization_mm).all()
    assert ik.reach_mm.mean() <= maps.reach_mm.mean()
    assert (status == "reached").mean() > 0.5

    with ArmViewer(body) as viewer:
        viewer.points(back.X, time_colors(len(back.X)), name="babbling", label="samples")
        viewer.lattice(model.input_weights_, 4, 4, name="input_map", label="input map")
        viewer.target(X_test[0], label="a target")
        page = viewer.save_static(tmp_path / "scene.html")
    labels = check_scene(page, body)
    assert labels[2:] == ["samples", "input map", "a target"]


@pytest.mark.parametrize("name", available_bodies())
def test_from_the_command_line(name, tmp_path, capsys):
    body = get_body(name)
    train, test = tmp_path / "train.parquet", tmp_path / "test.parquet"
    model, page = tmp_path / "model.npz", tmp_path / "view.html"
    assert main(["babble", "--robot", name, "--minutes", "1", "--out", str(train),
                 "--quiet"]) == 0
    assert f"body {name}," in capsys.readouterr().out
    assert main(["babble", "--robot", name, "--minutes", str(TEST_MINUTES), "--seed", "1",
                 "--out", str(test), "--quiet"]) == 0
    check_dataset(BabblingDataset.load(train), body)

    assert main(["train", "--dataset", str(train), "--map", MAP, "--iterations",
                 str(ITERATIONS), "--out", str(model)]) == 0
    assert load_model(model)[1] == BodyLayout.of(body)
    capsys.readouterr()

    results = {}
    for flag in (["--model", str(model)], ["--ik"]):
        assert main(["evaluate", "--dataset", str(test), *flag, "--json"]) == 0
        results[flag[0]] = json.loads(capsys.readouterr().out)
    maps, ik = results["--model"], results["--ik"]
    assert maps["body"] == ik["body"] == name
    for r in (maps, ik):
        assert r["reach_mm"]["n"] > 0 and np.isfinite(r["reach_mm"]["mean"])
    assert ik["quantization_mm"] is None and np.isfinite(maps["quantization_mm"]["mean"])
    assert ik["reach_mm"]["mean"] <= maps["reach_mm"]["mean"]

    assert main(["view", "--dataset", str(train), "--model", str(model),
                 "--static", str(page)]) == 0
    assert capsys.readouterr().out.strip() == str(page)
    labels = check_scene(page, body)
    assert [LABELS[k] for k in ("babbling", "input_map", "output_map")] == \
        [x for x in labels if x in (LABELS["babbling"], LABELS["input_map"], LABELS["output_map"])]
