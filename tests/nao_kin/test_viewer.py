"""The meshcat viewer: what it puts in the scene, its server's lifetime, and its input checks.

The scene is read back from meshcat's own static export (the commands the
server would replay to a browser), so these tests need no browser; the
browser test is in ``test_viewer_browser.py``.
"""

import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

pytest.importorskip("meshcat", reason="the viewer needs meshcat: pip install 'meshcat>=0.3.2'")

from nao_kin import ArmViewer, InputError, JointLimitError, PinholeCamera, ViewerError  # noqa: E402
from nao_kin.viewer import MeshcatServer, save_html, scene_commands  # noqa: E402
from nao_kin.viewer import scene as vs  # noqa: E402

ORANGE = 0xFF7300  # the URDF's arm_orange, rgba(1.0, 0.45, 0.0): 0.45 * 255 = 114.75 rounds to 0x73


def pid_alive(pid: int) -> bool:
    """True while ``pid`` runs (a zombie, or a missing process, is not alive)."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            state = f.read().rsplit(")", 1)[1].split()[0]
    except (FileNotFoundError, ProcessLookupError):
        return False
    return state not in ("Z", "X")


def wait_gone(pid: int, timeout_s: float = 10.0) -> bool:
    deadline = time.monotonic() + timeout_s
    while pid_alive(pid):
        if time.monotonic() > deadline:
            return False
        time.sleep(0.05)
    return True


def commands(viewer: ArmViewer) -> list[dict]:
    return scene_commands(viewer.static_html())


def last(cmds: list[dict], kind: str, path: str) -> dict:
    found = [c for c in cmds if c["type"] == kind and c["path"] == path]
    assert found, f"no {kind} at {path}"
    return found[-1]


def matrix(cmd: dict) -> np.ndarray:
    return np.array(cmd["matrix"]).reshape(4, 4).T  # three.js stores column-major


def ext_array(ext, dtype=np.float32) -> np.ndarray:
    return np.frombuffer(ext.data, dtype=dtype)


def current_umask() -> int:
    """The process umask, read in a child process (reading it here would mean setting it)."""
    out = subprocess.run([sys.executable, "-c", "import os; m = os.umask(0); print(m)"],
                         capture_output=True, text=True, check=True)
    return int(out.stdout)


@pytest.fixture(scope="module")
def viewer():
    from nao_kin import NaoModel

    with ArmViewer(NaoModel.load()) as v:
        yield v


# --------------------------------------------------------------------- robot
def test_robot_drawn_from_urdf_primitives_with_materials(viewer):
    cmds = commands(viewer)
    shapes = {c["path"] for c in cmds if c["type"] == "set_object"
              and c["path"].startswith("/meshcat/nao/visuals/")}
    names = {p.split("/")[4] for p in shapes}
    assert {"torso_0", "Head_0", "CameraBottom_frame_0", "LBicep_0", "LForeArm_0",
            "LHand_0", "LMarker_0"} <= names
    assert all(p.endswith("/shape") for p in shapes)
    bicep = last(cmds, "set_object", "/meshcat/nao/visuals/LBicep_0/shape")["object"]
    assert bicep["geometries"][0]["type"] == "CylinderGeometry"
    assert bicep["materials"][0]["color"] == ORANGE
    # three.js cylinders run along y, the URDF's along z: the shape node turns them
    turn = matrix(last(cmds, "set_transform", "/meshcat/nao/visuals/LBicep_0/shape"))
    np.testing.assert_allclose(turn @ [0, 1, 0, 0], [0, 0, 1, 0], atol=1e-12)


def test_show_places_the_hand_where_fk_puts_it(viewer):
    q = np.array([0.3, 0.6, -0.8, -1.0])
    viewer.show(q, [0.2, 0.1])
    T = matrix(last(commands(viewer), "set_transform", "/meshcat/nao/visuals/LHand_0"))
    np.testing.assert_allclose(T[:3, 3], viewer.body.hand_position(q), atol=1e-9)
    np.testing.assert_allclose(viewer.q_arm, q)
    cam = matrix(last(commands(viewer), "set_transform", "/meshcat/overlays/frustum"))
    np.testing.assert_allclose(cam, viewer.body.camera_pose([0.2, 0.1]), atol=1e-9)


def test_animation_tracks_follow_fk(viewer):
    nao = viewer.body
    q = np.linspace([1.2, 0.1, 0.0, -0.2], [-0.9, 1.0, -1.0, -1.2], 12)
    targets = np.linspace([0.25, 0.05, 0.0], [0.1, 0.3, 0.25], 12)
    viewer.animate(q, [0.0, 0.2], fps=24, target_seq=targets, repetitions=2)
    anim = [c for c in commands(viewer) if c["type"] == "set_animation"][-1]
    assert anim["options"] == {"play": True, "repetitions": 2}
    clips = {a["path"]: a["clip"] for a in anim["animations"]}
    assert "/meshcat/nao/visuals/torso_0" not in clips  # it does not move
    hand = clips["/meshcat/nao/visuals/LHand_0"]
    assert hand["fps"] == 24
    pos = {t["name"]: t["keys"] for t in hand["tracks"]}[".position"]
    assert [k["time"] for k in pos] == list(range(12))
    np.testing.assert_allclose([k["value"] for k in pos], nao.hand_position(q), atol=1e-6)
    tracks = {t["name"]: t["keys"] for t in clips["/meshcat/overlays/ray"]["tracks"]}
    lengths = [k["value"][0] for k in tracks[".scale"]]
    np.testing.assert_allclose(lengths, np.linalg.norm(targets - nao.shoulder_position, axis=1),
                               rtol=1e-5)
    target = {t["name"]: t["keys"] for t in clips["/meshcat/overlays/target"]["tracks"]}
    np.testing.assert_allclose([k["value"] for k in target[".position"]], targets, atol=1e-6)
    np.testing.assert_allclose(viewer.q_arm, q[-1])


def test_show_after_animate_clears_the_animation(viewer):
    viewer.animate(np.tile([0.0, 0.3, 0.0, -0.5], (3, 1)))
    viewer.show([0.0, 0.3, 0.0, -0.5])
    anim = [c for c in commands(viewer) if c["type"] == "set_animation"][-1]
    assert anim["animations"] == []


# ------------------------------------------------------------------ overlays
def test_points_arrive_as_one_float32_cloud(viewer):
    rng = np.random.default_rng(0)
    p = rng.uniform(-0.2, 0.3, (100_000, 3))
    colors = vs.time_colors(len(p))
    viewer.points(p, colors)
    cmds = commands(viewer)
    clouds = [c for c in cmds if c["type"] == "set_object"
              and c["path"].startswith("/meshcat/overlays/points/")]
    assert len(clouds) == 1
    attrs = clouds[0]["object"]["geometries"][0]["data"]["attributes"]
    assert attrs["position"]["type"] == "Float32Array"
    np.testing.assert_array_equal(ext_array(attrs["position"]["array"]).reshape(-1, 3),
                                  p.astype(np.float32))
    np.testing.assert_array_equal(ext_array(attrs["color"]["array"]).reshape(-1, 3), colors)
    viewer.remove("points")
    assert not [c for c in commands(viewer) if c["path"].startswith("/meshcat/overlays/points")]


def test_points_can_be_joined_into_a_trajectory(viewer):
    p = np.random.default_rng(5).uniform(0.0, 0.3, (50, 3))
    viewer.points(p, vs.time_colors(50), name="walk")
    assert "/meshcat/overlays/walk/path" not in {c["path"] for c in commands(viewer)}  # off
    viewer.points(p, vs.time_colors(50), name="walk", lines=True)
    path = last(commands(viewer), "set_object", "/meshcat/overlays/walk/path")["object"]
    assert path["object"]["type"] == "Line" and path["materials"][0]["vertexColors"]
    attrs = path["geometries"][0]["data"]["attributes"]
    np.testing.assert_array_equal(ext_array(attrs["position"]["array"]).reshape(-1, 3),
                                  p.astype(np.float32))  # in time order
    np.testing.assert_array_equal(ext_array(attrs["color"]["array"]).reshape(-1, 3),
                                  vs.time_colors(50))
    viewer.remove("walk")


def test_lattice_units_and_grid_edges(viewer):
    rows, cols = 3, 4
    w = np.random.default_rng(1).uniform(0.0, 0.3, (rows * cols, 3))
    viewer.lattice(w, rows, cols)
    cmds = commands(viewer)
    units = last(cmds, "set_object", "/meshcat/overlays/lattice/units")["object"]
    pos = units["geometries"][0]["data"]["attributes"]["position"]["array"]
    np.testing.assert_array_equal(ext_array(pos).reshape(-1, 3), w.astype(np.float32))
    edges = last(cmds, "set_object", "/meshcat/overlays/lattice/edges")["object"]
    assert edges["object"]["type"] == "LineSegments"
    assert edges["materials"][0]["color"] == vs.rgb_int(vs.LATTICE_COLOR)
    seg = ext_array(edges["geometries"][0]["data"]["attributes"]["position"]["array"])
    seg = seg.reshape(-1, 2, 3)
    assert len(seg) == rows * (cols - 1) + (rows - 1) * cols
    # every segment joins two grid neighbours
    index = {tuple(v): j for j, v in enumerate(w.astype(np.float32))}
    for a, b in seg:
        ja, jb = index[tuple(a)], index[tuple(b)]
        assert abs(ja // cols - jb // cols) + abs(ja % cols - jb % cols) == 1


@pytest.mark.parametrize("rows, cols", [(1, 1), (1, 5), (4, 1), (5, 7)])
def test_lattice_edges_are_the_grid_neighbours(rows, cols):
    e = vs.lattice_edges(rows, cols)
    pairs = {tuple(sorted(p)) for p in e.tolist()}
    want = {(r * cols + c, r2 * cols + c2) for r in range(rows) for c in range(cols)
            for r2, c2 in ((r, c + 1), (r + 1, c)) if r2 < rows and c2 < cols}
    assert pairs == want and len(e) == len(want)


def test_target_and_ray(viewer):
    a, b = np.array([0.0, 0.098, 0.1]), np.array([0.3, 0.2, 0.05])
    viewer.target(b)
    viewer.ray(a, b)
    cmds = commands(viewer)
    np.testing.assert_allclose(matrix(last(cmds, "set_transform", "/meshcat/overlays/target"))
                               [:3, 3], b)
    T = matrix(last(cmds, "set_transform", "/meshcat/overlays/ray"))
    np.testing.assert_allclose(T @ [0, 0, 0, 1], [*a, 1], atol=1e-12)
    np.testing.assert_allclose(T @ [1, 0, 0, 1], [*b, 1], atol=1e-12)


def test_segment_frame_is_a_rotation_onto_the_segment():
    rng = np.random.default_rng(2)
    for _ in range(50):
        a, b = rng.normal(size=3), rng.normal(size=3)
        T, length = vs.segment_frame(a, b)
        R = T[:3, :3]
        np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-12)
        assert np.linalg.det(R) == pytest.approx(1.0)
        np.testing.assert_allclose(a + length * R[:, 0], b, atol=1e-12)
    T, _ = vs.segment_frame([0, 0, 0], [0, 0, 2.0])  # along the helper axis
    np.testing.assert_allclose(T[:3, 0], [0, 0, 1], atol=1e-12)


def test_frustum_corners_project_onto_the_image_corners():
    cam = PinholeCamera.nao_bottom()
    seg = vs.frustum_segments(cam, 0.4).astype(float)
    corners = seg[1:8:2]
    uv, depth = cam.project(corners)
    np.testing.assert_allclose(depth, 0.4)
    np.testing.assert_allclose(uv, [[0, 0], [640, 0], [640, 480], [0, 480]], atol=1e-4)
    np.testing.assert_allclose(seg[0:8:2], 0.0)


def test_camera_set_through_the_scene_tree(viewer):
    viewer.camera([0.8, 0.6, 0.5], [0.1, 0.1, 0.1])
    cmds = commands(viewer)
    np.testing.assert_allclose(matrix(last(cmds, "set_transform", "/Cameras/default"))[:3, 3],
                               [0.1, 0.1, 0.1])
    prop = last(cmds, "set_property", "/Cameras/default/rotated/<object>")
    assert prop["property"] == "position"
    np.testing.assert_allclose(prop["value"], [0.7, 0.4, -0.5])  # (dx, dz, -dy): y-up inside
    viewer.camera()


# -------------------------------------------------------------------- export
def test_save_static_is_atomic_and_self_contained(viewer, tmp_path, monkeypatch):
    out = tmp_path / "scene.html"
    out.write_text("old")
    assert viewer.save_static(out) == out
    html = out.read_text()
    assert html.lstrip().startswith("<!DOCTYPE html>") and "MeshCat.Viewer" in html
    assert "src=" not in html.split("<script>")[0]  # no external script
    assert [p.name for p in tmp_path.iterdir()] == ["scene.html"]

    assert (out.stat().st_mode & 0o777) == 0o666 & ~current_umask()  # the umask's mode

    def fail(*args):
        raise OSError("disk full")

    monkeypatch.setattr(os, "replace", fail)
    with pytest.raises(ViewerError, match="disk full"):
        save_html(out, "<html>new</html>")
    assert out.read_text() == html  # the old file stays whole
    assert [p.name for p in tmp_path.iterdir()] == ["scene.html"]  # no temporary left


# ----------------------------------------------------------------- lifetime
def test_close_stops_and_reaps_the_server():
    v = ArmViewer()
    pid = v.server_pid
    assert pid_alive(pid)
    v.close()
    assert not pid_alive(pid)
    with pytest.raises(ProcessLookupError):
        os.kill(pid, 0)  # reaped, not a zombie
    v.close()  # idempotent
    assert v.closed and "closed" in repr(v)
    with pytest.raises(ViewerError, match="closed"):
        v.show([0.0, 0.3, 0.0, -0.5])


def test_server_dies_with_its_parent_even_on_sigkill(tmp_path):
    code = (
        "import sys, time; from nao_kin import ArmViewer; v = ArmViewer(); "
        "print(v.server_pid, flush=True); time.sleep(60)"
    )
    proc = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE,
                            stderr=subprocess.DEVNULL, text=True)
    server = None
    try:
        server = int(proc.stdout.readline())
        assert pid_alive(server)
        proc.send_signal(signal.SIGKILL)  # no handler, no atexit: only the watchdog
        proc.wait(timeout=10)
        assert wait_gone(server, 10.0), "the server outlived its parent"
    finally:
        proc.kill()
        proc.wait()
        if server is not None and pid_alive(server):
            os.kill(server, signal.SIGKILL)


def test_connects_to_a_running_server_and_leaves_it_running():
    server = MeshcatServer()
    try:
        with ArmViewer(zmq_url=server.zmq_url) as v:
            assert v.server_pid is None and v.url == server.web_url
            v.points(np.zeros((3, 3)))
        assert server.alive
    finally:
        server.stop()
    assert not server.alive


def test_no_server_at_the_address():
    t0 = time.monotonic()
    with pytest.raises(ViewerError, match="no meshcat server answers"):
        ArmViewer(zmq_url="tcp://127.0.0.1:1", timeout_s=0.3)
    assert time.monotonic() - t0 < 10
    with pytest.raises(ViewerError, match="cannot reach"):
        ArmViewer(zmq_url="not an address", timeout_s=0.3)
    with pytest.raises(InputError, match="zmq_url"):
        ArmViewer(zmq_url=6000)


def test_server_that_does_not_report_is_stopped():
    with pytest.raises(ViewerError, match="did not report"):
        MeshcatServer(timeout_s=0.001)


def test_missing_meshcat_says_what_to_install(monkeypatch):
    monkeypatch.setitem(sys.modules, "meshcat", None)
    with pytest.raises(ViewerError, match="pip install"):
        ArmViewer()


def test_importing_nao_kin_does_not_import_meshcat():
    code = "import sys, nao_kin; print('meshcat' in sys.modules, 'zmq' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "False"]


# -------------------------------------------------------------- bad inputs
BAD_CALLS = [
    ("show", ([0.0, 0.3, 0.0],), {}, InputError, r"\(\.\.\., 4\)"),
    ("show", (np.tile([0.0, 0.3, 0.0, -0.5], (2, 1)),), {}, InputError, "one posture"),
    ("show", ([0.0, 0.3, 0.0, 0.5],), {}, JointLimitError, "LElbowRoll"),
    ("show", ([0.0, 0.3, np.nan, -0.5],), {}, InputError, "finite"),
    ("show", ([0.0, 0.3, 0.0, -0.5], [0.0, 0.0, 0.0]), {}, InputError, r"\(\.\.\., 2\)"),
    ("animate", (np.zeros((0, 4)),), {}, InputError, "n_frames"),
    ("animate", (np.tile([0.0, 0.3, 0.0, -0.5], (3, 1)), np.zeros((2, 2))), {}, InputError,
     "q_head_seq"),
    ("animate", (np.tile([0.0, 0.3, 0.0, -0.5], (3, 1)),), {"target_seq": np.zeros((2, 3))},
     InputError, "target_seq"),
    ("animate", (np.tile([0.0, 0.3, 0.0, -0.5], (3, 1)),), {"fps": 0}, InputError, "fps"),
    ("animate", (np.tile([0.0, 0.3, 0.0, -0.5], (3, 1)),), {"repetitions": 0}, InputError,
     "repetitions"),
    ("points", (np.zeros((5, 2)),), {}, InputError, r"\(\.\.\., 3\)"),
    ("points", (np.zeros((0, 3)),), {}, InputError, "no points"),
    ("points", ([[0.0, np.inf, 0.0]],), {}, InputError, "finite"),
    ("points", (np.zeros((5, 3)), np.zeros((4, 3))), {}, InputError, r"\(5, 3\)"),
    ("points", (np.zeros((5, 3)), [255, 0, 0]), {}, InputError, "255"),
    ("points", (np.zeros((5, 3)),), {"size": -1.0}, InputError, "size"),
    ("points", (np.zeros((5, 3)),), {"name": "a/b"}, InputError, "overlay name"),
    ("lattice", (np.zeros((6, 3)), 2, 2), {}, InputError, r"\(4, 3\)"),
    ("lattice", (np.zeros((4, 3)), 0, 4), {}, InputError, "rows"),
    ("lattice", (np.zeros((4, 3)), 2, 2.0), {}, InputError, "cols"),
    ("lattice", (np.zeros((4, 3)), 2, 2), {"color": (0.0, 0.0, 2.0)}, InputError, "RGB"),
    ("target", (np.zeros((2, 3)),), {}, InputError, "one point"),
    ("ray", ([0.1, 0.1, 0.1], [0.1, 0.1, 0.1]), {}, InputError, "coincide"),
    ("frustum", (-0.1,), {}, InputError, "depth_m"),
    ("frustum", (0.2, "bottom"), {}, InputError, "PinholeCamera"),
    ("camera", ([0.1, 0.1, 0.1], [0.1, 0.1, 0.1]), {}, InputError, "coincide"),
    ("points", (np.zeros((5, 3)),), {"lines": 1}, InputError, "lines"),
    ("points", (np.zeros((5, 3)),), {"label": ""}, InputError, "label"),
    ("lattice", (np.zeros((4, 3)), 2, 2), {"size": 0.0}, InputError, "size"),
    ("target", ([0.1, 0.1, 0.1],), {"radius": -0.01}, InputError, "radius"),
]


@pytest.mark.parametrize("method, args, kwargs, error, match", BAD_CALLS,
                         ids=[f"{c[0]}-{i}" for i, c in enumerate(BAD_CALLS)])
def test_bad_input_raises_nao_kin_errors(viewer, method, args, kwargs, error, match):
    with pytest.raises(error, match=match):
        getattr(viewer, method)(*args, **kwargs)


def test_bad_constructor_and_output_arguments(viewer, tmp_path):
    with pytest.raises(InputError, match="Body"):
        ArmViewer(body="nao")
    with pytest.raises(InputError, match="timeout_s"):
        ArmViewer(timeout_s=-1)
    with pytest.raises(ViewerError, match="does not exist"):
        viewer.save_static(tmp_path / "missing" / "scene.html")
