"""Every registered body: kinematics against Pinocchio, gaze and IK round trips, the registry."""

import numpy as np
import pinocchio as pin
import pytest

from nao_kin import InputError, invert_pose, pointing_angle_deg, solve_ik, transform_points
from nao_kin.bodies import available_bodies, get_body, visibility_fraction
from nao_kin.bodies.registry import SPECS
from nao_kin.ik import reachable

BODIES = available_bodies()


@pytest.fixture(scope="module", params=BODIES)
def body(request):
    return get_body(request.param)


def random_postures(body, n, seed):
    rng = np.random.default_rng(seed)
    lo, hi = body.babbling_ranges_rad[:, 0], body.babbling_ranges_rad[:, 1]
    return rng.uniform(lo, hi, (n, body.n_arm)), rng.uniform(body.head_lower, body.head_upper,
                                                             (n, body.n_head))


def pinocchio_pose(body, data, frame):
    """The frame's pose in the base frame after forwardKinematics + updateFramePlacements."""
    base = data.oMf[body.model.getFrameId(body.base_frame)]
    return (base.inverse() * data.oMf[body.model.getFrameId(frame)]).homogeneous


def test_registry_names():
    assert BODIES == ("nao", "pr2", "romeo", "talos", "tiago")
    assert get_body("romeo") is get_body("romeo")  # cached
    for name in BODIES:
        assert get_body(name).name == name


@pytest.mark.parametrize("bad", ["asimo", "", 3, None])
def test_registry_rejects_unknown_names(bad):
    with pytest.raises(InputError, match="romeo"):
        get_body(bad)


def test_fk_agrees_with_pinocchio(body):
    q_arm, q_head = random_postures(body, 25, 0)
    data = body.model.createData()
    q_full = body.full_configuration(q_arm, q_head)
    hand, marker = body.hand_position(q_arm), body.marker_pose(q_arm)
    camera = body.camera_pose(q_head)
    for k in range(q_arm.shape[0]):
        pin.forwardKinematics(body.model, data, q_full[k])
        pin.updateFramePlacements(body.model, data)
        np.testing.assert_allclose(hand[k], pinocchio_pose(body, data, body.hand_frame)[:3, 3],
                                   atol=1e-10)
        np.testing.assert_allclose(marker[k], pinocchio_pose(body, data, body.marker_frame),
                                   atol=1e-10)
        np.testing.assert_allclose(camera[k], pinocchio_pose(body, data, body.camera_frame),
                                   atol=1e-10)
    np.testing.assert_allclose(body.marker_position(q_arm), marker[:, :3, 3], atol=1e-12)


def test_shoulder_is_the_first_arm_joint(body):
    data = body.model.createData()
    pin.forwardKinematics(body.model, data, body.full_configuration(np.zeros(body.n_arm)
                                                                     .clip(body.arm_lower,
                                                                           body.arm_upper)))
    pin.updateFramePlacements(body.model, data)
    np.testing.assert_allclose(body.shoulder_position,
                               pinocchio_pose(body, data, body.arm_joints[0])[:3, 3], atol=1e-10)


def test_camera_frame_is_optical_and_looks_ahead(body):
    """At zero head angles the optical z axis points forward, x right, y down (base frame)."""
    q0 = np.clip(np.zeros(body.n_head), body.head_lower, body.head_upper)
    R = body.camera_pose(q0)[:3, :3]
    assert R[0, 2] > 0.5  # z forward
    assert R[1, 0] < -0.5  # x to the right (-y)
    assert R[2, 1] < -0.5  # y down (-z)


def test_look_at_centres_points_in_front(body):
    _, q_head = random_postures(body, 2000, 1)
    T = body.camera_pose(q_head)
    depth = np.random.default_rng(2).uniform(0.1, 2.0, (q_head.shape[0], 1))
    p = T[:, :3, 3] + depth * T[:, :3, 2]
    q, clipped = body.look_at(p)
    assert clipped.mean() < 0.01
    p_cam = transform_points(invert_pose(body.camera_pose(q)), p)
    off_axis = np.arctan2(np.hypot(p_cam[:, 0], p_cam[:, 1]), p_cam[:, 2])
    assert off_axis[~clipped].max() < 1e-6
    assert ((q >= body.head_lower - 1e-12) & (q <= body.head_upper + 1e-12)).all()


def test_babbling_ranges_inside_the_limits(body):
    lo, hi = body.babbling_ranges_rad[:, 0], body.babbling_ranges_rad[:, 1]
    assert (lo >= body.arm_lower).all() and (hi <= body.arm_upper).all() and (lo < hi).all()


def test_held_joints_at_zero_are_within_limits(body):
    q = body.full_configuration(random_postures(body, 1, 3)[0][0])
    model = body.model
    assert (q >= model.lowerPositionLimit - 1e-12).all()
    assert (q <= model.upperPositionLimit + 1e-12).all()


@pytest.mark.parametrize("name", sorted(SPECS))
def test_urdf_bodies_see_most_of_their_babbling(name):
    assert visibility_fraction(get_body(name), 5000, seed=4) >= 0.9


@pytest.mark.parametrize("name", sorted(SPECS))
def test_urdf_bodies_say_where_their_choices_came_from(name):
    body = get_body(name)
    assert body.sources == SPECS[name].sources
    assert len(body.sources) > 200
    assert body.package_dirs and all(p.is_dir() for p in body.package_dirs)


def test_ik_reaches_targets_of_in_range_postures(body):
    q_arm, _ = random_postures(body, 1000, 5)
    for frame in (body.hand_frame, body.marker_frame):
        p = body.frame_position(frame, q_arm)
        result = body.solve_ik(p, frame=frame)
        assert (result.status == "reached").all()
        assert result.residual_m.max() < 1e-4
        np.testing.assert_allclose(body.frame_position(frame, result.q), p, atol=1e-4)
        assert ((result.q >= body.arm_lower) & (result.q <= body.arm_upper)).all()


def test_ik_points_at_targets_out_of_reach(body):
    rng = np.random.default_rng(6)
    q_arm, _ = random_postures(body, 40, 7)
    u = body.hand_position(q_arm) - body.shoulder_position  # directions the hand can take
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    far = body.shoulder_position + rng.uniform(3.0, 5.0, (40, 1)) * u
    result = body.solve_ik(far)
    assert (result.status == "pointing").all()
    v = result.p_hand_torso - body.shoulder_position
    along = np.einsum("ij,ij->i", v, u)
    off_ray = np.linalg.norm(v - along[:, None] * u, axis=1)
    assert off_ray.max() < 1e-6 and (along > 0).all()
    # the farthest point of the ray: at least as far out as the posture the ray came from
    assert (along >= np.linalg.norm(body.hand_position(q_arm) - body.shoulder_position, axis=1)
            - 1e-6).all()
    assert ((result.q >= body.arm_lower) & (result.q <= body.arm_upper)).all()


def test_package_level_ik_and_pointing_angle_work_for_every_body(body):
    q_arm, _ = random_postures(body, 50, 8)
    p = body.hand_position(q_arm)
    result = solve_ik(body, p)
    assert (result.status == "reached").all() and reachable(body, p).all()
    assert pointing_angle_deg(body, result.q, p).max() < 1e-3
    u = p - body.shoulder_position
    far = body.shoulder_position + 4.0 * u / np.linalg.norm(u, axis=1, keepdims=True)
    pointed = solve_ik(body, far)
    assert not reachable(body, far).any()
    on_ray = pointed.status == "pointing"
    assert on_ray.all()
    assert pointing_angle_deg(body, pointed.q, far)[on_ray].max() < 1e-3


def test_package_level_ik_refuses_what_is_not_a_body():
    with pytest.raises(InputError, match="Body"):
        solve_ik("romeo", [0.3, 0.2, 0.0])
    with pytest.raises(InputError, match="Body"):
        pointing_angle_deg(None, [0.0] * 4, [0.3, 0.2, 0.0])


@pytest.mark.parametrize("name", available_bodies())
def test_rest_posture_is_within_the_arm_limits(name):
    body = get_body(name)
    q = body.rest_posture_rad
    assert q.shape == (body.n_arm,)
    body.check_arm(q)  # raises if outside the limits
    assert body.ik_closed_form == (name == "nao")
