"""Occlusion on every body of the registry: mesh stand-ins, head-moved objects, coal's reference."""

import numpy as np
import pinocchio as pin
import pytest

from nao_kin.bodies import get_body
from nao_kin.collision_geometry.standin import is_mesh, mesh_vertices, oriented_box
from nao_kin.occlusion import first_occluder, occluders
from nao_kin.occlusion import reference as ref

BODIES = ("nao", "pr2", "romeo", "talos", "tiago")
#: coal's GJK reports grazing segments (closer than this to a surface, m) as touching.
BOUNDARY_TOL_M = 1e-6


@pytest.mark.parametrize("name", BODIES)
def test_fast_kernel_agrees_with_coal_on_the_same_geometry(name):
    body = get_body(name)
    rng = np.random.default_rng(7)
    n = 300
    q_arm = rng.uniform(body.arm_lower, body.arm_upper, (n, body.n_arm))
    q_head = rng.uniform(body.head_lower, body.head_upper, (n, body.n_head))
    q_head[n // 2:] = body.look_at(body.marker_position(q_arm[n // 2:]))[0]
    ours = first_occluder(body, q_arm, q_head)
    dist = ref.segment_distances(body, q_arm, q_head)
    theirs = (dist <= 0).any(axis=1)
    assert 0.0 < theirs.mean() < 1.0  # both answers occur: the comparison can fail
    disagree = (ours >= 0) != theirs
    assert disagree.mean() <= 1e-2
    assert (np.abs(dist[disagree]).min(axis=1) <= BOUNDARY_TOL_M).all()
    hit = np.flatnonzero(ours >= 0)
    assert (dist[hit, ours[hit]] <= BOUNDARY_TOL_M).all()


@pytest.mark.parametrize("name", ("pr2", "romeo", "talos", "tiago"))
def test_meshes_stand_in_as_boxes_holding_every_vertex(name):
    body = get_body(name)
    occ = occluders(body)
    raw = pin.buildGeomFromUrdf(body.model, str(body.urdf_path), pin.COLLISION,
                                package_dirs=[str(d) for d in body.package_dirs])
    meshes = [o for o in raw.geometryObjects if is_mesh(o.geometry)]
    assert meshes and set(occ.volume_ratios) == {o.name for o in meshes}
    assert all(r >= 1.0 for r in occ.volume_ratios.values())
    gm = occ.geometry_model
    for obj in meshes[:8]:
        box = gm.geometryObjects[gm.getGeometryId(obj.name)]
        assert type(box.geometry).__name__ == "Box" and box.parentJoint == obj.parentJoint
        # every vertex, in the object's joint frame, lies in the placed box
        v = mesh_vertices(obj.geometry, obj.name)
        in_joint = v @ obj.placement.rotation.T + obj.placement.translation
        local = (in_joint - box.placement.translation) @ box.placement.rotation
        assert (np.abs(local) <= np.asarray(box.geometry.halfSide) + 1e-12).all()


def test_a_box_around_a_known_solid_is_tight():
    # the corners of a rotated 2 x 1 x 0.5 box: the principal axes recover it exactly
    corners = np.array([[x, y, z] for x in (-1, 1) for y in (-0.5, 0.5) for z in (-0.25, 0.25)])
    R = pin.utils.rpyToMatrix(0.3, -0.2, 1.1)
    box = oriented_box(corners @ R.T + [0.1, 0.2, 0.3])
    assert np.allclose(sorted(box.half_m), [0.25, 0.5, 1.0])
    assert np.allclose(box.placement.translation, [0.1, 0.2, 0.3])
    assert box.volume_ratio == pytest.approx(1.0)


@pytest.mark.parametrize("name", ("pr2", "romeo", "talos", "tiago"))
def test_objects_moved_by_the_head_follow_it(name):
    # the head objects are placed in the loop's kernel: compare with Pinocchio's placement
    # through coal at head postures far apart (agreement above covers them too)
    body = get_body(name)
    occ = occluders(body)
    assert len(occ.head_chain_n) >= 1
    q_arm = np.broadcast_to(body.rest_posture_rad, (40, body.n_arm))
    q_head = np.random.default_rng(3).uniform(body.head_lower, body.head_upper, (40, 2))
    ours = first_occluder(body, q_arm, q_head)
    theirs = (ref.segment_distances(body, q_arm, q_head) <= 0).any(axis=1)
    assert np.array_equal(ours >= 0, theirs)
