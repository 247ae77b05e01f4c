"""Closed-form arm IK: FK then IK round-trips exactly, in the limits, by the stated criterion."""

import dataclasses

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_kin import InputError, JointLimitError, NaoKinError, URDFError, solve_ik
from nao_kin.ik import NEAREST, POINTING, REACHED, REST_POSTURE, IKResult, reachable
from nao_kin.ik.geometry import arm_geometry
from nao_kin.ik.search import solve_batch

EXACT_M = 1e-9


def random_arm(nao, n, seed):
    return np.random.default_rng(seed).uniform(nao.arm_lower, nao.arm_upper, (n, 4))


def assert_valid(nao, result):
    """Postures finite and within the limits; the residual is what FK says."""
    q = result.q.reshape(-1, 4)
    assert np.isfinite(q).all()
    assert (q >= nao.arm_lower).all() and (q <= nao.arm_upper).all()
    hand = nao.hand_position(q)
    np.testing.assert_allclose(hand, result.p_hand_torso.reshape(-1, 3), rtol=0, atol=1e-15)


def assert_reached(nao, result, p_torso):
    assert_valid(nao, result)
    assert (result.status == REACHED).all(), np.unique(result.status, return_counts=True)
    error = np.linalg.norm(nao.hand_position(result.q) - p_torso, axis=-1)
    assert error.max() < EXACT_M
    assert result.residual_m.max() < EXACT_M


# ------------------------------------------------------------------- reached
def test_fk_targets_are_all_reached_exactly(nao):
    q0 = random_arm(nao, 20_000, seed=11)
    p = nao.hand_position(q0)
    result = solve_ik(nao, p)
    assert result.q.shape == (20_000, 4) and result.status.shape == (20_000,)
    assert_reached(nao, result, p)


def test_round_trip_agrees_with_pinocchio(nao):
    """The hand of the IK posture, by Pinocchio's own kinematics, is on the target."""
    p = nao.hand_position(random_arm(nao, 300, seed=12))
    result = solve_ik(nao, p)
    model, data = nao.model, nao.model.createData()
    fid = model.getFrameId("LHand")
    for q_full, target in zip(nao.full_configuration(result.q), p, strict=True):
        pin.framesForwardKinematics(model, data, q_full)
        assert np.linalg.norm(data.oMf[fid].translation - target) < EXACT_M


@st.composite
def arm_postures(draw, nao):
    """In-limit postures, with each joint on a limit a quarter of the time."""
    q = []
    for lo, hi in zip(nao.arm_lower, nao.arm_upper, strict=True):
        q.append(draw(st.one_of(st.floats(lo, hi), st.sampled_from([lo, hi]))))
    return np.array(q)


@settings(max_examples=300, deadline=None)
@given(data=st.data())
def test_property_fk_then_ik_reaches(nao, data):
    q0 = data.draw(arm_postures(nao))
    q_pref = data.draw(arm_postures(nao))
    p = nao.hand_position(q0)
    result = solve_ik(nao, p, q_preferred=q_pref)
    assert_reached(nao, result, p)
    # the criterion: no farther from q_preferred than the posture that made the target,
    # up to the grid's resolution of arcs (see docs/ik.md); exact for q_preferred = q0
    tracked = solve_ik(nao, p, q_preferred=q0)
    np.testing.assert_allclose(tracked.q, q0, rtol=0, atol=1e-9)


def test_postures_on_joint_limits(nao):
    """Every combination of lower limit, middle and upper limit of the four joints."""
    levels = np.stack([nao.arm_lower, 0.5 * (nao.arm_lower + nao.arm_upper), nao.arm_upper])
    grid = np.array(np.meshgrid(*[levels[:, j] for j in range(4)], indexing="ij"))
    q0 = grid.reshape(4, -1).T
    assert len(q0) == 81
    p = nao.hand_position(q0)
    assert_reached(nao, solve_ik(nao, p), p)
    np.testing.assert_allclose(solve_ik(nao, p, q_preferred=q0).q, q0, rtol=0, atol=1e-9)


def test_inner_and_outer_radius(nao):
    """Targets on the workspace's inner and outer spheres are reached (arcs of one point)."""
    geometry = arm_geometry(nao)
    r_in, r_out = geometry.radius_range_m
    assert 0.1465 < r_in < 0.1469 and 0.2203 < r_out < 0.2205  # NAO_FACTS: 146.7 / 220.4 mm
    rng = np.random.default_rng(13)
    q0 = np.repeat(geometry.q_radius_extremes, 50, axis=0)
    q0[:, :2] = rng.uniform(nao.arm_lower[:2], nao.arm_upper[:2], (100, 2))
    p = nao.hand_position(q0)
    radius = np.linalg.norm(p - nao.shoulder_position, axis=1)
    np.testing.assert_allclose(radius[:50], r_in, atol=1e-12)
    np.testing.assert_allclose(radius[50:], r_out, atol=1e-12)
    assert_reached(nao, solve_ik(nao, p), p)


def test_no_posture_reaches_beyond_the_radius_range(nao):
    geometry = arm_geometry(nao)
    p = nao.hand_position(random_arm(nao, 200_000, seed=14))
    radius = np.linalg.norm(p - nao.shoulder_position, axis=1)
    r_in, r_out = geometry.radius_range_m
    assert radius.min() >= r_in - 1e-12 and radius.max() <= r_out + 1e-12


# --------------------------------------------------------- the redundancy
def test_preferred_posture_is_recovered_when_it_reaches_the_target(nao):
    """Tracking: when q_preferred itself puts the hand on the target, it is the answer."""
    q0 = random_arm(nao, 5000, seed=15)
    result = solve_ik(nao, nao.hand_position(q0), q_preferred=q0)
    np.testing.assert_allclose(result.q, q0, rtol=0, atol=1e-9)


def test_answer_is_no_farther_than_the_generating_posture(nao):
    """Nearest to q_preferred: never farther than the posture that made the target, except
    where that posture sits on an arc narrower than the swivel grid step (rare, docs/ik.md)."""
    q0 = random_arm(nao, 5000, seed=16)
    q_pref = random_arm(nao, 5000, seed=17)
    result = solve_ik(nao, nao.hand_position(q0), q_preferred=q_pref)
    ours = np.sum((result.q - q_pref) ** 2, axis=1)
    theirs = np.sum((q0 - q_pref) ** 2, axis=1)
    worse = ours > theirs + 1e-9
    assert worse.mean() < 0.002


def test_preferred_posture_changes_the_answer(nao):
    """The redundancy is real: two preferences give two exact, different postures."""
    p = nao.hand_position(np.array([0.3, 0.4, -1.0, -0.8]))
    a = solve_ik(nao, p, q_preferred=[0.3, 0.4, -1.8, -0.8])
    b = solve_ik(nao, p, q_preferred=[0.3, 0.4, 1.0, -0.8])
    assert a.status == REACHED and b.status == REACHED
    assert np.abs(a.q - b.q).max() > 0.1
    assert a.residual_m < EXACT_M and b.residual_m < EXACT_M


def test_default_preference_is_the_rest_posture(nao):
    p = nao.hand_position(random_arm(nao, 100, seed=18))
    np.testing.assert_array_equal(solve_ik(nao, p).q, solve_ik(nao, p, REST_POSTURE).q)
    rest = nao.hand_position(REST_POSTURE)
    np.testing.assert_allclose(solve_ik(nao, rest).q, REST_POSTURE, atol=1e-9)


# ----------------------------------------------------------- shapes, result
def test_shapes_broadcast_over_leading_axes(nao):
    q0 = random_arm(nao, 6, seed=19).reshape(2, 3, 4)
    p = nao.hand_position(q0)
    result = solve_ik(nao, p, q_preferred=q0[0])  # (3, 4) broadcast against (2, 3)
    assert result.q.shape == (2, 3, 4)
    assert result.status.shape == (2, 3) and result.residual_m.shape == (2, 3)
    assert result.p_hand_torso.shape == (2, 3, 3)
    one = solve_ik(nao, p[0, 0])
    assert one.q.shape == (4,) and one.status.shape == () and one.status == REACHED
    empty = solve_ik(nao, np.zeros((0, 3)))
    assert empty.q.shape == (0, 4) and empty.status.shape == (0,)


def test_result_is_frozen_and_read_only(nao):
    result = solve_ik(nao, nao.hand_position(random_arm(nao, 3, seed=20)))
    assert isinstance(result, IKResult)
    with pytest.raises(dataclasses.FrozenInstanceError):
        result.q = None
    with pytest.raises(ValueError):
        result.q[0, 0] = 0.0
    assert result.status.dtype.kind == "U"
    assert result.count(REACHED) == 3 and result.count(POINTING) == 0
    assert result.count(NEAREST) == 0
    with pytest.raises(InputError, match="unknown status"):
        result.count("reachd")


def test_every_kind_of_input_runs_one_compiled_kernel(nao):
    """Read-only, single, broadcast and batched inputs, reached or pointing: one signature of
    the kernel, so that a cold start compiles it once."""
    q0 = random_arm(nao, 4, seed=23)
    p = nao.hand_position(q0)
    p.setflags(write=False)
    q0.setflags(write=False)
    solve_ik(nao, p)
    solve_ik(nao, p, q_preferred=q0)
    solve_ik(nao, p[0], q_preferred=q0[0])
    solve_ik(nao, nao.shoulder_position + 2.0 * (p - nao.shoulder_position), frame="LMarker")
    reachable(nao, p[1])
    assert len(solve_batch.signatures) == 1, solve_batch.signatures


def test_same_input_same_bytes(nao):
    p = nao.hand_position(random_arm(nao, 500, seed=21))
    p = np.concatenate([p, [[0.3, 0.3, 0.3], [0.0, -0.3, 0.1]]])  # pointing, nearest
    a, b = solve_ik(nao, p), solve_ik(nao, p)
    assert a.q.tobytes() == b.q.tobytes()
    np.testing.assert_array_equal(a.status, b.status)


# ---------------------------------------------------------------- bad input
@pytest.mark.parametrize(
    "p_torso, match",
    [
        ([0.1, 0.1, np.nan], "NaN or inf"),
        ([[0.1, 0.1, 0.1], [np.inf, 0.0, 0.0]], "NaN or inf"),
        ([0.1, 0.1], r"shape \(\.\.\., 3\)"),
        (np.zeros((2, 4)), r"shape \(\.\.\., 3\)"),
        (0.1, r"shape \(\.\.\., 3\)"),
        ("abc", "numeric"),
    ],
)
def test_bad_targets_raise(nao, p_torso, match):
    with pytest.raises(InputError, match=match) as info:
        solve_ik(nao, p_torso)
    assert isinstance(info.value, NaoKinError)


def test_bad_preferred_postures_raise(nao):
    p = np.full((3, 3), 0.15)
    with pytest.raises(JointLimitError, match="LElbowRoll"):
        solve_ik(nao, p, q_preferred=[0.0, 0.0, 0.0, 0.0])
    with pytest.raises(InputError, match="finite"):
        solve_ik(nao, p, q_preferred=[0.0, 0.0, np.nan, -0.5])
    with pytest.raises(InputError, match="does not broadcast"):
        solve_ik(nao, p, q_preferred=np.tile(REST_POSTURE, (2, 1)))
    with pytest.raises(InputError, match=r"shape \(\.\.\., 4\)"):
        solve_ik(nao, p, q_preferred=[0.0, 0.0, -0.5])


def test_nao_must_be_a_model():
    with pytest.raises(InputError, match="NaoModel"):
        solve_ik("nao", [0.1, 0.1, 0.1])


# --------------------------------------------------------------- other frames
def test_marker_frame_round_trip(nao):
    """Any point fixed to the hand can be placed; the marker is the one babbling observes."""
    q0 = random_arm(nao, 5000, seed=22)
    chain = nao.chain("LMarker")
    p = chain.positions(q0)
    result = solve_ik(nao, p, q_preferred=q0[::-1], frame="LMarker")
    assert (result.status == REACHED).all()
    assert np.linalg.norm(chain.positions(result.q) - p, axis=1).max() < EXACT_M
    np.testing.assert_allclose(result.p_hand_torso, chain.positions(result.q), atol=1e-15)
    assert (result.q >= nao.arm_lower).all() and (result.q <= nao.arm_upper).all()


def test_frames_off_the_arm_are_refused(nao):
    with pytest.raises(URDFError, match="not by the arm joints"):
        solve_ik(nao, [0.1, 0.1, 0.1], frame="CameraBottom_optical_frame")
    with pytest.raises(URDFError, match="no chain"):
        solve_ik(nao, [0.1, 0.1, 0.1], frame="LFoot")
