"""The single steps on saved files: babble -> train -> evaluate, through the command line."""

import json

import numpy as np
import pytest

import babbling
from babbling import BabblingDataset, BodyLayout
from eval.cli import main
from eval.errors import EvalInputError
from eval.experiments.training import BODY_KEY, check_layout, load_model, save_model, train_pair
from nao_kin.bodies import get_body
from som import HebbianAssociation, TrainingConfig
from som.errors import SomError
from som.io import read_model, write_model


@pytest.fixture(scope="module")
def datasets(tmp_path_factory):
    d = tmp_path_factory.mktemp("data")
    assert main(["babble", "--minutes", "2", "--seed", "3", "--out", str(d / "train.parquet"),
                 "--quiet"]) == 0
    assert main(["babble", "--minutes", "1", "--seed", "4", "--out", str(d / "test.parquet"),
                 "--quiet"]) == 0
    return d


def test_train_then_evaluate(datasets, capsys):
    model = datasets / "model.npz"
    assert main(["train", "--dataset", str(datasets / "train.parquet"), "--out", str(model),
                 "--map", "5x5", "--iterations", "3000"]) == 0
    assert model.is_file()
    capsys.readouterr()
    assert main(["evaluate", "--dataset", str(datasets / "test.parquet"), "--model", str(model),
                 "--json"]) == 0
    metrics = json.loads(capsys.readouterr().out)
    assert metrics["reach_mm"]["n"] > 0
    assert 0 < metrics["quantization_mm"]["mean"] < metrics["reach_mm"]["mean"] * 10
    assert main(["evaluate", "--dataset", str(datasets / "test.parquet"), "--ik"]) == 0
    out = capsys.readouterr().out
    assert "n/a (no map)" in out and "reach_mm" in out
    assert out.splitlines()[0].split() == ["body", "nao"]


def _status(argv: list[str]) -> int:
    """main's exit status; a flag the parser refuses exits (SystemExit) with it."""
    try:
        return main(argv)
    except SystemExit as exc:
        return exc.code


def test_bad_files_exit_2(datasets, tmp_path, capsys):
    assert _status(["train", "--dataset", str(tmp_path / "missing.parquet"),
                    "--out", str(tmp_path / "m.npz")]) == 2
    assert _status(["evaluate", "--dataset", str(datasets / "test.parquet"),
                    "--model", str(tmp_path / "missing.npz")]) == 2
    assert _status(["train", "--dataset", str(datasets / "train.parquet"),
                    "--out", str(tmp_path / "m.npz"), "--map", "5by5"]) == 2
    err = capsys.readouterr().err
    assert err.count("nao-pointing: error:") == 3
    assert "argument --dataset" in err and "argument --model" in err and "argument --map" in err


# ------------------------------------------------------------------ bodies
@pytest.fixture(scope="module")
def nao_model(datasets):
    model = datasets / "nao_model.npz"
    assert main(["train", "--dataset", str(datasets / "train.parquet"), "--out", str(model),
                 "--map", "3x3", "--iterations", "500"]) == 0
    return model


@pytest.fixture(scope="module")
def romeo_data(datasets):
    return babbling.babble(0.2, 5, body=get_body("romeo")).save(datasets / "romeo.parquet")


def test_the_model_file_names_its_body_and_som_still_reads_it(datasets, nao_model):
    model, layout = load_model(nao_model)
    data = BabblingDataset.load(datasets / "train.parquet")
    assert layout == data.layout == BodyLayout.of(get_body("nao"))
    assert read_model(nao_model)[0][BODY_KEY] == data.layout.to_dict()
    plain = HebbianAssociation.load(nao_model)  # som reads it as any model of its own
    np.testing.assert_array_equal(plain.predict(data.X[:20]), model.predict(data.X[:20]))


def test_save_model_round_trip_is_one_file(tmp_path):
    data = babbling.babble(0.2, 2, body=get_body("talos"))
    model = train_pair(data.X, data.Y, "2x3", seed=1, training=TrainingConfig(n_iterations=300))
    path = save_model(model, tmp_path / "talos.npz", data.layout)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["talos.npz"]  # no temporary left
    back, layout = load_model(path)
    assert layout == data.layout and layout.name == "talos"
    np.testing.assert_array_equal(back.predict(data.X), model.predict(data.X))
    with pytest.raises(EvalInputError, match="3 arm joints"):
        save_model(model, tmp_path / "bad.npz", BodyLayout("x", ("a", "b", "c"), ()))
    with pytest.raises(EvalInputError, match="BodyLayout"):
        save_model(model, tmp_path / "bad.npz", "talos")


def test_a_model_without_a_body_record_loads_with_none(datasets, tmp_path, capsys):
    data = BabblingDataset.load(datasets / "train.parquet")
    plain = train_pair(data.X, data.Y, "3x3", seed=0, training=TrainingConfig(n_iterations=300))
    path = plain.save(tmp_path / "plain.npz")  # som alone: no body
    assert load_model(path)[1] is None
    assert main(["evaluate", "--dataset", str(datasets / "test.parquet"), "--model", str(path),
                 "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["body"] == "nao"


def test_a_malformed_body_record_is_an_error(datasets, nao_model, tmp_path):
    meta, arrays = read_model(nao_model)
    for record, match in [({"name": "nao"}, "malformed"),
                          ({"name": "nao", "arm_joints": ["a"], "head_joints": []},
                           "1 arm joints for a model of 4")]:
        path = write_model(tmp_path / "m.npz", meta["kind"], {**meta, BODY_KEY: record}, arrays)
        with pytest.raises(EvalInputError, match=match):
            load_model(path)


def test_robot_that_disagrees_with_the_files_exits_2(datasets, nao_model, romeo_data, capsys):
    out = datasets / "x.npz"
    assert main(["train", "--dataset", str(datasets / "train.parquet"), "--robot", "romeo",
                 "--out", str(out), "--map", "2x2", "--iterations", "100"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--robot says 'romeo'" in err and "'nao'" in err
    assert not out.exists()
    assert main(["train", "--dataset", str(datasets / "train.parquet"), "--robot", "nao",
                 "--out", str(out), "--map", "2x2", "--iterations", "100"]) == 0
    assert "for body nao" in capsys.readouterr().out
    # a Nao model on Romeo's data, and --robot against the dataset
    assert main(["evaluate", "--dataset", str(romeo_data), "--model", str(nao_model)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "'romeo'" in err and "'nao'" in err
    assert main(["evaluate", "--dataset", str(romeo_data), "--ik", "--robot", "nao"]) == 2
    assert "different bodies" in capsys.readouterr().err


def test_check_layout_names_what_differs():
    nao = get_body("nao")
    check_layout(BodyLayout.of(nao), nao, "dataset d")
    with pytest.raises(EvalInputError, match="dataset d is of body 'romeo', not 'nao'"):
        check_layout(BodyLayout.of(get_body("romeo")), nao, "dataset d")
    swapped = BodyLayout("nao", nao.arm_joints[::-1], nao.head_joints)
    with pytest.raises(EvalInputError, match="arm joints"):
        check_layout(swapped, nao, "model m")


def test_save_model_into_a_missing_folder_leaves_nothing(tmp_path):
    data = babbling.babble(0.1, 0)
    model = train_pair(data.X, data.Y, "2x2", seed=0, training=TrainingConfig(n_iterations=100))
    with pytest.raises(SomError, match="cannot write"):
        save_model(model, tmp_path / "missing" / "m.npz", data.layout)
    assert list(tmp_path.iterdir()) == []
