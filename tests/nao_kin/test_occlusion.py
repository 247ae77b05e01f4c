"""Occlusion of the marker: the compiled kernel against coal and constructed postures."""

import numpy as np
import pinocchio as pin
import pytest

from nao_kin.bodies import get_body
from nao_kin.errors import InputError, JointLimitError
from nao_kin.occlusion import first_occluder, marker_occluded, occluders
from nao_kin.occlusion import reference as ref

#: coal's GJK reports grazing segments (closer than this to a surface, m) as touching.
BOUNDARY_TOL_M = 1e-6


@pytest.fixture(scope="module")
def nao():
    return get_body("nao")


def _placements(body, q_arm, q_head):
    """Pinocchio's placement (rotation, translation) of each kept object, per frame."""
    occ = occluders(body)
    gm = occ.geometry_model
    data, gdata = body.model.createData(), gm.createData()
    out = []
    for q in body.full_configuration(q_arm, q_head):
        pin.updateGeometryPlacements(body.model, data, gm, gdata, q)
        out.append([gdata.oMg[gm.getGeometryId(n)].copy() for n in occ.names])
    return out


def _segment_point_distance(a, b, p):
    """Distance of points p (n, 3) to segments a-b (n, 3), and the segment parameter."""
    d = b - a
    t = np.clip(((p - a) * d).sum(-1) / (d * d).sum(-1), 0.0, 1.0)
    return np.linalg.norm(a + t[:, None] * d - p, axis=-1), t


def test_shapes_come_from_the_geometry_model(nao):
    occ = occluders(nao)
    assert occ.names == ("torso_0", "LBicep_0", "LForeArm_0", "l_wrist_0", "LThigh_0",
                         "Pelvis_0", "RBicep_rest_0", "RForeArm_rest_0", "r_wrist_rest_0",
                         "RThigh_0")
    assert occ.excluded == ("Head_0",)
    gm = occ.geometry_model
    forearm = gm.geometryObjects[gm.getGeometryId("LForeArm_0")].geometry
    k = list(occ.owner).index(occ.names.index("LForeArm_0"))
    assert occ.sizes[k, 0] == forearm.radius and occ.sizes[k, 1] == 2 * forearm.halfLength
    # the head's sphere is left out because the camera sits inside it
    head = gm.geometryObjects[gm.getGeometryId("Head_0")]
    q_head = np.zeros(2)
    oMg = _placements_head(nao, q_head, head)
    cam = nao.camera_pose(q_head)[:3, 3]
    assert np.linalg.norm(cam - oMg.translation) < head.geometry.radius


def _placements_head(body, q_head, obj):
    data = body.model.createData()
    pin.forwardKinematics(body.model, data, body.full_configuration(body.rest_posture_rad, q_head))
    return data.oMi[obj.parentJoint] * obj.placement


@pytest.fixture(scope="module")
def random_frames(nao):
    rng = np.random.default_rng(16)
    n = 10_000
    q_arm = rng.uniform(nao.arm_lower, nao.arm_upper, (2 * n, nao.n_arm))
    q_head = np.concatenate([rng.uniform(nao.head_lower, nao.head_upper, (n, 2)),
                             nao.look_at(nao.marker_position(q_arm[n:]))[0]])
    return q_arm, q_head, ref.segment_distances(nao, q_arm, q_head)


def test_agrees_with_coal_on_random_frames(nao, random_frames):
    q_arm, q_head, dist = random_frames
    ours = first_occluder(nao, q_arm, q_head)
    theirs = (dist <= 0).any(axis=1)
    assert 0.2 < theirs.mean() < 0.9  # both answers are common: the comparison can fail
    disagree = (ours >= 0) != theirs
    assert disagree.mean() <= 1e-3
    assert (np.abs(dist[disagree]).min(axis=1) <= BOUNDARY_TOL_M).all()
    hit = np.flatnonzero(ours >= 0)  # the object we name does touch the segment, for coal
    assert (dist[hit, ours[hit]] <= BOUNDARY_TOL_M).all()
    assert set(np.unique(ours)) == {-1, 0, 1, 2, 3}


@pytest.fixture(scope="module")
def grid(nao):
    """A coarse in-limit grid of arm postures, the head looking at the marker."""
    axes = [np.linspace(lo, hi, 11) for lo, hi in zip(nao.arm_lower, nao.arm_upper, strict=True)]
    q_arm = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, nao.n_arm)
    q_head = nao.look_at(nao.marker_position(q_arm))[0]
    return q_arm, q_head


def test_a_forearm_across_the_line_of_sight_hides_the_marker(nao, grid):
    # Constructed: of the grid postures, the one whose line of sight passes closest
    # to the forearm cylinder's centre F. The cylinder (radius r, half length > r)
    # contains the ball of radius r around F, so a segment passing within r/2 of F,
    # strictly between its ends, certainly goes through the forearm.
    q_arm, q_head = grid
    occ = occluders(nao)
    k = occ.names.index("LForeArm_0")
    radius = occ.geometry_model.geometryObjects[occ.geometry_model.getGeometryId(
        "LForeArm_0")].geometry.radius
    cam = nao.camera_pose(q_head)[:, :3, 3]
    marker = nao.marker_position(q_arm)
    centre = np.array([p[k].translation for p in _placements(nao, q_arm[::50], q_head[::50])])
    dist, t = _segment_point_distance(cam[::50], marker[::50], centre)
    best = int(np.argmin(np.where((t > 0.05) & (t < 0.95), dist, np.inf)))
    assert dist[best] < radius / 2
    qa, qh = q_arm[::50][best], q_head[::50][best]
    assert marker_occluded(nao, qa, qh)
    assert ref.segment_distances(nao, qa[None], qh[None])[0, k] < 0


def test_a_marker_facing_the_camera_in_the_open_is_seen(nao, grid):
    # Constructed: a grid posture whose line of sight is certainly clear. Torso,
    # upper arm and forearm: the segment passes outside each one's bounding sphere
    # (centre from Pinocchio, radius the half diagonal). Hand: camera and marker both
    # lie beyond the plane of the hand box's top face, so the whole segment does.
    q_arm, q_head = grid[0][::7], grid[1][::7]
    occ = occluders(nao)
    gm = occ.geometry_model
    cam = nao.camera_pose(q_head)[:, :3, 3]
    marker = nao.marker_position(q_arm)
    placed = _placements(nao, q_arm, q_head)
    clear = np.ones(len(q_arm), dtype=bool)
    for k, name in enumerate(occ.names):
        g = gm.geometryObjects[gm.getGeometryId(name)].geometry
        centre = np.array([p[k].translation for p in placed])
        if name == "l_wrist_0":
            rot = np.array([p[k].rotation for p in placed])
            top = g.halfSide[2]
            for point in (cam, marker):
                clear &= np.einsum("nij,ni->nj", rot, point - centre)[:, 2] > top
            continue
        bound = np.linalg.norm(g.halfSide) if hasattr(g, "halfSide") else np.hypot(
            g.radius, g.halfLength)
        clear &= _segment_point_distance(cam, marker, centre)[0] > bound
    assert clear.any()
    pick = np.flatnonzero(clear)[:20]
    assert not marker_occluded(nao, q_arm[pick], q_head[pick]).any()
    assert (ref.segment_distances(nao, q_arm[pick], q_head[pick]) > 0).all()


def test_batches_broadcast_and_splits_change_nothing(nao, random_frames):
    q_arm, q_head, _ = random_frames
    whole = first_occluder(nao, q_arm[:3000], q_head[:3000])
    cuts = [(a, min(a + 700, 3000)) for a in range(0, 3000, 700)]
    parts = [first_occluder(nao, q_arm[a:b], q_head[a:b]) for a, b in cuts]
    assert np.array_equal(np.concatenate(parts), whole)
    grid = marker_occluded(nao, q_arm[:12].reshape(3, 4, 4), q_head[0])
    assert grid.shape == (3, 4)
    assert np.array_equal(grid, first_occluder(nao, q_arm[:12], q_head[0]).reshape(3, 4) >= 0)


def test_bad_input_raises(nao):
    with pytest.raises(InputError, match="q_arm"):
        marker_occluded(nao, np.zeros(3), np.zeros(2))
    with pytest.raises(JointLimitError):
        marker_occluded(nao, np.full(4, 3.0), np.zeros(2))
    with pytest.raises(InputError, match="broadcast"):
        marker_occluded(nao, np.zeros((3, 4)) + nao.rest_posture_rad, np.zeros((2, 2)))


def test_shapes_behind_the_marker_plane_never_hide_a_marker_that_faces_the_camera(nao,
                                                                                  random_frames):
    """The loop's shortcut is exact: the stand-alone test (which skips nothing) agrees."""
    occ = occluders(nao)
    behind = {occ.names[k] for k in np.unique(occ.owner[occ.behind_marker])}
    assert behind == {"l_wrist_0"}  # the Nao's hand box, 1 mm under the marker
    q_arm, q_head, _ = random_frames
    marker = nao.marker_pose(q_arm)
    camera = nao.camera_pose(q_head)[..., :3, 3]
    facing = np.einsum("ni,ni->n", camera - marker[:, :3, 3], marker[:, :3, 2]) > 0
    assert facing.sum() > 1000
    hidden_by = first_occluder(nao, q_arm[facing], q_head[facing])
    assert not np.isin(hidden_by, [occ.names.index(n) for n in behind]).any()
    # and seen from behind, that box does hide the marker
    assert np.isin(first_occluder(nao, q_arm[~facing], q_head[~facing]),
                   [occ.names.index(n) for n in behind]).any()
