"""Real robot logs: from_arrays and from_csv bring them in with the same validation."""

import numpy as np
import pytest

from babbling.dataset import BabblingDataset
from babbling.errors import DataError, DatasetFileError
from babbling.frames import BodyLayout
from babbling.logs import csv_columns
from babbling.observation import FrameStatus
from nao_kin import ARM_JOINTS

CSV_COLUMNS = csv_columns(ARM_JOINTS)


@pytest.fixture(scope="module")
def limits(nao):
    """The Nao's arm limits, (4, 2) rad."""
    return np.column_stack([nao.arm_lower, nao.arm_upper])

LOW = np.array([-0.5, 0.0, 0.6, -1.4])
HIGH = np.array([0.3, 0.6, 1.2, -0.2])


def log(n=40, seed=0):
    rng = np.random.default_rng(seed)
    return rng.uniform(0.05, 0.2, (n, 3)), rng.uniform(LOW, HIGH, (n, 4))


def test_from_arrays_gives_x_and_y():
    p, q = log()
    ds = BabblingDataset.from_arrays(p, q)
    assert np.array_equal(ds.X, p) and np.array_equal(ds.Y, q)
    assert ds.source == "real" and ds.detection_rate == 1.0
    assert ds.body_name == "nao" and ds.arm_joints == ARM_JOINTS
    assert ds.frames.t_s[1] == pytest.approx(1 / 30)
    assert np.isnan(ds.frames.marker_true_m).all()  # unknown, not invented


def test_undetected_rows_may_hold_nan():
    p, q = log()
    det = np.ones(len(p), bool)
    det[::3] = False
    p[~det] = np.nan
    ds = BabblingDataset.from_arrays(p, q, np.arange(len(p)) * 0.04, detected=det)
    assert ds.n_detections == det.sum()
    assert np.isfinite(ds.X).all()
    assert (ds.frames.status[~det] == FrameStatus.UNKNOWN).all()
    assert ds.first_fraction(0.5).n_detections == round(0.5 * det.sum())


def test_units_are_converted():
    p, q = log()
    ds = BabblingDataset.from_arrays(p * 1000, np.degrees(q), length_unit="mm",
                                     angle_unit="deg")
    np.testing.assert_allclose(ds.X, p, atol=1e-15)
    np.testing.assert_allclose(ds.Y, q, atol=1e-15)


def test_angles_at_the_stops_are_clamped(limits):
    p, q = log()
    q[0, 3] = -0.0349 + 0.01  # LElbowRoll a little past its limit (sensor round-off)
    ds = BabblingDataset.from_arrays(p, q, limits_rad=limits)
    assert ds.Y[0, 3] == pytest.approx(-0.0349)
    assert BabblingDataset.from_arrays(p, q).Y[0, 3] == q[0, 3]  # no limits, no clamping


def test_another_body_s_log_is_named_by_its_layout(tmp_path):
    layout = BodyLayout("arm5", ("a", "b", "c", "d", "e"), ("pan", "tilt"))
    rng = np.random.default_rng(1)
    p, q = rng.uniform(0.1, 0.5, (30, 3)), rng.uniform(-1, 1, (30, 5))
    ds = BabblingDataset.from_arrays(p, q, layout=layout)
    assert ds.body_name == "arm5" and ds.arm_joints == layout.arm_joints
    assert ds.frames.head_meas_rad.shape == (30, 2)
    header = [csv_columns(layout.arm_joints)[k] for k in ("marker_x", "marker_y", "marker_z",
                                                           *layout.arm_joints)]
    assert header[3:] == [f"meas_{j}_rad" for j in layout.arm_joints]
    path = write_csv(tmp_path / "arm5.csv", header, np.column_stack([p, q]))
    back = BabblingDataset.from_csv(path, layout=layout)
    np.testing.assert_array_equal(back.Y, q)
    assert back.layout == layout
    with pytest.raises(DataError, match=r"shape \(n, 5\)"):
        BabblingDataset.from_arrays(p, q[:, :4], layout=layout)


def test_degrees_are_caught_without_limits():
    p, q = log()
    with pytest.raises(DataError, match="beyond 2 pi.*degrees"):
        BabblingDataset.from_arrays(p, np.degrees(q))


@pytest.mark.parametrize(
    ("change", "words"),
    [
        (lambda p, q, t: (p[:, :2], q, t), r"shape \(n, 3\)"),
        (lambda p, q, t: (p, q[:, :3], t), r"shape \(n, 4\)"),
        (lambda p, q, t: (p[:0], q[:0], None), "n >= 1"),
        (lambda p, q, t: (p[:-1], q, t), "rows"),
        (lambda p, q, t: (np.where(np.arange(40)[:, None] == 5, np.nan, p), q, t), "row 5"),
        (lambda p, q, t: (p, np.where(np.arange(40)[:, None] == 7, np.inf, q), t), "row 7"),
        (lambda p, q, t: (p, q, t[::-1].copy()), "increase strictly"),
        (lambda p, q, t: (p, q, np.r_[t[:10], t[9], t[11:]]), "row 10"),
        (lambda p, q, t: (p, q, t[:5]), "shape"),
        (lambda p, q, t: (p * 1000, q, t), "millimetres"),
        (lambda p, q, t: (p, np.degrees(q), t), "degrees"),
        (lambda p, q, t: (p, q + np.array([0, 0, 0, 1.5]), t), "LElbowRoll"),
        (lambda p, q, t: ("abc", q, t), "numeric"),
    ],
)
def test_from_arrays_rejects_bad_logs(change, words, limits):
    p, q = log()
    t = np.arange(40) / 30.0
    p2, q2, t2 = change(p, q, t)
    with pytest.raises(DataError, match=words):
        BabblingDataset.from_arrays(p2, q2, t2, limits_rad=limits)


def test_from_arrays_rejects_bad_options():
    p, q = log()
    with pytest.raises(DataError, match="length_unit"):
        BabblingDataset.from_arrays(p, q, length_unit="cm")
    with pytest.raises(DataError, match="detected"):
        BabblingDataset.from_arrays(p, q, detected=np.full(40, 2))
    with pytest.raises(DataError, match="limits_rad"):
        BabblingDataset.from_arrays(p, q, limits_rad=np.zeros((3, 2)))


def write_csv(path, header, rows):
    lines = [",".join(header)] + [",".join(repr(float(v)) for v in r) for r in rows]
    path.write_text("\n".join(lines) + "\n")
    return path


def test_from_csv_with_the_default_columns(tmp_path):
    p, q = log()
    t = np.arange(40) / 30.0
    header = [CSV_COLUMNS[k] for k in ("t", "marker_x", "marker_y", "marker_z", *ARM_JOINTS)]
    path = write_csv(tmp_path / "log.csv", header, np.column_stack([t, p, q]))
    ds = BabblingDataset.from_csv(path)
    np.testing.assert_array_equal(ds.X, p)
    np.testing.assert_array_equal(ds.Y, q)
    np.testing.assert_array_equal(ds.frames.t_s, t)


def test_a_dataset_exported_to_csv_reads_back(tmp_path):
    from babbling.session import babble

    ds = babble(0.5, seed=2)
    cols = ds.columns()
    keys = ["t_s", "marker_est_x_m", "marker_est_y_m", "marker_est_z_m",
            *[f"meas_{j}_rad" for j in ARM_JOINTS], "detected"]
    rows = np.column_stack([cols[k].astype(float) for k in keys])
    back = BabblingDataset.from_csv(write_csv(tmp_path / "export.csv", keys, rows))
    np.testing.assert_array_equal(back.X, ds.X)
    np.testing.assert_array_equal(back.Y, ds.Y)
    assert back.n_frames == ds.n_frames and back.n_detections == ds.n_detections


def test_from_csv_with_my_own_names_and_units(tmp_path):
    p, q = log()
    header = ["x_mm", "y_mm", "z_mm", "sp", "sr", "ey", "er"]
    path = write_csv(tmp_path / "mine.csv", header, np.column_stack([p * 1000, q]))
    names = dict(zip(["marker_x", "marker_y", "marker_z", *ARM_JOINTS], header, strict=True))
    ds = BabblingDataset.from_csv(path, columns=names, length_unit="mm")
    np.testing.assert_allclose(ds.X, p, atol=1e-15)
    assert ds.frames.t_s[-1] == pytest.approx(39 / 30)


def test_from_csv_errors(tmp_path):
    p, q = log()
    path = write_csv(tmp_path / "short.csv", ["a", "b"], np.zeros((3, 2)))
    with pytest.raises(DataError, match="lacks column.*header is"):
        BabblingDataset.from_csv(path)
    with pytest.raises(DataError, match="unknown column keys"):
        BabblingDataset.from_csv(path, columns={"hand_x": "a"})
    with pytest.raises(DatasetFileError, match="does not exist"):
        BabblingDataset.from_csv(tmp_path / "missing.csv")
    text = tmp_path / "text.csv"
    text.write_text("marker_est_x_m,marker_est_y_m,marker_est_z_m," +
                    ",".join(f"meas_{j}_rad" for j in ARM_JOINTS) + "\n" +
                    "a,b,c,d,e,f,g\n")
    with pytest.raises(DataError, match="not numeric"):
        BabblingDataset.from_csv(text)
