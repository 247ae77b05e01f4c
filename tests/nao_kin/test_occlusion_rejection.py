"""The occlusion kernel's cheap rejection: batched centres, and no answer changed."""

import numpy as np
import pinocchio as pin
import pytest

from nao_kin.bodies import available_bodies, get_body
from nao_kin.occlusion import END_MARGIN_M, _kernel, occluders
from nao_kin.occlusion._placement import moving_centres
from nao_kin.occlusion._segment import BOUND_WIDEN_ABS_M


def _object_origins(body, q_arm):
    """Each kept object's frame origin in the body's base frame, from Pinocchio, (n, k, 3)."""
    occ = occluders(body)
    gm = occ.geometry_model
    data, gdata = body.model.createData(), gm.createData()
    ids = [gm.getGeometryId(name) for name in occ.names]
    head = np.zeros((len(q_arm), body.n_head)) if body.has_head else None
    out = []
    for full in body.full_configuration(q_arm, head):
        pin.updateGeometryPlacements(body.model, data, gm, gdata, full)
        out.append([gdata.oMg[i].translation.copy() for i in ids])
    root = np.asarray(out)
    return root @ occ.T_base_root[:3, :3].T + occ.T_base_root[:3, 3]


@pytest.mark.parametrize("name", available_bodies())
def test_batched_centres_are_pinocchios_object_origins(name):
    # Every kept object's first shape (a box, a sphere or a capsule's cylinder) is
    # centred on the object's frame, so its centre is Pinocchio's oMg translation.
    body = get_body(name)
    occ = occluders(body)
    tables = occ.arrays()
    if tables.moving_shapes.shape[0] == 0:
        pytest.skip(f"{name}: no occluder moves with the arm")
    rng = np.random.default_rng(7)
    q_arm = rng.uniform(body.arm_lower, body.arm_upper, (40, body.n_arm))
    got = moving_centres(tables, np.ascontiguousarray(q_arm))  # (k, n, 3)
    want = _object_origins(body, q_arm)
    first_of_owner = {}
    for s, owner in enumerate(occ.owner):
        first_of_owner.setdefault(int(owner), s)
    checked = 0
    for m, s in enumerate(tables.moving_shapes):
        if first_of_owner[int(occ.owner[s])] == s:
            np.testing.assert_allclose(got[m], want[:, occ.owner[s]], rtol=0, atol=1e-12)
            checked += 1
    assert checked > 0


@pytest.mark.parametrize("name", available_bodies())
def test_the_rejection_changes_no_answer(name):
    # The same kernel with every bounding radius infinite (so every shape gets the
    # exact test, the arm placed on every frame) and no shape skipped gives the
    # same first occluder on every frame: the rejection only drops shapes that
    # cannot be on the line of sight.
    body = get_body(name)
    tables = occluders(body).arrays()
    rng = np.random.default_rng(11)
    n = 4_000
    q_arm = np.ascontiguousarray(rng.uniform(body.arm_lower, body.arm_upper, (n, body.n_arm)))
    p_marker = np.ascontiguousarray(body.marker_position(q_arm))
    if body.has_head:  # half the frames at random, half looking at the marker
        q_head = np.concatenate([rng.uniform(body.head_lower, body.head_upper, (n // 2, 2)),
                                 body.look_at(p_marker[n // 2:])[0]])
    else:
        q_head = np.zeros((n, 2))
    p_cam = np.ascontiguousarray(body.camera_pose(q_head[:, :body.n_head])[:, :3, 3])
    q_head = np.ascontiguousarray(q_head)
    centres = moving_centres(tables, q_arm)
    exhaustive = tables._replace(bound_r=np.full_like(tables.bound_r, np.inf))
    fast, slow = np.empty(n, dtype=np.int64), np.empty(n, dtype=np.int64)
    for tab, out in ((tables, fast), (exhaustive, slow)):
        _kernel.first_hit(p_cam, p_marker, q_arm, centres, tab, q_head, END_MARGIN_M, out, 0, n)
    np.testing.assert_array_equal(fast, slow)
    assert (slow >= 0).any()  # some frames are hidden: the comparison can fail


def test_the_radii_allow_for_the_batched_centres_round_off():
    # The centres come from the fast-math FK (within ~1e-15 m of the exact
    # placement, checked above to 1e-12): the radii are widened by more.
    assert BOUND_WIDEN_ABS_M >= 1e-12
    occ = occluders(get_body("nao"))
    base = np.where(occ.kinds == 0, occ.sizes[:, 0], np.where(
        occ.kinds == 1, np.hypot(occ.sizes[:, 0], 0.5 * occ.sizes[:, 1]),
        np.linalg.norm(occ.sizes, axis=1)))
    assert (occ.bound_r - base >= BOUND_WIDEN_ABS_M).all()
