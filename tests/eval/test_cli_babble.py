"""``nao-pointing babble``: summary on stdout, progress on stderr, errors as exit status 2."""

import numpy as np
import pytest

from babbling import BodyLayout
from babbling.dataset import BabblingDataset
from eval.cli import main
from eval.cli.babble import head_lines
from nao_kin.bodies import available_bodies, get_body


def test_babble_writes_a_dataset_and_a_summary(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr("eval.progress.is_terminal", lambda stream: True)  # as on a terminal
    out = tmp_path / "train.parquet"
    assert main(["babble", "--minutes", "1", "--seed", "3", "--out", str(out)]) == 0
    captured = capsys.readouterr()
    ds = BabblingDataset.load(out)
    assert ds.seed == 3 and ds.minutes == 1.0 and ds.strategy.name == "random_targets"
    text = captured.out
    for words in ("frames            1,800", f"detections        {ds.n_detections:,}",
                  "detection rate", "workspace (mm)", "occupied voxels", str(out)):
        assert words in text
    assert len(text.splitlines()) <= 24
    assert "babbling: saving" in captured.err and "%|" in captured.err  # the progress bar
    assert "[" not in text


def test_babble_strategy_and_quiet(capsys):
    assert main(["babble", "--minutes", "0.5", "--strategy", "uniform", "--quiet"]) == 0
    captured = capsys.readouterr()
    assert "strategy uniform" in captured.out
    assert captured.err == ""


def test_babble_errors_exit_2(capsys, tmp_path):
    with pytest.raises(SystemExit) as exit_:  # the parser refuses it
        main(["babble", "--minutes", "-2", "--quiet"])
    assert exit_.value.code == 2
    assert "argument --minutes: a session length in minutes is a number in (0, 1440], got -2" \
        in capsys.readouterr().err
    missing = tmp_path / "no" / "x.parquet"
    assert main(["babble", "--minutes", "0.1", "--out", str(missing), "--quiet"]) == 2
    assert "does not exist" in capsys.readouterr().err


def test_babble_any_body_saves_and_names_it(tmp_path, capsys):
    out = tmp_path / "romeo.parquet"
    assert main(["babble", "--robot", "romeo", "--minutes", "0.5", "--out", str(out),
                 "--quiet"]) == 0
    text = capsys.readouterr().out
    ds = BabblingDataset.load(out)
    romeo = get_body("romeo")
    assert ds.body_name == "romeo" and ds.arm_joints == romeo.arm_joints
    assert ds.head_joints == romeo.head_joints == ("NeckYaw", "NeckPitch")
    assert text.startswith("babbling session  body romeo, strategy random_targets")
    assert f"arm joints        {', '.join(romeo.arm_joints)}" in text
    # the head's measured range is printed per joint, and the neck did move to track
    head = [line for line in text.splitlines() if "NeckYaw" in line or "NeckPitch" in line]
    assert len(head) == 2 and head[0].startswith("head (deg)")
    lo, hi = np.degrees(np.nanmin(ds.frames.head_meas_rad, axis=0)), \
        np.degrees(np.nanmax(ds.frames.head_meas_rad, axis=0))
    assert all(h > lo_ + 5.0 for lo_, h in zip(lo, hi, strict=True))
    for line, a, b in zip(head, lo, hi, strict=True):
        assert line.split()[-3:] == [f"{a:.1f}", "..", f"{b:.1f}"]


def test_babble_the_nao_by_default(capsys):
    assert main(["babble", "--minutes", "0.2", "--quiet"]) == 0
    text = capsys.readouterr().out
    assert "body nao," in text and "HeadYaw" in text and "HeadPitch" in text


def test_babble_unknown_robot_is_a_usage_error(capsys):
    with pytest.raises(SystemExit) as info:
        main(["babble", "--robot", "r2d2", "--quiet"])
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert "r2d2" in err and all(name in err for name in available_bodies())


def test_head_lines_of_a_fixed_camera_and_of_a_log_without_head_angles():
    rng = np.random.default_rng(0)
    X, Y = rng.uniform(0.1, 0.2, (30, 3)), rng.uniform(-0.1, 0.1, (30, 2))
    fixed = BabblingDataset.from_arrays(X, Y, layout=BodyLayout("arm2", ("a", "b"), ()))
    assert head_lines(fixed) == ["head              none (fixed camera)"]
    logged = BabblingDataset.from_arrays(X, Y, layout=BodyLayout("arm2", ("a", "b"), ("p", "t")))
    assert head_lines(logged) == ["head (deg)        no finite measurement"]
