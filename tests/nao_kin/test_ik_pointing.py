"""Out of reach: pointing along the shoulder->target ray, the nearest point, the pointing angle."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_kin import InputError, JointLimitError, pointing_angle_deg, solve_ik
from nao_kin.ik import NEAREST, POINTING, REACHED, reachable
from nao_kin.ik.geometry import arm_geometry

ON_RAY_DEG = 0.01


def unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def assert_valid(nao, result):
    q = result.q.reshape(-1, 4)
    assert np.isfinite(q).all()
    assert (q >= nao.arm_lower).all() and (q <= nao.arm_upper).all()
    np.testing.assert_allclose(nao.hand_position(q), result.p_hand_torso.reshape(-1, 3),
                               rtol=0, atol=1e-15)


def hand_radius(nao, result):
    return np.linalg.norm(result.p_hand_torso - nao.shoulder_position, axis=-1)


@pytest.fixture(scope="module")
def far(nao):
    """Targets 0.25 to 0.6 m from the shoulder in random directions (beyond the 0.22 m reach)."""
    rng = np.random.default_rng(31)
    d = unit(rng.normal(size=(150, 3)))
    p = nao.shoulder_position + d * rng.uniform(0.25, 0.6, (150, 1))
    return p, d, solve_ik(nao, p)


def test_far_targets_point_or_give_the_nearest(nao, far):
    p, _, result = far
    assert_valid(nao, result)
    assert set(np.unique(result.status)) == {POINTING, NEAREST}
    assert result.count(POINTING) > 50 and result.count(NEAREST) > 5
    np.testing.assert_allclose(
        result.residual_m, np.linalg.norm(result.p_hand_torso - p, axis=1), atol=1e-15
    )


def test_pointing_hand_is_on_the_ray(nao, far):
    p, _, result = far
    pointing = result.status == POINTING
    angle = pointing_angle_deg(nao, result.q[pointing], p[pointing])
    assert angle.max() < ON_RAY_DEG
    r_in, r_out = arm_geometry(nao).radius_range_m
    radius = hand_radius(nao, result)[pointing]
    assert (radius >= r_in - 1e-12).all() and (radius <= r_out + 1e-12).all()


def test_pointing_radius_is_the_largest_reachable_on_the_ray(nao, far):
    """No radius of the ray beyond the answer is reached (300 radii over the workspace)."""
    _, d, result = far
    r_in, r_out = arm_geometry(nao).radius_range_m
    radii = np.linspace(r_in, r_out, 300)
    for i in np.flatnonzero(result.status == POINTING)[:20]:
        reached = radii[reachable(nao, nao.shoulder_position + radii[:, None] * d[i])]
        assert reached.size == 0 or reached.max() <= hand_radius(nao, result)[i] + 1e-9
        beyond = nao.shoulder_position + (hand_radius(nao, result)[i] + 1e-6) * d[i]
        assert not reachable(nao, beyond)


def test_nearest_when_no_ray_point_is_reached(nao, far):
    p, d, result = far
    nearest = np.flatnonzero(result.status == NEAREST)
    r_in, r_out = arm_geometry(nao).radius_range_m
    radii = np.linspace(r_in, r_out, 100)
    for i in nearest:
        assert not reachable(nao, nao.shoulder_position + radii[:, None] * d[i]).any()
    # no random in-limit posture (independent of the search's seeds) comes closer
    q = np.random.default_rng(99).uniform(nao.arm_lower, nao.arm_upper, (100_000, 4))
    hands = nao.hand_position(q)
    for i in nearest:
        closest = np.linalg.norm(hands - p[i], axis=1).min()
        assert result.residual_m[i] <= closest + 1e-9


def test_target_at_the_shoulder_centre(nao):
    result = solve_ik(nao, nao.shoulder_position)
    assert result.status == NEAREST
    assert_valid(nao, result)
    r_in = arm_geometry(nao).radius_range_m[0]
    assert result.residual_m == pytest.approx(r_in, abs=1e-6)
    assert np.isnan(pointing_angle_deg(nao, result.q, nao.shoulder_position))


def test_beyond_the_outer_radius_the_arm_is_stretched(nao):
    """Rays through postures at the outer radius: pointing reaches out to that radius."""
    geometry = arm_geometry(nao)
    rng = np.random.default_rng(32)
    q = np.repeat(geometry.q_radius_extremes[1:], 20, axis=0)
    q[:, :2] = rng.uniform(nao.arm_lower[:2], nao.arm_upper[:2], (20, 2))
    d = unit(nao.hand_position(q) - nao.shoulder_position)
    result = solve_ik(nao, nao.shoulder_position + 0.3 * d)
    assert (result.status == POINTING).all()
    assert_valid(nao, result)
    np.testing.assert_allclose(hand_radius(nao, result), geometry.radius_range_m[1], atol=1e-9)
    assert pointing_angle_deg(nao, result.q, nao.shoulder_position + 0.3 * d).max() < ON_RAY_DEG


def test_inside_the_inner_radius_the_arm_points_outwards(nao):
    rng = np.random.default_rng(33)
    q = rng.uniform(nao.arm_lower, nao.arm_upper, (20, 4))
    d = unit(nao.hand_position(q) - nao.shoulder_position)
    p = nao.shoulder_position + 0.05 * d
    result = solve_ik(nao, p)
    assert (result.status == POINTING).all()
    assert_valid(nao, result)
    assert pointing_angle_deg(nao, result.q, p).max() < ON_RAY_DEG
    reach = np.linalg.norm(nao.hand_position(q) - nao.shoulder_position, axis=1)
    assert (hand_radius(nao, result) >= reach - 1e-9).all()  # at least as far as q reaches


@settings(max_examples=40, deadline=None)
@given(
    direction=st.tuples(*[st.floats(-1, 1) for _ in range(3)]).filter(
        lambda v: np.linalg.norm(v) > 0.1
    ),
    radius=st.floats(0.0, 1.0),
)
def test_property_any_target_gets_a_valid_posture(nao, direction, radius):
    p = nao.shoulder_position + radius * unit(direction)
    result = solve_ik(nao, p)
    assert_valid(nao, result)
    assert result.residual_m >= 0.0
    if result.status == POINTING:
        assert pointing_angle_deg(nao, result.q, p) < ON_RAY_DEG
    if result.status == REACHED:
        assert result.residual_m < 1e-9


# ------------------------------------------------------------ pointing angle
def test_pointing_angle_known_values(nao):
    q = np.array([[0.2, 0.3, -1.0, -0.6]] * 3)
    to_hand = nao.hand_position(q[0]) - nao.shoulder_position
    side = unit(np.cross(to_hand, [0.0, 0.0, 1.0]))
    targets = nao.shoulder_position + np.stack([3.0 * to_hand, -to_hand, 0.1 * side])
    np.testing.assert_allclose(pointing_angle_deg(nao, q, targets), [0.0, 180.0, 90.0],
                               atol=1e-9)


def test_pointing_angle_broadcasts(nao):
    q = np.random.default_rng(34).uniform(nao.arm_lower, nao.arm_upper, (5, 4))
    p = np.random.default_rng(35).normal(size=(2, 1, 3))
    angle = pointing_angle_deg(nao, q, p)
    assert angle.shape == (2, 5)
    assert angle[1, 3] == pytest.approx(float(pointing_angle_deg(nao, q[3], p[1, 0])))
    assert ((angle >= 0.0) & (angle <= 180.0)).all()


def test_pointing_angle_bad_input(nao):
    q = np.array([0.2, 0.3, -1.0, -0.6])
    with pytest.raises(InputError, match="NaN or inf"):
        pointing_angle_deg(nao, q, [0.1, np.inf, 0.0])
    with pytest.raises(InputError, match=r"shape \(\.\.\., 3\)"):
        pointing_angle_deg(nao, q, [0.1, 0.0])
    with pytest.raises(JointLimitError):
        pointing_angle_deg(nao, [0.2, 0.3, -1.0, 0.5], [0.1, 0.1, 0.1])
    with pytest.raises(InputError, match="broadcast"):
        pointing_angle_deg(nao, np.tile(q, (3, 1)), np.zeros((2, 3)))
