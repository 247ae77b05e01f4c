"""``nao-pointing view --frame K`` and ``--occluded [N]``: frames with the line of sight."""

import numpy as np
import pytest

pytest.importorskip("meshcat", reason="the viewer needs meshcat: pip install 'meshcat>=0.3.2'")

import babbling  # noqa: E402
from babbling.config import BabblingConfig  # noqa: E402
from babbling.observation import FrameStatus, ObservationConfig  # noqa: E402
from eval.cli import main  # noqa: E402
from eval.report.sight_scene import occluded_frames, true_postures  # noqa: E402
from nao_kin import get_body  # noqa: E402
from nao_kin.occlusion import first_occluder, occluders  # noqa: E402
from nao_kin.viewer import scene as vs  # noqa: E402
from nao_kin.viewer import scene_commands  # noqa: E402
from nao_kin.viewer import sight as sg  # noqa: E402
from nao_kin.viewer.legend import LEGEND_PATH  # noqa: E402


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    """A session with occlusion on (it has occluded frames) and one with it off."""
    folder = tmp_path_factory.mktemp("sight")
    on = BabblingConfig(observation=ObservationConfig(occlusion=True))
    ds = babbling.babble(minutes=0.5, seed=0, config=on)
    ds.save(folder / "occ.parquet")
    babbling.babble(minutes=0.1, seed=0).save(folder / "plain.parquet")
    return {"ds": ds, "occ": folder / "occ.parquet", "plain": folder / "plain.parquet"}


def _page(tmp_path, *args):
    out = tmp_path / "page.html"
    assert main(["view", *map(str, args), "--static", str(out)]) == 0
    return scene_commands(out.read_text())


def _line_colors(cmds):
    """Overlay name -> colour of each drawn line of sight."""
    return {c["path"].split("/")[3]: c["object"]["materials"][0]["color"] for c in cmds
            if c["type"] == "set_object" and c["path"].endswith("/line")
            and c["path"].split("/")[3] in (sg.BLOCKED, sg.CLEAR)}


def _legend(cmds):
    return [e["label"] for e in [c for c in cmds if c["type"] == "set_property"
                                 and c["path"] == LEGEND_PATH][-1]["value"]]


def test_true_postures_are_those_the_markers_were_computed_from(files):
    ds, nao = files["ds"], get_body("nao")
    arm, head = true_postures(ds)
    np.testing.assert_allclose(nao.marker_position(arm), ds.frames.marker_true_m, atol=1e-12)
    # and the detector's OCCLUDED frames are exactly where the occlusion test finds an object
    hidden = first_occluder(nao, arm, head) >= 0
    status = np.asarray(ds.frames.status)
    assert (status == FrameStatus.OCCLUDED).any()
    np.testing.assert_array_equal(hidden[status == FrameStatus.OCCLUDED], True)
    assert not hidden[status == FrameStatus.DETECTED].any()


def test_an_occluded_frame_is_red_with_first_occluders_object(files, tmp_path):
    ds, nao = files["ds"], get_body("nao")
    k = int(occluded_frames(ds)[0])
    arm, head = true_postures(ds)
    name = occluders(nao).names[int(first_occluder(nao, arm[k], head[k]))]
    cmds = _page(tmp_path, "--dataset", files["occ"], "--frame", k)
    assert _line_colors(cmds) == {sg.BLOCKED: vs.rgb_int(sg.SIGHT_BLOCKED_COLOR)}
    labels = _legend(cmds)
    assert f"hides the marker: {name}" in labels
    assert any(f"frame {k} " in label and "occluded" in label for label in labels)
    assert not [c for c in cmds if c["type"] == "set_animation"]


def test_a_detected_frame_is_green_without_occluder(files, tmp_path):
    ds = files["ds"]
    k = int(np.flatnonzero(np.asarray(ds.frames.status) == FrameStatus.DETECTED)[0])
    cmds = _page(tmp_path, "--dataset", files["occ"], "--frame", k)
    assert _line_colors(cmds) == {sg.CLEAR: vs.rgb_int(sg.SIGHT_CLEAR_COLOR)}
    assert not [label for label in _legend(cmds) if label.startswith("hides the marker")]


def test_the_first_occluded_frames_are_animated_with_their_occluders(files, tmp_path):
    ds, nao = files["ds"], get_body("nao")
    picked = occluded_frames(ds)[:3]
    arm, head = true_postures(ds)
    names = {occluders(nao).names[i] for i in first_occluder(nao, arm[picked], head[picked])}
    cmds = _page(tmp_path, "--dataset", files["occ"], "--occluded", 3)
    assert _line_colors(cmds) == {sg.BLOCKED: vs.rgb_int(sg.SIGHT_BLOCKED_COLOR)}
    assert {label.split(": ", 1)[1] for label in _legend(cmds)
            if label.startswith("hides the marker")} == names
    clips = {a["path"] for c in cmds if c["type"] == "set_animation" for a in c["animations"]}
    assert f"/meshcat/overlays/{sg.BLOCKED}" in clips and "/meshcat/nao/visuals/LHand_0" in clips


@pytest.mark.parametrize("which, args, match", [
    ("occ", ["--frame", "100000"], "--frame 100000 is outside dataset"),
    ("plain", ["--occluded"], "has no occluded frame"),
    (None, ["--occluded", "2"], "--occluded shows frames of a dataset; give it with --dataset"),
    ("occ", ["--occluded", "0"], "argument --occluded"),
    ("occ", ["--frame", "1", "--occluded"], "not allowed with argument"),
])
def test_bad_frame_options_exit_2_in_one_line(files, tmp_path, capsys, which, args, match):
    dataset = [] if which is None else ["--dataset", str(files[which])]
    out = tmp_path / "never.html"
    try:
        code = main(["view", *dataset, *args, "--static", str(out)])
    except SystemExit as exc:  # the parser's own errors
        code = exc.code
    assert code == 2
    err = capsys.readouterr().err
    assert match in err and err.count("\n") == 1
    assert not out.exists()
