"""The first picture: a camera that frames the body and the data, and a legend of the colours.

The camera is read back from the scene (the orbit target and the camera's
offset) and every framed point is projected through meshcat's perspective
camera (75 degrees vertical, fitted to a 4:3 window): all must be in view,
and the outermost near the border, so the picture is neither cut nor small.
"""

import urllib.request

import numpy as np
import pytest

pytest.importorskip("meshcat", reason="the viewer needs meshcat: pip install 'meshcat>=0.3.2'")

from nao_kin import ArmViewer, InputError, NaoModel, ViewerError  # noqa: E402
from nao_kin.viewer import TIME_RAMP, framing, legend, scene_commands, time_colors  # noqa: E402
from nao_kin.viewer import scene as vs  # noqa: E402
from nao_kin.viewer.robot import RobotDrawing  # noqa: E402


def last(cmds: list[dict], kind: str, path: str) -> dict:
    found = [c for c in cmds if c["type"] == kind and c["path"] == path]
    assert found, f"no {kind} at {path}"
    return found[-1]


def camera_of(viewer: ArmViewer) -> tuple[np.ndarray, np.ndarray]:
    """The camera's (position, target) in the base frame, as the page will have them."""
    cmds = scene_commands(viewer.static_html())
    T = np.array(last(cmds, "set_transform", "/Cameras/default")["matrix"]).reshape(4, 4).T
    o = last(cmds, "set_property", "/Cameras/default/rotated/<object>")["value"]
    target = T[:3, 3]
    return target + np.array([o[0], -o[2], o[1]]), target  # undoes (dx, dz, -dy)


def image_coords(points: np.ndarray, position: np.ndarray, target: np.ndarray) -> np.ndarray:
    """Points in the view, (n, 2): -1 and 1 are the borders of a 4:3 window; all in front."""
    back = (position - target) / np.linalg.norm(position - target)
    right = np.cross([0.0, 0.0, 1.0], back)
    right /= np.linalg.norm(right)
    up = np.cross(back, right)
    rel = points - position
    depth = -(rel @ back)
    assert (depth > 0).all(), "a framed point is behind the camera"
    tan_v = np.tan(np.radians(framing.FOV_DEG) / 2)
    return np.column_stack([rel @ right / (depth * tan_v * framing.ASPECT),
                            rel @ up / (depth * tan_v)])


def legend_of(viewer: ArmViewer) -> list[dict]:
    return last(scene_commands(viewer.static_html()), "set_property", legend.LEGEND_PATH)["value"]


@pytest.fixture(scope="module")
def viewer():
    with ArmViewer(NaoModel.load()) as v:
        yield v


@pytest.fixture(scope="module")
def body_points():
    nao = NaoModel.load()
    robot = RobotDrawing(nao)
    q = nao.full_configuration(np.clip(np.zeros(4), nao.arm_lower, nao.arm_upper), np.zeros(2))
    return np.vstack([robot.box_corners(q).reshape(-1, 3), framing.workspace_points(nao)])


# ----------------------------------------------------------------- camera
def test_the_default_camera_frames_body_and_data_from_the_front(viewer, body_points):
    rng = np.random.default_rng(0)
    cloud = rng.uniform([0.05, 0.0, -0.05], [0.25, 0.25, 0.2], (3000, 3))
    viewer.points(cloud, time_colors(len(cloud)), name="babbling")
    position, target = camera_of(viewer)
    uv = image_coords(np.vstack([body_points, cloud]), position, target)
    assert np.abs(uv).max() <= 1.0 + 1e-9, "something framed is out of the picture"
    assert np.abs(uv).max() >= 1.0 / framing.MARGIN - 1e-6, "the picture is loose"
    # in front (+x), above, and on the side of the (left) arm, looking at the workspace
    offset = position - target
    assert offset[0] > 0 and offset[2] > 0 and offset[1] > 0
    lo, hi = framing.bounds(framing.workspace_points(viewer.body))
    assert (lo - 0.1 < target).all() and (target < hi + 0.1).all()
    viewer.remove("babbling")


def test_the_view_follows_what_is_drawn(viewer):
    before = camera_of(viewer)
    far = np.array([[0.9, -0.4, 0.5], [0.8, -0.3, 0.6]])
    viewer.points(far, name="far")
    position, target = camera_of(viewer)
    assert np.abs(image_coords(far, position, target)).max() <= 1.0 + 1e-9
    assert np.linalg.norm(position - target) > np.linalg.norm(before[0] - before[1])
    viewer.remove("far")
    np.testing.assert_allclose(camera_of(viewer), before, atol=1e-12)


def test_a_camera_set_by_hand_stays_until_reset(viewer):
    framed = camera_of(viewer)
    viewer.camera([0.8, 0.6, 0.5], [0.1, 0.1, 0.1])
    viewer.points([[0.9, -0.4, 0.5]], name="far")
    np.testing.assert_allclose(camera_of(viewer), [[0.8, 0.6, 0.5], [0.1, 0.1, 0.1]])
    viewer.camera(target=[0.1, 0.1, 0.0])  # the framed direction and distance, moved
    position, target = camera_of(viewer)
    np.testing.assert_allclose(target, [0.1, 0.1, 0.0])
    viewer.remove("far")
    viewer.camera()
    np.testing.assert_allclose(camera_of(viewer), framed, atol=1e-12)


def test_fit_distance_puts_the_outermost_point_on_the_margin():
    rng = np.random.default_rng(1)
    for side in (1.0, -1.0):
        for _ in range(20):
            points = rng.normal(size=(50, 3)) * rng.uniform(0.05, 1.0, 3)
            position, target = framing.frame_points(points, side)
            uv = image_coords(points, position, target)
            assert np.abs(uv).max() == pytest.approx(1.0 / framing.MARGIN, abs=1e-9)


def test_view_direction_is_forward_up_and_to_the_arm():
    for side in (0.3, -2.0):
        d = framing.view_direction(side)
        assert np.linalg.norm(d) == pytest.approx(1.0)
        assert d[0] > 0 and d[2] > 0 and np.sign(d[1]) == np.sign(side)


def test_framing_needs_points():
    with pytest.raises(InputError, match="at least one point"):
        framing.frame_points(np.zeros((0, 3)))


# ----------------------------------------------------------------- legend
def test_the_legend_names_each_colour_in_drawing_order(viewer):
    viewer.points(np.random.default_rng(2).uniform(0.0, 0.2, (500, 3)), time_colors(500),
                  name="babbling")
    viewer.lattice(np.random.default_rng(3).uniform(0.0, 0.2, (9, 3)), 3, 3, name="input_map")
    viewer.target([0.2, 0.1, 0.1])
    entries = legend_of(viewer)
    assert [e["label"] for e in entries] == [
        "robot (nao)", "camera's view", "babbling", "input map", "target"]
    robot, _, babbling, lattice, target = entries
    assert legend.hex_color((1.0, 0.45, 0.0)) in robot["colors"]  # the arm's orange
    assert babbling == {"label": "babbling", "ramp": True,
                        "colors": [legend.hex_color(c) for c in TIME_RAMP]}
    assert lattice["colors"] == [legend.hex_color(vs.LATTICE_COLOR)] and not lattice["ramp"]
    assert target["colors"] == [legend.hex_color(vs.TARGET_COLOR)]
    viewer.remove("input_map")
    viewer.points([[0.1, 0.1, 0.1]], name="babbling", label="babbling samples")
    assert [e["label"] for e in legend_of(viewer)][2:] == ["babbling samples", "target"]
    for name in ("babbling", "target"):
        viewer.remove(name)


def test_colors_entry_tells_ramps_from_swatches():
    red, grey = (0.9, 0.1, 0.1), (0.5, 0.5, 0.5)
    assert legend.colors_entry("a", np.tile(red, (10, 1)))["colors"] == ["#e61a1a"]
    assert legend.colors_entry("b", time_colors(7))["ramp"]
    two = legend.colors_entry("c", np.array([red, grey, grey, red, grey]))
    assert two == {"label": "c", "ramp": False, "colors": ["#808080", "#e61a1a"]}
    many = legend.colors_entry("d", np.random.default_rng(4).uniform(0, 1, (40, 3)))
    assert not many["ramp"] and len(many["colors"]) == legend.MAX_SWATCHES


def test_both_pages_carry_the_legend_script(viewer):
    html = viewer.static_html()
    first_command = html.index('fetch("data:')
    assert html.index(legend.VIEWER_LINE) < html.index(legend.SCRIPT) < first_command
    with urllib.request.urlopen(viewer.url, timeout=10) as reply:  # the live page
        live = reply.read().decode("utf-8")
    assert legend.SCRIPT in live and "main.min.js" in live
    with urllib.request.urlopen(viewer.url + "main.min.js", timeout=10) as reply:
        assert reply.status == 200  # meshcat's own files are still served
    with pytest.raises(ViewerError, match="meshcat"):
        legend.with_legend("<html><body>another page</body></html>")
