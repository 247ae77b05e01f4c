"""The viewer without a server (``serve=False``): the same scene, recorded, as a static page."""

import numpy as np
import pytest

pytest.importorskip("meshcat", reason="the viewer needs meshcat: pip install 'meshcat>=0.3.2'")

from nao_kin import ArmViewer, InputError, NaoModel  # noqa: E402
from nao_kin.viewer import scene_commands  # noqa: E402
from nao_kin.viewer.recorder import GENERATOR  # noqa: E402


def draw(viewer: ArmViewer) -> str:
    """A scene with overlays drawn, replaced and removed; its static page."""
    rng = np.random.default_rng(0)
    viewer.points(rng.uniform(-0.1, 0.1, (50, 3)), name="cloud")
    viewer.lattice(rng.uniform(-0.1, 0.1, (12, 3)), 3, 4, name="map")
    viewer.points(rng.uniform(-0.1, 0.1, (20, 3)), name="cloud")  # replaces the first cloud
    viewer.target([0.15, 0.1, 0.1])
    viewer.remove("map")
    viewer.animate(np.repeat(viewer.q_arm[None], 3, axis=0), fps=10)
    return viewer.static_html()


def shape(html: str) -> list[tuple[str, str]]:
    """Each command's type and path, in page order (uuids differ from one run to the next)."""
    return [(c["type"], c.get("path", "")) for c in scene_commands(html)]


@pytest.fixture(scope="module")
def pages():
    body = NaoModel.load()
    with ArmViewer(body) as live, ArmViewer(body, serve=False) as offline:
        assert offline.url is None and offline.zmq_url is None and offline.server_pid is None
        return draw(live), draw(offline)


def test_the_recorded_scene_is_the_one_a_server_keeps(pages):
    live, offline = pages
    assert shape(offline) == shape(live)
    assert len(shape(offline)) > 20
    assert ("set_object", "/meshcat/overlays/map/units") not in shape(offline)  # removed


def test_the_offline_page_is_whole_marked_and_self_contained(pages):
    html = pages[1]
    assert html.startswith("<!DOCTYPE html>") and html.rstrip().endswith("</html>")
    assert f'<meta name="generator" content="{GENERATOR}' in html[:1000]
    assert "src=" not in html.split("<script>")[1][:200] and "nao-legend" in html


@pytest.mark.parametrize("kwargs", [{"zmq_url": "tcp://127.0.0.1:6000"}, {"open": True}])
def test_a_viewer_without_a_server_takes_no_address_and_opens_no_page(kwargs):
    with pytest.raises(InputError, match="serve=False"):
        ArmViewer(NaoModel.load(), serve=False, **kwargs)


def test_frustum_and_camera_work_offline():
    with ArmViewer(NaoModel.load(), serve=False) as v:
        v.frustum(depth_m=0.5)
        v.camera([1.0, 0.0, 0.5], [0.0, 0.0, 0.2])
        paths = {c["path"] for c in scene_commands(v.static_html())}
    assert "/meshcat/overlays/frustum/lines" in paths and "/Cameras/default" in paths
