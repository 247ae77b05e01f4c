"""UrdfBody.from_spec: what it refuses, the frames it adds, the visibility measure's checks."""

import dataclasses

import numpy as np
import pinocchio as pin
import pytest

from nao_kin import InputError, URDFError
from nao_kin.bodies import AddedFrame, UrdfBody, get_body, visibility_fraction
from nao_kin.bodies.registry import SPECS
from nao_kin.bodies.resources import example_robot_data_path, package_dirs_for

ROMEO = SPECS["romeo"]


@pytest.mark.parametrize(
    "change, match",
    [
        ({"arm_joints": ("LShoulderPitch", "LShoulderYaw", "LElbowRoll", "Nope")}, "no joint"),
        ({"babbling_ranges_rad": ((-9.0, 0.0), (-0.1, 1.1), (-2.0, 2.0), (-1.0, 0.0))},
         "sub-ranges"),
        ({"babbling_ranges_rad": ((0.5, 0.0), (-0.1, 1.1), (-2.0, 2.0), (-1.0, 0.0))},
         "sub-ranges"),
        ({"base_frame": "NeckPitchLink"}, "moves with joint"),
        ({"base_frame": "no_such_link"}, "no base frame"),
        ({"marker": AddedFrame("LHand", "LHand")}, "already has a frame"),
        ({"marker": AddedFrame("LMarker", "no_such_frame")}, "no frame"),
        ({"hand_frame": "CameraLeft_frame"}, "not on the path"),
        ({"arm_joints": ("LShoulderYaw", "LShoulderPitch", "LElbowRoll", "LElbowYaw")},
         "root-to-tip"),
    ],
)
def test_bad_specs_are_refused(change, match):
    with pytest.raises(URDFError, match=match):
        UrdfBody.from_spec(dataclasses.replace(ROMEO, **change))


def test_a_held_joint_must_admit_zero(tmp_path):
    """Joints not named are held at 0: a URDF whose limits exclude 0 there is refused."""
    text = example_robot_data_path(ROMEO.urdf).read_text()
    start = text.index('<joint name="LWristYaw"')
    end = text.index("</joint>", start)
    joint = text[start:end]
    limit = joint[joint.index("<limit"):joint.index("/>", joint.index("<limit")) + 2]
    changed = joint.replace(limit, '<limit effort="1" lower="0.1" upper="0.4" velocity="1"/>')
    path = tmp_path / "romeo.urdf"
    path.write_text(text[:start] + changed + text[end:])
    with pytest.raises(URDFError, match="LWristYaw.*held at 0"):
        UrdfBody.from_spec(ROMEO, path)
    path.write_text(text)
    assert UrdfBody.from_spec(ROMEO, path).n_arm == 4


def test_missing_urdf_is_refused(tmp_path):
    with pytest.raises(URDFError, match="does not exist"):
        UrdfBody.from_spec(ROMEO, tmp_path / "missing.urdf")
    with pytest.raises(URDFError, match="not installed"):
        example_robot_data_path("no_robot/urdf/no.urdf")


def test_added_frames_sit_where_the_spec_says():
    body = get_body("romeo")
    model = body.model
    optical = model.frames[model.getFrameId("CameraLeft_optical_frame")]
    camera = model.frames[model.getFrameId("CameraLeft_frame")]
    assert optical.parentJoint == camera.parentJoint
    relative = camera.placement.inverse() * optical.placement
    np.testing.assert_allclose(relative.translation, 0.0, atol=1e-15)
    np.testing.assert_allclose(relative.rotation, [[0, 0, 1], [-1, 0, 0], [0, -1, 0]],
                               atol=1e-15)
    shifted = dataclasses.replace(ROMEO, marker=AddedFrame("LMarker", "LHand", xyz=(0.0, 0.0,
                                                                                     0.02)))
    moved = UrdfBody.from_spec(shifted)
    q = body.babbling_ranges_rad.mean(axis=1)
    z_hand = body.chain(body.hand_frame).poses(q)[:3, 2]
    np.testing.assert_allclose(moved.marker_position(q) - body.hand_position(q), 0.02 * z_hand,
                               atol=1e-12)


def test_package_dirs_resolve_every_mesh():
    for name in sorted(SPECS):
        body = get_body(name)
        geometry = pin.buildGeomFromUrdf(body.model, str(body.urdf_path), pin.GeometryType.VISUAL,
                                         package_dirs=[str(p) for p in body.package_dirs])
        assert geometry.ngeoms > 10
    assert package_dirs_for(get_body("nao").urdf_path) == ()


def test_visibility_fraction_checks_its_input():
    body = get_body("pr2")
    with pytest.raises(InputError, match="n_samples"):
        visibility_fraction(body, 0)
    with pytest.raises(InputError, match="depth_range_m"):
        visibility_fraction(body, 10, depth_range_m=(1.0, 0.5))
    assert visibility_fraction(body, 500, seed=1) == visibility_fraction(body, 500, seed=1)
