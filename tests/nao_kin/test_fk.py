"""Batched forward kinematics against Pinocchio's own per-sample kinematics and yourdfpy."""

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_kin import ARM_JOINTS, NaoModel

N_SAMPLES = 10_000


def random_arm(nao, n, seed):
    return np.random.default_rng(seed).uniform(nao.arm_lower, nao.arm_upper, (n, 4))


def random_head(nao, n, seed):
    return np.random.default_rng(seed).uniform(nao.head_lower, nao.head_upper, (n, 2))


def pinocchio_frames(nao, q_full, frame):
    model = nao.model
    data = model.createData()
    fid = model.getFrameId(frame)
    out = np.empty((len(q_full), 4, 4))
    for i, q in enumerate(q_full):
        pin.forwardKinematics(model, data, q)
        out[i] = pin.updateFramePlacement(model, data, fid).homogeneous
    return out


def test_hand_and_marker_match_pinocchio(nao):
    q = random_arm(nao, N_SAMPLES, seed=1)
    q_full = nao.full_configuration(q)
    ref_hand = pinocchio_frames(nao, q_full, "LHand")
    ref_marker = pinocchio_frames(nao, q_full, "LMarker")
    assert np.abs(nao.hand_position(q) - ref_hand[:, :3, 3]).max() <= 1e-12
    assert np.abs(nao.marker_pose(q) - ref_marker).max() <= 1e-12
    assert np.abs(nao.marker_position(q) - ref_marker[:, :3, 3]).max() <= 1e-12


def test_camera_matches_pinocchio(nao):
    q_arm = random_arm(nao, N_SAMPLES, seed=2)
    q_head = random_head(nao, N_SAMPLES, seed=3)
    ref = pinocchio_frames(nao, nao.full_configuration(q_arm, q_head), "CameraBottom_optical_frame")
    assert np.abs(nao.camera_pose(q_head) - ref).max() <= 1e-12


def test_arm_points_match_pinocchio(nao):
    q = random_arm(nao, 500, seed=4)
    q_full = nao.full_configuration(q)
    pts = nao.arm_points(q)
    for k, frame in enumerate(("LShoulder", "LElbow", "l_wrist", "LHand")):
        ref = pinocchio_frames(nao, q_full, frame)[:, :3, 3]
        assert np.abs(pts[:, k] - ref).max() <= 1e-12, frame


def test_yourdfpy_agrees(nao):
    yourdfpy = pytest.importorskip("yourdfpy")
    robot = yourdfpy.URDF.load(str(nao.urdf_path), load_meshes=False, build_scene_graph=True)
    q_arm = random_arm(nao, 200, seed=5)
    q_head = random_head(nao, 200, seed=6)
    hand = nao.hand_position(q_arm)
    cam = nao.camera_pose(q_head)
    for i in range(len(q_arm)):
        cfg = dict(zip(ARM_JOINTS, q_arm[i], strict=True))
        cfg.update({"HeadYaw": q_head[i, 0], "HeadPitch": q_head[i, 1], "LWristYaw": 0.0})
        robot.update_cfg(cfg)
        T_hand = robot.get_transform("LHand", "torso")
        T_cam = robot.get_transform("CameraBottom_optical_frame", "torso")
        assert np.abs(T_hand[:3, 3] - hand[i]).max() <= 1e-9
        assert np.abs(T_cam - cam[i]).max() <= 1e-9


def test_batches_over_leading_axes(nao):
    q = random_arm(nao, 24, seed=7)
    flat = nao.hand_position(q)
    assert nao.hand_position(q.reshape(2, 3, 4, 4)).shape == (2, 3, 4, 3)
    np.testing.assert_array_equal(nao.hand_position(q.reshape(2, 3, 4, 4)).reshape(24, 3), flat)
    single = nao.hand_position(q[0])
    assert single.shape == (3,)
    np.testing.assert_array_equal(single, flat[0])
    assert nao.marker_pose(q[0]).shape == (4, 4)
    assert nao.camera_pose([0.1, 0.2]).shape == (4, 4)
    assert nao.hand_position(np.empty((0, 4))).shape == (0, 3)
    assert nao.hand_position(q).dtype == np.float64


def test_poses_are_rigid(nao):
    T = nao.marker_pose(random_arm(nao, 1000, seed=8))
    R = T[:, :3, :3]
    np.testing.assert_allclose(R @ np.swapaxes(R, 1, 2), np.broadcast_to(np.eye(3), R.shape),
                               atol=1e-12)
    np.testing.assert_allclose(np.linalg.det(R), 1.0, atol=1e-12)
    np.testing.assert_array_equal(T[:, 3], np.broadcast_to([0, 0, 0, 1.0], (1000, 4)))


def test_reach_matches_published_range(nao):
    # NAO_FACTS: the shoulder-to-hand distance spans 146.7 mm .. 220.4 mm over the limits
    q = random_arm(nao, 200_000, seed=9)
    q[:1000, 3] = nao.arm_lower[3]
    q[1000:2000, 3] = nao.arm_upper[3]
    r_mm = 1000 * np.linalg.norm(nao.hand_position(q) - nao.shoulder_position, axis=-1)
    assert abs(r_mm.min() - 146.7) < 0.5
    assert abs(r_mm.max() - 220.4) < 0.5


@settings(max_examples=50, deadline=None)
@given(st.lists(st.floats(0.0, 1.0), min_size=4, max_size=4))
def test_hand_position_property_matches_pinocchio(nao, fractions):
    q = nao.arm_lower + np.array(fractions) * (nao.arm_upper - nao.arm_lower)
    ref = pinocchio_frames(nao, nao.full_configuration(q[None]), "LHand")[0, :3, 3]
    assert np.abs(nao.hand_position(q) - ref).max() <= 1e-12


def test_model_facts(nao):
    assert nao.arm_joints == ARM_JOINTS
    np.testing.assert_allclose(nao.shoulder_position, [0.0, 0.098, 0.100])
    np.testing.assert_allclose(nao.arm_lower, [-2.0857, -0.3142, -2.0857, -1.5446])
    np.testing.assert_allclose(nao.arm_upper, [2.0857, 1.3265, 2.0857, -0.0349])
    np.testing.assert_allclose(nao.head_lower, [-2.0857, -0.6720])
    np.testing.assert_allclose(nao.head_upper, [2.0857, 0.5149])


def test_load_is_deterministic_and_independent():
    a, b = NaoModel.load(), NaoModel.load()
    q = np.array([0.3, 0.2, -1.0, -0.5])
    np.testing.assert_array_equal(a.hand_position(q), b.hand_position(q))


def test_general_chain_positions_match_poses():
    # a chain with rotated placements and unaligned axes takes the kernel's general path;
    # the numpy pose product is an independent implementation of the same chain
    from scipy.spatial.transform import Rotation

    from nao_kin import SerialChain

    rng = np.random.default_rng(11)
    k = 5
    axes = rng.normal(size=(k, 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    axes[1] = [0.0, -1.0, 0.0]  # one aligned axis (negative), one unrotated placement
    fixed_R = Rotation.random(k, random_state=3).as_matrix()
    fixed_R[1] = np.eye(3)
    chain = SerialChain(
        joint_names=tuple(f"j{i}" for i in range(k)), end_frame="tip",
        fixed_R=fixed_R, fixed_t=rng.normal(size=(k, 3)), axes=axes,
        end_R=Rotation.random(random_state=4).as_matrix(), end_t=rng.normal(size=3),
    )
    assert chain.kinds.tolist() == [3, 1, 3, 3, 3]
    q = rng.uniform(-3, 3, (2000, k))
    np.testing.assert_allclose(chain.positions(q), chain.poses(q)[:, :3, 3], atol=1e-12)
