"""BabblingDataset and Frames: validation on construction, summaries, workspace measures."""

import numpy as np
import pytest

from babbling.config import TrackingConfig, middle_gaze
from babbling.dataset import BabblingDataset
from babbling.errors import DataError
from babbling.frames import NAO_LAYOUT, BodyLayout, Frames
from babbling.workspace import bounding_box, occupied_voxels
from nao_kin.model import BABBLING_RANGES_RAD


def real_columns(n=5):
    cols = Frames.empty(n, NAO_LAYOUT)
    cols["t_s"] = np.arange(n) * 0.1
    cols["marker_est_m"] = np.full((n, 3), 0.1)
    cols["arm_meas_rad"] = np.tile([0.0, 0.2, 0.8, -0.5], (n, 1))
    return cols


def test_frames_copy_and_freeze_their_input():
    cols = real_columns()
    f = Frames(**cols)
    cols["t_s"][0] = 99.0
    assert f.t_s[0] == 0.0
    with pytest.raises(ValueError):
        f.t_s[0] = 1.0
    assert repr(f) == "Frames(n=5, detected=5)"


def test_frames_check_shapes():
    cols = real_columns()
    cols["uv_px"] = np.zeros((5, 3))
    with pytest.raises(DataError, match=r"uv_px must have shape \(n, 2\)"):
        Frames(**cols)
    cols = real_columns()
    cols["depth_m"] = np.zeros(4)
    with pytest.raises(DataError, match="4 rows"):
        Frames(**cols)
    with pytest.raises(DataError, match="exactly the arrays"):
        Frames.adopt(t_s=np.zeros(3))
    cols = real_columns()
    cols["arm_cmd_rad"] = np.zeros((5, 3))  # the two arm arrays disagree
    with pytest.raises(DataError, match=r"arm_meas_rad must have shape \(n, 3\)"):
        Frames(**cols)


def test_frames_of_other_widths_and_their_layout():
    layout = BodyLayout("arm7", tuple(f"j{k}" for k in range(7)), ())
    cols = Frames.empty(4, layout)
    assert cols["arm_meas_rad"].shape == (4, 7) and cols["head_meas_rad"].shape == (4, 0)
    cols["t_s"] = np.arange(4.0)
    cols["status"][:] = 5  # not detected (a real log's rows of unknown status)
    f = Frames(**cols)
    assert (f.n_arm, f.n_head) == (7, 0)
    back = Frames.from_columns(f.columns(layout), layout)
    assert back.digest() == f.digest()
    assert "meas_j6_rad" in f.columns(layout)
    with pytest.raises(DataError, match="arm joints"):
        BabblingDataset(f)  # the Nao's layout does not fit
    assert BabblingDataset(f, layout=layout).arm_joints == layout.arm_joints
    with pytest.raises(DataError, match="both arm and head"):
        BodyLayout("x", ("a", "b"), ("b", "c"))
    with pytest.raises(DataError, match="distinct"):
        BodyLayout("x", ("a", "a"), ())


def test_no_nan_reaches_x_or_y():
    cols = real_columns()
    cols["marker_est_m"][2] = np.nan
    with pytest.raises(DataError, match="finite"):
        BabblingDataset(Frames(**cols))
    cols["status"][2] = 5  # flagged as not detected: fine
    ds = BabblingDataset(Frames(**cols), source="real")
    assert ds.n_detections == 4 and np.isfinite(ds.X).all()


def test_frames_must_be_in_time_order():
    cols = real_columns()
    cols["t_s"][3] = cols["t_s"][1]
    with pytest.raises(DataError, match="time order"):
        BabblingDataset(Frames(**cols))


def test_dataset_checks_its_fields():
    f = Frames(**real_columns())
    with pytest.raises(DataError, match="source"):
        BabblingDataset(f, source="simulated")
    with pytest.raises(DataError, match="seed"):
        BabblingDataset(f, seed="0")
    with pytest.raises(DataError, match="config"):
        BabblingDataset(f, config={"frame_rate_hz": 30})
    with pytest.raises(DataError, match="frames"):
        BabblingDataset(np.zeros(5))


def test_summary_and_repr(session10):
    s = session10.summary()
    assert s.n_frames == session10.n_frames and s.n_detections == session10.n_detections
    assert sum(s.status_counts.values()) == s.n_frames
    assert s.duration_s == pytest.approx(600.0)
    lo, hi = np.array(s.bbox_min_m), np.array(s.bbox_max_m)
    assert (lo < hi).all() and (hi - lo < 0.4).all()
    assert "random_targets" in repr(session10) and "seed=1" in repr(session10)
    assert "body='nao'" in repr(session10)
    assert session10.X.flags.writeable is False


def test_workspace_measures():
    p = np.array([[0.001, 0.001, 0.001], [0.002, 0.003, 0.004], [0.015, 0.0, 0.0],
                  [-0.001, 0.0, 0.0]])
    assert occupied_voxels(p) == 3
    assert occupied_voxels(p, voxel_m=1.0) == 2
    assert occupied_voxels(np.zeros((0, 3))) == 0
    lo, hi = bounding_box(p)
    np.testing.assert_array_equal(lo, [-0.001, 0.0, 0.0])
    np.testing.assert_array_equal(hi, [0.015, 0.003, 0.004])
    assert np.isnan(bounding_box(np.zeros((0, 3)))[0]).all()


def test_default_search_posture_looks_at_the_middle_of_the_default_ranges(nao):
    centre = np.mean(BABBLING_RANGES_RAD, axis=1)
    want, _ = nao.look_at(nao.marker_pose(centre)[:3, 3])
    got = TrackingConfig().bind(nao).search_posture_rad
    assert got == middle_gaze(nao)
    np.testing.assert_allclose(got, want, atol=0.005)


def test_file_columns_cover_every_field():
    assert set(NAO_LAYOUT.columns()) == {f for f in Frames.__dataclass_fields__}


def test_the_dataset_names_its_body(session10):
    assert session10.body_name == "nao"
    assert session10.arm_joints == ("LShoulderPitch", "LShoulderRoll", "LElbowYaw",
                                    "LElbowRoll")
    assert session10.head_joints == ("HeadYaw", "HeadPitch")
    assert session10.metadata()["body"] == NAO_LAYOUT.to_dict()
