"""Bad input raises nao_kin's own exceptions with messages that say what to fix."""

import dataclasses

import numpy as np
import pytest

from nao_kin import InputError, JointLimitError, NaoKinError, NaoModel, URDFError
from nao_kin.chain import SerialChain


def test_wrong_shape(nao):
    with pytest.raises(InputError, match=r"\(\.\.\., 4\).*\(3,\)"):
        nao.hand_position([0.0, 0.0, 0.0])
    with pytest.raises(InputError, match="shape"):
        nao.camera_pose(np.zeros((3, 3)))
    with pytest.raises(InputError, match="numeric"):
        nao.hand_position(["a", "b", "c", "d"])


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite(nao, bad):
    q = np.array([[0.0, 0.2, 0.0, -0.5], [0.0, 0.2, bad, -0.5]])
    with pytest.raises(InputError, match="finite"):
        nao.hand_position(q)
    with pytest.raises(InputError, match="finite"):
        nao.hand_position(q, clip=True)
    with pytest.raises(InputError):
        nao.look_at([0.1, bad, 0.0])


def test_joint_limits_named(nao):
    q = np.array([[0.0, 0.2, 0.0, -0.5], [0.0, 0.2, 0.0, 0.0]])  # LElbowRoll = 0 is outside
    with pytest.raises(JointLimitError) as info:
        nao.hand_position(q)
    err = info.value
    assert err.joint == "LElbowRoll" and err.value == 0.0
    assert err.upper == pytest.approx(-0.0349)
    assert "LElbowRoll" in str(err) and "clip=True" in str(err) and "sample 1" in str(err)
    clipped = nao.hand_position(q, clip=True)
    np.testing.assert_array_equal(
        clipped[1], nao.hand_position([0.0, 0.2, 0.0, nao.arm_upper[3]])
    )
    with pytest.raises(JointLimitError, match="HeadPitch"):
        nao.camera_pose([0.0, 1.0])


def test_limit_boundaries_accepted(nao):
    nao.hand_position(np.stack([nao.arm_lower, nao.arm_upper]))
    nao.camera_pose(np.stack([nao.head_lower, nao.head_upper]))


def fixed_camera(nao):
    """The Nao with its head welded at 0: a body with a fixed camera (no head joints)."""
    camera = SerialChain.from_model(nao.model, (), nao.camera_frame)
    return dataclasses.replace(nao, name="nao_fixed_head", head_joints=(),
                               head_lower=np.empty(0), head_upper=np.empty(0),
                               _chains={**nao._chains, nao.camera_frame: camera})


@pytest.mark.parametrize("clip", [False, True])
def test_a_fixed_camera_takes_empty_head_angles(nao, clip):
    body = fixed_camera(nao)
    assert body.n_head == 0
    for lead in [(), (3,), (2, 5)]:
        q = body.check_head(np.zeros(lead + (0,)), clip=clip)
        assert q.shape == lead + (0,)
        T = body.camera_pose(np.zeros(lead + (0,)), clip=clip)
        assert T.shape == lead + (4, 4)
        np.testing.assert_array_equal(T, np.broadcast_to(nao.camera_pose([0.0, 0.0]), T.shape))
    with pytest.raises(InputError, match=r"\(\.\.\., 0\)"):
        body.camera_pose([0.0, 0.0])


def test_missing_urdf(tmp_path):
    with pytest.raises(URDFError, match="does not exist"):
        NaoModel.load(tmp_path / "nope.urdf")


def test_unparsable_urdf(tmp_path):
    path = tmp_path / "bad.urdf"
    path.write_text("this is not xml")
    with pytest.raises(NaoKinError):
        NaoModel.load(path)


@pytest.mark.parametrize("element", ["joint", "frame"])
def test_urdf_lacking_required_parts(nao, tmp_path, element):
    text = nao.urdf_path.read_text()
    if element == "joint":  # turn LElbowYaw into a fixed joint: the joint is gone
        text = text.replace('name="LElbowYaw" type="revolute"', 'name="LElbowYaw" type="fixed"')
        match = "LElbowYaw"
    else:  # drop the marker
        start = text.index('<joint name="LMarker_joint"')
        text = text[:start] + text[text.index("</robot>"):]
        match = "LMarker"
    path = tmp_path / "broken.urdf"
    path.write_text(text)
    with pytest.raises(URDFError, match=match):
        NaoModel.load(path)


def test_errors_are_package_errors():
    assert issubclass(JointLimitError, InputError)
    assert issubclass(InputError, NaoKinError) and issubclass(InputError, ValueError)
    assert issubclass(URDFError, NaoKinError)
