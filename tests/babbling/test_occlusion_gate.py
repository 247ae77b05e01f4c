"""The occlusion gate inside the tracking loop: status OCCLUDED, against the stand-alone test."""

import numpy as np
import pytest

from babbling import BabblingConfig
from babbling.config import ObservationConfig
from babbling.errors import DataError
from babbling.observation import FrameStatus, Observer
from babbling.reference import babble_frames_per_frame
from babbling.session import babble, draw_session
from babbling.strategies import get_strategy
from nao_kin.bodies import get_body
from nao_kin.occlusion import first_occluder
from nao_kin.occlusion import reference as ref

ON = BabblingConfig(observation=ObservationConfig(occlusion=True))
#: Frames that passed the depth, image and angle gates.
PASSED = (FrameStatus.DETECTED, FrameStatus.DROPOUT, FrameStatus.OUTLIER, FrameStatus.OCCLUDED)


def _q_true(frames, config):
    """The real arm postures: the commands delayed by the arm's lag."""
    cmd = frames.arm_cmd_rad
    k = np.maximum(np.arange(len(cmd)) - config.arm_lag_frames, 0)
    return cmd[k]


def _check_against_stand_alone(body, data, config):
    f = data.frames
    passed = np.isin(f.status, PASSED)
    hidden = first_occluder(body, _q_true(f, config)[passed], f.head_true_rad[passed]) >= 0
    assert np.array_equal(f.status[passed] == FrameStatus.OCCLUDED, hidden)
    return hidden


@pytest.fixture(scope="module")
def nao():
    return get_body("nao")


@pytest.fixture(scope="module")
def session_on(nao):
    return babble(10.0, seed=1, body=nao, config=ON)


def test_occluded_frames_are_those_the_stand_alone_test_hides(nao, session_on):
    hidden = _check_against_stand_alone(nao, session_on, ON)
    assert hidden.any() and not hidden.all()  # both answers occur: the test can fail


def test_off_is_the_default_and_on_differs_only_by_occluded_frames(nao, session_on):
    off = babble(10.0, seed=1, body=nao)
    assert off.config.observation.occlusion is False
    s_on, s_off = session_on.frames.status, off.frames.status
    first = int(np.argmax(s_on == FrameStatus.OCCLUDED))
    # up to the first occluded frame everything is the same; there, off saw the marker
    assert np.array_equal(s_on[:first], s_off[:first])
    assert s_off[first] in (FrameStatus.DETECTED, FrameStatus.DROPOUT)
    assert np.array_equal(session_on.frames.head_true_rad[:first + 1],
                          off.frames.head_true_rad[:first + 1])


def test_same_seed_same_bytes(nao, session_on):
    # the loop runs in one piece (the gate places the shapes per frame: no chunks)
    again = babble(10.0, seed=1, body=nao, config=ON)
    assert again.fingerprint() == session_on.fingerprint()


def test_fast_loop_matches_the_per_frame_reference_with_occlusion(nao, session_on):
    s = get_strategy("random_targets").bind(nao)
    config = ON.bind(nao)
    n = 18_000  # the session_on fixture's frames: a few dozen occluded ones
    observer = Observer(config.observation, config.tracking, config.frame_rate_hz, nao)
    draws = draw_session(n, 1, s, config, observer, nao)
    slow = babble_frames_per_frame(draws, config, s.continuous, nao)
    fast = session_on.frames
    assert (fast.status == FrameStatus.OCCLUDED).any() and (fast.status == 0).any()
    assert np.array_equal(fast.status, slow.status)
    np.testing.assert_allclose(fast.head_true_rad, slow.head_true_rad, atol=1e-9)


@pytest.mark.parametrize("name", ("nao", "pr2", "romeo", "talos", "tiago"))
def test_every_body_babbles_with_occlusion_on(name):
    body = get_body(name)
    data = babble(0.2, seed=2, body=body, config=ON)
    assert set(np.unique(data.frames.status)) <= {int(c) for c in FrameStatus}
    _check_against_stand_alone(body, data, ON.bind(body))


def _certain_postures(body):
    """A posture coal finds deeply hidden (>= 5 mm inside) and one clear by >= 5 mm."""
    rng = np.random.default_rng(4)
    q_arm = rng.uniform(body.arm_lower, body.arm_upper, (400, body.n_arm))
    q_head = body.look_at(body.marker_position(q_arm))[0]
    dist = ref.segment_distances(body, q_arm, q_head).min(axis=1)
    return q_arm[np.argmax(dist < -5e-3)], q_arm[np.argmax(dist > 5e-3)]


def test_observer_hides_a_certainly_hidden_marker_and_sees_a_clear_one(nao):
    hidden, clear = _certain_postures(nao)
    observer = Observer(ObservationConfig(occlusion=True, dropout_base=0.0), body=nao)
    for q, want in ((hidden, FrameStatus.OCCLUDED), (clear, FrameStatus.DETECTED)):
        q_arm = np.repeat(q[None], 5, axis=0)
        p = nao.marker_position(q_arm)
        obs = observer.observe(p, None, rng=np.random.default_rng(0), q_arm=q_arm,
                               continuous=False)
        assert (obs.status == want).all()


def test_occlusion_needs_the_arm_posture(nao):
    observer = Observer(ObservationConfig(occlusion=True), body=nao)
    with pytest.raises(DataError, match="q_arm"):
        observer.observe(np.full((3, 3), 0.2), rng=np.random.default_rng(0))
