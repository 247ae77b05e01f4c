"""The robot in the viewer: any Body's visual geometry, meshes and primitives, in its base frame.

Romeo (example-robot-data) is drawn as a Body built here from its URDF: its
Collada meshes must arrive as file contents and every geometry must sit
where Pinocchio puts it, in the torso frame. The mesh and primitive
conversions are checked on their own as well.
"""

import dataclasses
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("meshcat", reason="the viewer needs meshcat: pip install 'meshcat>=0.3.2'")

import coal  # noqa: E402
import pinocchio as pin  # noqa: E402

from nao_kin import ArmViewer, InputError, NaoModel, PinholeCamera, URDFError  # noqa: E402
from nao_kin.body import Body  # noqa: E402
from nao_kin.chain import SerialChain  # noqa: E402
from nao_kin.viewer import scene_commands  # noqa: E402
from nao_kin.viewer.robot import (  # noqa: E402
    SHAPE,
    Y_TO_Z,
    geometry_parts,
    mesh_geometry,
    node_name,
    visual_model,
)

ROBOTS = next((Path(p) / "cmeel.prefix" / "share" / "example-robot-data" / "robots"
               for p in sys.path if p and (Path(p) / "cmeel.prefix" / "share" /
                                           "example-robot-data" / "robots").is_dir()), None)
needs_erd = pytest.mark.skipif(ROBOTS is None, reason="example-robot-data is not installed: "
                               "pip install example-robot-data")
ROMEO_ARM = ("LShoulderPitch", "LShoulderYaw", "LElbowRoll", "LElbowYaw")
ROMEO_HEAD = ("NeckYaw", "NeckPitch")


@dataclass(frozen=True, eq=False)
class DrawnBody(Body):
    """A Body for the drawing tests: the viewer needs neither look_at nor solve_ik."""

    def look_at(self, p_base):
        raise NotImplementedError("a body made to be drawn does not aim its camera")

    def solve_ik(self, p_base, q_preferred=None, frame=None):
        raise NotImplementedError("a body made to be drawn has no IK")

    def reachable(self, p_base, frame=None):
        raise NotImplementedError("a body made to be drawn has no IK")


def in_base(chain: SerialChain, T_base_root: np.ndarray) -> SerialChain:
    """``chain`` (from the model's root) expressed in the base frame."""
    R, t = T_base_root[:3, :3], T_base_root[:3, 3]
    if chain.n_joints == 0:
        return dataclasses.replace(chain, end_R=R @ chain.end_R, end_t=R @ chain.end_t + t)
    fixed_R, fixed_t = chain.fixed_R.copy(), chain.fixed_t.copy()
    fixed_R[0], fixed_t[0] = R @ fixed_R[0], R @ fixed_t[0] + t
    return dataclasses.replace(chain, fixed_R=fixed_R, fixed_t=fixed_t)


def romeo_body(package_dirs: tuple | None = None) -> DrawnBody:
    """Romeo's left arm and neck from example-robot-data, positions in its torso frame."""
    urdf = ROBOTS / "romeo_description" / "urdf" / "romeo.urdf"
    model = pin.buildModelFromUrdf(str(urdf))
    data = model.createData()
    pin.forwardKinematics(model, data, pin.neutral(model))
    pin.updateFramePlacements(model, data)
    T_base_root = data.oMf[model.getFrameId("torso")].inverse().homogeneous

    def limits(names):
        idx = [model.joints[model.getJointId(n)].idx_q for n in names]
        return model.lowerPositionLimit[idx].copy(), model.upperPositionLimit[idx].copy()

    arm_lo, arm_hi = limits(ROMEO_ARM)
    head_lo, head_hi = limits(ROMEO_HEAD)
    chains = {
        "LHand": in_base(SerialChain.from_model(model, ROMEO_ARM, "LHand"), T_base_root),
        "CameraLeft_frame": in_base(SerialChain.from_model(model, ROMEO_HEAD, "CameraLeft_frame"),
                                    T_base_root),
    }
    shoulder = in_base(SerialChain.from_model(model, (), "LShoulderPitch"), T_base_root).end_t
    return DrawnBody(
        name="romeo", model=model, urdf_path=urdf,
        package_dirs=(ROBOTS.parent.parent,) if package_dirs is None else package_dirs,
        base_frame="torso", arm_joints=ROMEO_ARM, arm_lower=arm_lo, arm_upper=arm_hi,
        babbling_ranges_rad=np.column_stack([arm_lo, arm_hi]), head_joints=ROMEO_HEAD,
        head_lower=head_lo, head_upper=head_hi, hand_frame="LHand", marker_frame="LHand",
        camera_frame="CameraLeft_frame", marker_has_normal=False,
        camera=PinholeCamera.nao_bottom(), shoulder_position=shoulder, _chains=chains,
    )


def matrix(cmd: dict) -> np.ndarray:
    return np.array(cmd["matrix"]).reshape(4, 4).T  # three.js stores column-major


# --------------------------------------------------------------- one body
@needs_erd
def test_romeo_is_drawn_from_its_meshes_where_pinocchio_puts_them():
    body = romeo_body()
    q_arm, q_head = np.array([0.3, 0.2, -0.5, -0.8]), np.array([0.2, -0.1])
    with ArmViewer(body) as viewer:
        viewer.show(q_arm, q_head)
        cmds = scene_commands(viewer.static_html())
    visual = visual_model(body)
    shapes = {c["path"]: c for c in cmds if c["type"] == "set_object"
              and c["path"].startswith("/meshcat/romeo/visuals/")}
    assert len(shapes) == len(visual.geometryObjects) == 44
    for g in visual.geometryObjects:
        lowered = shapes[f"/meshcat/romeo/visuals/{node_name(g.name)}/{SHAPE}"]["object"]
        geometry = lowered["geometries"][0]
        assert (geometry["type"], geometry["format"]) == ("_meshfile", "dae")
        assert geometry["data"] == Path(g.meshPath).read_text()
    # the groups' poses: Pinocchio's, in the torso frame
    data, gdata = body.model.createData(), pin.GeometryData(visual)
    pin.forwardKinematics(body.model, data, body.full_configuration(q_arm, q_head))
    pin.updateFramePlacements(body.model, data)
    pin.updateGeometryPlacements(body.model, data, visual, gdata)
    T_torso_world = data.oMf[body.model.getFrameId("torso")].inverse().homogeneous
    poses = {c["path"]: matrix(c) for c in cmds if c["type"] == "set_transform"}
    for i, g in enumerate(visual.geometryObjects):
        T = poses[f"/meshcat/romeo/visuals/{node_name(g.name)}"]
        np.testing.assert_allclose(T, T_torso_world @ gdata.oMg[i].homogeneous, atol=1e-9)


@needs_erd
def test_meshes_outside_the_package_dirs_are_an_urdf_error():
    with pytest.raises(URDFError, match="visual geometry"):
        ArmViewer(romeo_body(package_dirs=()))


def test_a_body_with_a_fixed_camera_is_drawn_without_head_angles():
    nao = NaoModel.load()
    fixed = SerialChain.from_model(nao.model, (), "CameraBottom_optical_frame")  # head at 0
    fields = {f.name: getattr(nao, f.name) for f in dataclasses.fields(Body)}
    fields.update(name="nao_fixed_camera", head_joints=(), head_lower=np.zeros(0),
                  head_upper=np.zeros(0), _chains={**nao._chains, nao.camera_frame: fixed})
    body = DrawnBody(**fields)
    q = np.linspace([0.2, 0.3, -0.5, -0.8], [0.5, 0.3, -0.5, -0.8], 5)
    with ArmViewer(body) as viewer:
        viewer.animate(q, target_seq=np.full((5, 3), 0.2))
        with pytest.raises(InputError, match="fixed camera"):
            viewer.show(q[0], [0.0, 0.0])
        viewer.show(q[0])
        cmds = scene_commands(viewer.static_html())
    assert viewer.q_head.shape == (0,)
    frustum = [c for c in cmds if c["type"] == "set_transform"
               and c["path"] == "/meshcat/overlays/frustum"][-1]
    np.testing.assert_allclose(matrix(frustum), nao.camera_pose([0.0, 0.0]), atol=1e-12)


# ------------------------------------------------------------------ meshes
@needs_erd
@pytest.mark.parametrize("relative", [
    "panda_description/meshes/collision/link4.stl",
    "laikago_description/meshes/calf.obj",
    "anymal_c_simple_description/meshes/handle.dae",
])
def test_mesh_geometry_holds_the_file(relative):
    path = ROBOTS / relative
    lowered = mesh_geometry(path).lower(None)
    assert lowered["format"] == path.suffix[1:]
    if path.suffix == ".stl":
        assert lowered["data"].data == path.read_bytes()  # binary, as msgpack bytes
    else:
        assert lowered["data"] == path.read_text()


def test_mesh_geometry_names_what_it_cannot_draw(tmp_path):
    with pytest.raises(URDFError, match="meshcat draws"):
        mesh_geometry(tmp_path / "part.ply")
    with pytest.raises(URDFError, match="does not exist"):
        mesh_geometry(tmp_path / "part.STL")


# -------------------------------------------------------------- primitives
def geometry_object(shape, mesh_path: str = "", scale=(1.0, 1.0, 1.0)):
    return pin.GeometryObject("part_0", 0, pin.SE3.Identity(), shape, mesh_path,
                              np.array(scale, dtype=float))


@pytest.mark.parametrize("shape, kind, turned", [
    (coal.Box(0.1, 0.2, 0.3), "BoxGeometry", False),
    (coal.Sphere(0.05), "SphereGeometry", False),
    (coal.Cylinder(0.02, 0.3), "CylinderGeometry", True),
    (coal.Cone(0.02, 0.3), "CylinderGeometry", True),
])
def test_primitives_become_meshcat_primitives(shape, kind, turned):
    scale = np.array([2.0, 1.0, 0.5])
    parts = geometry_parts(geometry_object(shape, scale=scale))
    assert list(parts) == [SHAPE]
    geometry, T = parts[SHAPE]
    assert geometry.lower(None)["type"] == kind
    want = np.diag([*scale, 1.0]) @ (Y_TO_Z if turned else np.eye(4))
    np.testing.assert_allclose(T, want)


def test_a_capsule_is_a_cylinder_with_two_caps():
    parts = geometry_parts(geometry_object(coal.Capsule(0.03, 0.2)))
    assert sorted(parts) == ["cap_bottom", "cap_top", SHAPE]
    cylinder = parts[SHAPE][0].lower(None)
    assert (cylinder["height"], cylinder["radiusTop"]) == (pytest.approx(0.2), 0.03)
    for child, z in (("cap_top", 0.1), ("cap_bottom", -0.1)):
        sphere, T = parts[child]
        assert sphere.lower(None)["radius"] == 0.03
        np.testing.assert_allclose(T[:3, 3], [0.0, 0.0, z])


@needs_erd
def test_a_mirrored_mesh_keeps_its_scale():
    # Talos's URDF mirrors some meshes with scale (1, -1, 1)
    path = ROBOTS / "panda_description/meshes/collision/link4.stl"
    parts = geometry_parts(geometry_object(coal.BVHModelOBBRSS(), str(path), (1.0, -1.0, 1.0)))
    np.testing.assert_allclose(parts[SHAPE][1], np.diag([1.0, -1.0, 1.0, 1.0]))


def test_an_unsupported_shape_is_named():
    with pytest.raises(URDFError, match="part_0.*Ellipsoid"):
        geometry_parts(geometry_object(coal.Ellipsoid(0.1, 0.2, 0.3)))


def test_node_names_are_one_scene_node():
    assert node_name("l_wrist/0 (left)") == "l_wrist_0__left_"
    assert node_name("") == "_"
