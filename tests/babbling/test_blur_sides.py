"""The blur measured against the marker's size in the image (``blur_scale_sides``)."""

import numpy as np

from babbling import BabblingConfig, ObservationConfig, babble
from babbling.observation import FrameStatus, Observer
from babbling.reference import babble_frames_per_frame
from babbling.session import draw_session
from babbling.strategies import get_strategy
from nao_kin.bodies import get_body


def _config(sides):
    # a fast babble, so that the blur decides many frames
    return BabblingConfig(observation=ObservationConfig(blur_scale_sides=sides, dropout_base=0.0))


def test_the_loop_and_the_frame_by_frame_reference_agree():
    nao = get_body("nao")
    config = _config(0.05).bind(nao)
    s = get_strategy("random_targets").bind(nao).replace(max_speed_rad_s=2.0)
    observer = Observer(config.observation, config.tracking, config.frame_rate_hz, nao)
    draws = draw_session(400, 4, s, config, observer, nao)
    ref = babble_frames_per_frame(draws, config, s.continuous, nao)
    fast = babble(400 / 1800, seed=4, strategy=s, config=config).frames
    assert np.array_equal(fast.status, ref.status)
    assert (fast.status == FrameStatus.DROPOUT).any() and fast.detected.any()
    np.testing.assert_allclose(fast.marker_est_m, ref.marker_est_m, atol=1e-9)


def test_a_far_marker_is_blurred_more_in_sides_than_a_near_one_at_the_same_image_speed():
    obs = ObservationConfig(blur_scale_sides=0.1)
    f = 550.0
    near, far = obs.blur_ratio(10.0, 0.15, f), obs.blur_ratio(10.0, 0.45, f)
    assert np.isclose(far, 3 * near)  # the far marker is a third as large in the image
    assert ObservationConfig().blur_ratio(10.0, 0.45, f) == 10.0 / 12.0  # pixels: no depth
