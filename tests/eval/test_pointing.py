"""The pointing experiment: logging until n_detected, lost frames, both readings, determinism."""

import csv
import io
import math

import numpy as np
import pytest

from babbling import ObservationConfig, Observer, babble
from babbling.errors import DataError
from babbling.observation import FrameStatus
from babbling.person import PAPER_DETECTED, PersonConfig
from eval.errors import EvalInputError
from eval.experiments.pointing import (
    CAMERA_RATE_HZ,
    arm_reach_m,
    pointing_observation,
    run_pointing,
    without_occlusion,
)
from eval.experiments.pointing_result import LOST_STATUSES, READINGS, TTEST_READING
from eval.experiments.training import train_pair
from nao_kin import get_body
from som import MapSize, TrainingConfig

#: Small maps trained briefly: the experiment's logic, not the maps' quality, is under test.
TINY = TrainingConfig(n_iterations=400)


@pytest.fixture(scope="module")
def models():
    body = get_body("nao")
    ds = babble(1.5, seed=11, body=body)
    large = train_pair(ds.X, ds.Y, MapSize.parse("4x4"), seed=0, training=TINY)
    small = train_pair(ds.X, ds.Y, MapSize.parse("2x2"), seed=0, training=TINY)
    return body, large, small


@pytest.fixture(scope="module")
def default_run(models):
    body, large, small = models
    return run_pointing(body, large, small, seed=0)


def test_the_default_logs_until_1401_detections_so_df_is_1400(default_run):
    s = default_run.summary()
    assert PersonConfig().n_detected == PAPER_DETECTED == 1401
    assert s["n_detected"] == 1401
    for reading in READINGS:
        assert s["readings"][reading]["ttest"]["df"] == 1400
    assert s["ttest"]["df"] == 1400
    assert default_run.detected[-1]  # the run ends on its 1,401st detection
    assert s["stop"] == {"rule": "n_detected", "n_detected": 1401,
                         "max_frames": PersonConfig().max_frames,
                         "rate_hz": PersonConfig().rate_hz}


def test_the_count_option_sets_df_and_a_shorter_run_is_the_start_of_a_longer(models,
                                                                              default_run):
    body, large, small = models
    short = run_pointing(body, large, small, seed=0, person=PersonConfig(n_detected=101))
    s = short.summary()
    assert s["n_detected"] == 101 and s["ttest"]["df"] == 100
    assert s["readings"]["winner"]["ttest"]["df"] == 100
    n = short.n_frames
    assert n < default_run.n_frames
    np.testing.assert_array_equal(short.target_true_m, default_run.target_true_m[:n])
    np.testing.assert_array_equal(short.target_obs_m, default_run.target_obs_m[:n])
    np.testing.assert_array_equal(short.status, default_run.status[:n])
    for tag in short.tracks:
        np.testing.assert_array_equal(short.tracks[tag].q, default_run.tracks[tag].q[:n])


def test_the_cap_changes_nothing_until_it_is_hit(models):
    body, large, small = models
    person = PersonConfig(n_detected=60)
    a = run_pointing(body, large, small, seed=2, person=person)
    b = run_pointing(body, large, small, seed=2, person=person.replace(max_frames=5000))
    assert a.to_csv() == b.to_csv()


def test_hitting_the_cap_is_a_clear_error(models):
    body, large, small = models
    far = PersonConfig(n_detected=20, max_frames=40, radius_m=(3.0, 4.0))  # beyond the depth
    with pytest.raises(EvalInputError, match=r"detected on only \d+ of the 40 frames.*max_frames"):
        run_pointing(body, large, small, seed=0, person=far)


def test_lost_frames_add_up_by_cause(default_run):
    s = default_run.summary()
    assert set(s["lost"]) == {st.name.lower() for st in LOST_STATUSES}
    assert sum(s["lost"].values()) == s["n_lost"] == s["n_frames"] - s["n_detected"]
    for st in LOST_STATUSES:
        assert s["lost"][st.name.lower()] == int((default_run.status == st).sum())
    assert (default_run.detected == (default_run.status == FrameStatus.DETECTED)).all()
    assert s["n_lost"] > 0  # the scene loses frames (the object leaves the view)


def test_both_readings_with_their_own_paired_t_tests(default_run):
    from scipy import stats

    s = default_run.summary()
    large, small = default_run.maps
    d = default_run.detected
    assert s["ttest_reading"] == TTEST_READING == "posture"
    assert s["ttest"] == s["readings"]["posture"]["ttest"]
    for reading in READINGS:
        t = s["readings"][reading]["ttest"]
        e = default_run.reading_errors(reading)
        ref = stats.ttest_rel(e[small][d], e[large][d])
        assert (t["a"], t["b"]) == (small, large)
        assert t["t"] == pytest.approx(ref.statistic) and t["p"] == pytest.approx(ref.pvalue)
        for tag in e:
            assert s["readings"][reading]["models"][tag]["all"]["mean"] == pytest.approx(
                np.mean(e[tag][d]))
    assert set(s["readings"]["winner"]["models"]) == {large, small}  # the IK has no map
    assert s["readings"]["posture"]["models"]["ik"]["all"] == s["models"]["ik"]["all"]["error_mm"]
    # the two readings are different measures
    assert s["readings"]["winner"]["ttest"]["t"] != s["readings"]["posture"]["ttest"]["t"]


def test_the_winner_reading_is_the_input_maps_quantization(models, default_run):
    body, large, small = models
    d = default_run.detected
    seen = default_run.target_obs_m[d]
    for tag, model in zip(default_run.maps, (large, small), strict=True):
        w = default_run.winners[tag]
        np.testing.assert_allclose(w.error_mm[d], 1000.0 * model.input_distance(seen),
                                   rtol=1e-12, atol=1e-9)
        np.testing.assert_array_equal(w.winner_m[d],
                                      model.input_weights_[model.input_winner(seen)])
        assert np.isnan(w.error_mm[~d]).all()
    # the posture reading is the marker at the chosen posture, by forward kinematics
    q = default_run.tracks[default_run.maps[0]].q[d]
    np.testing.assert_allclose(default_run.tracks[default_run.maps[0]].reached_m[d],
                               body.marker_position(q), atol=1e-12)


def test_distances_and_the_share_within_reach(models, default_run):
    body = models[0]
    s = default_run.summary()
    r = np.linalg.norm(default_run.target_true_m - body.shoulder_position, axis=-1)
    np.testing.assert_allclose(default_run.distance_m, r)
    dist = s["distance_m"]
    assert dist["arm_reach_m"] == arm_reach_m(body)
    assert dist["within_arm_reach_share"] == pytest.approx(np.mean(r <= arm_reach_m(body)))
    assert dist["all"]["n"] == s["n_frames"] and dist["detected"]["n"] == s["n_detected"]
    assert s["within_reach_share"] == pytest.approx(s["n_within_reach"] / s["n_detected"])
    lo, hi = PersonConfig().radius_m
    assert lo - 1e-9 <= r.min() and r.max() <= hi + 1e-9
    assert s["person"] == PersonConfig().to_dict()


def test_same_seed_same_frames_other_seed_other_frames(models, default_run):
    body, large, small = models
    again = run_pointing(body, large, small, seed=0)
    assert again.to_csv() == default_run.to_csv()
    assert again.summary() == default_run.summary()
    other = run_pointing(body, large, small, seed=1, person=PersonConfig(n_detected=101))
    n = other.n_frames
    assert not np.array_equal(other.target_true_m, default_run.target_true_m[:n])


def test_a_fixed_length_run_logs_exactly_n_frames(models):
    body, large, small = models
    run = run_pointing(body, large, small, seed=0,
                       person=PersonConfig(n_frames=150, duration_s=30.0))
    s = run.summary()
    assert s["n_frames"] == 150 and s["ttest"]["df"] == s["n_detected"] - 1
    assert s["stop"]["rule"] == "n_frames" and s["stop"]["n_detected"] is None
    assert s["stop"]["rate_hz"] == pytest.approx(5.0)


def test_the_csv_names_columns_for_what_they_hold(default_run):
    rows = list(csv.DictReader(io.StringIO(default_run.to_csv())))
    header = set(rows[0])
    large, small = default_run.maps
    assert not any("_hand_" in c for c in header)
    for tag in (large, small, "ik"):
        assert {f"{tag}_marker_{a}_m" for a in "xyz"} <= header
        assert {f"{tag}_q0", f"{tag}_error_mm", f"{tag}_pointing_deg"} <= header
    for tag in (large, small):
        assert {f"{tag}_winner_x_m", f"{tag}_winner_error_mm"} <= header
    assert "ik_winner_error_mm" not in header
    assert len(rows) == default_run.n_frames
    names = [r["status"] for r in rows]
    assert set(names) <= {st.name.lower() for st in FrameStatus}
    assert sum(n == "detected" for n in names) == 1401
    i = int(np.flatnonzero(default_run.detected)[5])
    assert float(rows[i][f"{small}_winner_error_mm"]) == pytest.approx(
        default_run.winners[small].error_mm[i])
    assert rows[int(np.flatnonzero(~default_run.detected)[0])][f"{small}_error_mm"] == ""


def test_models_of_one_size_are_refused(models):
    body, large, _ = models
    with pytest.raises(EvalInputError, match="differ in map size"):
        run_pointing(body, large, large, seed=0, person=PersonConfig(n_detected=10))


def test_paper_figures_come_with_the_paper_sizes_only(default_run):
    from eval.experiments.pointing_result import paper_figures

    assert default_run.summary()["paper"] is None  # 4x4 and 2x2 are not in the paper
    both = paper_figures("nao", ("15x15", "5x5"))
    assert both["df"] == 1400 and set(both["models"]) == {"15x15", "5x5"}
    one = paper_figures("nao", ("12x12", "5x5"))
    assert set(one["models"]) == {"5x5"} and "t" not in one
    assert paper_figures("romeo", ("15x15", "5x5")) is None
    assert math.isfinite(both["t"])


def test_an_observer_with_occlusion_on_watches_the_object_without_it(models):
    """The pointing arm depends on the detections: the object's occlusion is switched off."""
    body, large, small = models
    on = ObservationConfig(occlusion=True)
    assert pointing_observation(body, on).occlusion is False
    observer_on = Observer(on, frame_rate_hz=CAMERA_RATE_HZ, body=body)
    assert observer_on.occluders is not None
    with pytest.raises(DataError, match="q_arm"):  # what the experiment no longer meets
        observer_on.observe(np.full((2, 3), 0.2), rng=np.random.default_rng(0))
    assert without_occlusion(observer_on).occluders is None
    person = PersonConfig(n_detected=101)
    got = run_pointing(body, large, small, seed=4, person=person, observer=observer_on)
    off = Observer(ObservationConfig(), frame_rate_hz=CAMERA_RATE_HZ, body=body)
    want = run_pointing(body, large, small, seed=4, person=person, observer=off)
    assert got.to_csv() == want.to_csv()
