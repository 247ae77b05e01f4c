"""The viewer's line of sight: red where the marker is hidden, green where seen, the occluder drawn.

Read back from the static export (no server, no browser), like ``test_viewer.py``.
"""

import numpy as np
import pinocchio as pin
import pytest

pytest.importorskip("meshcat", reason="the viewer needs meshcat: pip install 'meshcat>=0.3.2'")

from nao_kin import ArmViewer, InputError, get_body  # noqa: E402
from nao_kin.occlusion import first_occluder, occluders  # noqa: E402
from nao_kin.viewer import scene as vs  # noqa: E402
from nao_kin.viewer import scene_commands  # noqa: E402
from nao_kin.viewer import sight as sg  # noqa: E402
from nao_kin.viewer.legend import LEGEND_PATH  # noqa: E402
from nao_kin.viewer.sight_view import SIGHT_KEYFRAMES  # noqa: E402

LINE = "/meshcat/overlays/{}/line"


@pytest.fixture(scope="module")
def nao():
    return get_body("nao")


@pytest.fixture(scope="module")
def postures(nao):
    """Random postures and, per frame, the index of the first occluder (-1: clear)."""
    rng = np.random.default_rng(4)
    q_arm = rng.uniform(nao.arm_lower, nao.arm_upper, (3000, nao.n_arm))
    q_head = rng.uniform(nao.head_lower, nao.head_upper, (3000, nao.n_head))
    return q_arm, q_head, first_occluder(nao, q_arm, q_head)


def _cmds(viewer):
    return scene_commands(viewer.static_html())


def _last(cmds, kind, path):
    found = [c for c in cmds if c["type"] == kind and c["path"] == path]
    assert found, f"no {kind} at {path}"
    return found[-1]


def _matrix(cmd):
    return np.array(cmd["matrix"]).reshape(4, 4).T


def _legend(cmds):
    return [e["label"] for e in _last(cmds, "set_property", LEGEND_PATH)["value"]]


def _forearm_frame(nao, postures):
    """A posture whose line of sight certainly crosses the forearm: it passes within half the
    cylinder's radius of its centre, strictly between camera and marker (as test_occlusion)."""
    q_arm, q_head, _ = postures
    occ = occluders(nao)
    gm = occ.geometry_model
    index = gm.getGeometryId("LForeArm_0")
    radius = gm.geometryObjects[index].geometry.radius
    data, gdata = nao.model.createData(), gm.createData()
    cam, marker = nao.camera_pose(q_head)[:, :3, 3], nao.marker_position(q_arm)
    for k in range(len(q_arm)):
        pin.updateGeometryPlacements(nao.model, data, gm, gdata,
                                     nao.full_configuration(q_arm[k], q_head[k]))
        centre = (occ.T_base_root @ np.append(gdata.oMg[index].translation, 1.0))[:3]
        d = marker[k] - cam[k]
        t = float(np.dot(centre - cam[k], d) / np.dot(d, d))
        if 0.05 < t < 0.95 and np.linalg.norm(cam[k] + t * d - centre) < radius / 2:
            return q_arm[k], q_head[k], centre
    raise AssertionError("no posture with the forearm across the line of sight")


def test_a_hidden_marker_gets_a_red_line_and_its_occluder(nao, postures):
    qa, qh, centre = _forearm_frame(nao, postures)
    with ArmViewer(nao, serve=False) as viewer:
        frames = viewer.sight(qa, qh)
        cmds = _cmds(viewer)
    assert frames.occluder_names() == [frames.names[int(first_occluder(nao, qa, qh))]]
    assert frames.blocked.tolist() == [True]
    line = _last(cmds, "set_object", LINE.format(sg.BLOCKED))
    assert line["object"]["materials"][0]["color"] == vs.rgb_int(sg.SIGHT_BLOCKED_COLOR)
    assert not [c for c in cmds if c["path"] == LINE.format(sg.CLEAR)]
    # The unit segment's pose carries (0,0,0) to the optical centre and (1,0,0) to the marker.
    T = _matrix(_last(cmds, "set_transform", f"/meshcat/overlays/{sg.BLOCKED}"))
    np.testing.assert_allclose(T @ [0, 0, 0, 1], [*nao.camera_pose(qh)[:3, 3], 1], atol=1e-6)
    np.testing.assert_allclose(T @ [1, 0, 0, 1], [*nao.marker_position(qa), 1], atol=1e-6)
    name = frames.occluder_names()[0]
    assert f"hides the marker: {name}" in _legend(cmds)
    group = f"/meshcat/overlays/{sg.occluder_overlay(name)}"
    assert _last(cmds, "set_object", group + "/shape")
    if name == "LForeArm_0":  # the first object hit is the forearm unless the hand is nearer
        np.testing.assert_allclose(_matrix(_last(cmds, "set_transform", group))[:3, 3], centre,
                                   atol=1e-9)


def test_a_marker_in_sight_gets_a_green_line_and_no_occluder(nao, postures):
    q_arm, q_head, occ = postures
    k = int(np.flatnonzero(occ < 0)[0])
    with ArmViewer(nao, serve=False) as viewer:
        frames = viewer.sight(q_arm[k], q_head[k])
        cmds = _cmds(viewer)
    assert frames.blocked.tolist() == [False] and frames.occluder.tolist() == [-1]
    line = _last(cmds, "set_object", LINE.format(sg.CLEAR))
    assert line["object"]["materials"][0]["color"] == vs.rgb_int(sg.SIGHT_CLEAR_COLOR)
    assert not [c for c in cmds if c["path"] == LINE.format(sg.BLOCKED)]
    assert not [label for label in _legend(cmds) if label.startswith("hides the marker")]


def test_frames_animate_each_line_and_occluder_only_where_it_belongs(nao, postures):
    q_arm, q_head, occ = postures
    pick = np.r_[np.flatnonzero(occ >= 0)[:2], np.flatnonzero(occ < 0)[:1]]
    with ArmViewer(nao, serve=False) as viewer:
        viewer.sight(q_arm[pick[0]], q_head[pick[0]])  # replaced by the next call
        frames = viewer.sight(q_arm[pick], q_head[pick], fps=2.0)
        cmds = _cmds(viewer)
    anims = [c for c in cmds if c["type"] == "set_animation"][-1]["animations"]
    clips = {a["path"]: a["clip"] for a in anims}

    def scales(path):
        track = [t for t in clips[path]["tracks"] if t["name"] == ".scale"][0]
        return np.array([k["value"] for k in track["keys"]])[::SIGHT_KEYFRAMES]

    assert clips[f"/meshcat/overlays/{sg.BLOCKED}"]["fps"] == 2.0 * SIGHT_KEYFRAMES
    shown = scales(f"/meshcat/overlays/{sg.BLOCKED}")[:, 0] > sg.HIDDEN_SCALE
    np.testing.assert_array_equal(shown, [True, True, False])
    shown = scales(f"/meshcat/overlays/{sg.CLEAR}")[:, 0] > sg.HIDDEN_SCALE
    np.testing.assert_array_equal(shown, [False, False, True])
    for i in np.unique(frames.occluder[frames.occluder >= 0]):
        path = f"/meshcat/overlays/{sg.occluder_overlay(frames.names[i])}"
        np.testing.assert_array_equal(scales(path)[:, 0] == 1.0, frames.occluder == i)
    # Only this call's occluders are in the scene (the first call's were removed).
    drawn = {c["path"].split("/")[3] for c in cmds if c["type"] == "set_object"
             and c["path"].startswith("/meshcat/overlays/occluder_")}
    assert drawn == {sg.occluder_overlay(frames.names[i]) for i in frames.occluder if i >= 0}


def test_blocked_flags_override_and_are_checked(nao, postures):
    q_arm, q_head, occ = postures
    k = int(np.flatnonzero(occ < 0)[0])
    with ArmViewer(nao, serve=False) as viewer:
        frames = viewer.sight(q_arm[k], q_head[k], blocked=[True])
        assert frames.blocked.tolist() == [True]
        with pytest.raises(InputError, match="blocked must be 1 booleans"):
            viewer.sight(q_arm[k], q_head[k], blocked=[True, False])
        with pytest.raises(InputError, match="fps"):
            viewer.sight(q_arm[k], q_head[k], fps=0.0)
