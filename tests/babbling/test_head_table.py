"""The yaw-dependent head pitch table in the tracking loop (TrackingConfig.yaw_dependent_pitch)."""

import numpy as np
import pytest

from babbling import BabblingConfig
from babbling.config import ObservationConfig, TrackingConfig
from babbling.observation import Observer
from babbling.reference import babble_frames_per_frame
from babbling.session import babble, draw_session
from babbling.strategies import get_strategy
from nao_kin.bodies import get_body
from nao_kin.gaze.pitch_limits import NAO_V5

MINUTES = 2.0
ON = BabblingConfig(tracking=TrackingConfig(yaw_dependent_pitch=True))
#: Starts far yawed and tilted (outside the table), searches often, at a search posture
#: outside the table too: every place the table applies is exercised.
FAR = BabblingConfig(
    tracking=TrackingConfig(yaw_dependent_pitch=True, on_lost="search", search_delay_s=0.1,
                            initial_posture_rad=(1.6, 0.45), search_posture_rad=(1.2, 0.45)),
    observation=ObservationConfig(dropout_base=0.3))


@pytest.fixture(scope="module")
def nao():
    return get_body("nao")


@pytest.fixture(scope="module")
def sessions(nao):
    return {name: babble(MINUTES, seed=3, body=nao, config=cfg)
            for name, cfg in (("off", BabblingConfig()), ("on", ON), ("far", FAR))}


def _within_box(body, q_head):
    return ((q_head >= body.head_lower) & (q_head <= body.head_upper)).all(axis=1)


@pytest.mark.parametrize("name", ("on", "far"))
def test_every_true_head_posture_lies_within_the_table_and_the_box(nao, sessions, name):
    head = sessions[name].frames.head_true_rad
    assert NAO_V5.contains(head).all()
    assert _within_box(nao, head).all()


def test_the_table_changes_a_session_whose_head_leaves_it(sessions):
    off, on = sessions["off"].frames, sessions["on"].frames
    outside = ~NAO_V5.contains(off.head_true_rad)
    assert outside.any()  # the default head does leave the table: the option matters
    first = int(np.argmax(outside))
    # the same up to the first frame where the unlimited head leaves the table
    np.testing.assert_array_equal(on.head_true_rad[:first], off.head_true_rad[:first])
    assert not np.array_equal(on.head_true_rad, off.head_true_rad)
    assert sessions["on"].fingerprint() != sessions["off"].fingerprint()


def test_the_initial_and_search_postures_are_clipped_to_the_table(nao, sessions):
    head = sessions["far"].frames.head_true_rad
    lo, hi = NAO_V5.bounds(1.6)
    np.testing.assert_allclose(head[0], [1.6, hi], atol=1e-12)
    observer = Observer(FAR.observation, FAR.tracking, FAR.frame_rate_hz, nao)
    np.testing.assert_allclose(observer.search_posture(), [1.2, NAO_V5.bounds(1.2)[1]],
                               atol=1e-12)
    assert observer.params(True, True).yaw_dependent_pitch


@pytest.mark.parametrize("name", ("on", "far"))
def test_fast_loop_equals_the_per_frame_reference_with_the_table(nao, sessions, name):
    config = {"on": ON, "far": FAR}[name].bind(nao)
    s = get_strategy("random_targets").bind(nao)
    fast = sessions[name].frames
    n = fast.status.shape[0]
    observer = Observer(config.observation, config.tracking, config.frame_rate_hz, nao)
    draws = draw_session(n, 3, s, config, observer, nao)
    slow = babble_frames_per_frame(draws, config, s.continuous, nao)
    assert np.array_equal(fast.status, slow.status)
    for col in ("head_true_rad", "head_meas_rad", "marker_est_m", "uv_px"):
        np.testing.assert_allclose(getattr(fast, col), getattr(slow, col), atol=1e-9,
                                   err_msg=col)


def test_off_and_a_body_without_a_table_are_bit_identical():
    assert TrackingConfig().yaw_dependent_pitch is False
    tiago = get_body("tiago")
    assert tiago.head_pitch_limits is None
    off = babble(0.2, seed=2, body=tiago)
    on = babble(0.2, seed=2, body=tiago, config=ON)
    for col in ("status", "head_true_rad", "marker_est_m"):
        np.testing.assert_array_equal(getattr(on.frames, col), getattr(off.frames, col))
    observer = Observer(ON.observation, ON.tracking, ON.frame_rate_hz, tiago)
    assert observer.pitch_limits is None and not observer.params(True, True).yaw_dependent_pitch
