"""The static scene in a real browser: headless Chromium renders it and the colours show.

Chromium renders WebGL in software here (SwiftShader, through
``--enable-unsafe-swiftshader``; ``--use-gl=swiftshader`` gives a blank
page). The screenshot is read back and its pixels are classified by hue, so
shading (darker, or whitened by highlights) keeps a colour in its class.
"""

import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("meshcat", reason="the viewer needs meshcat: pip install 'meshcat>=0.3.2'")

from matplotlib.colors import rgb_to_hsv  # noqa: E402
from matplotlib.image import imread  # noqa: E402

from nao_kin import ArmViewer  # noqa: E402

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
pytestmark = pytest.mark.skipif(
    CHROMIUM is None,
    reason="no chromium on PATH; install Debian's: apt-get update && apt-get install -y chromium",
)

#: Hue bands (degrees) and the least saturation and value of each colour class.
ORANGE = (15.0, 40.0)  # the arm, rgba(1.0, 0.45, 0.0): 27 degrees
BLUE = (215.0, 240.0)  # the lattice, (0.1, 0.3, 1.0): 228 degrees
GREEN = (120.0, 160.0)  # the test's points, (0.1, 0.7, 0.3): 141 degrees
POINTS_GREEN = (0.1, 0.7, 0.3)
ARM_UP = [-1.0, 1.0, -0.5, -0.6]
ARM_DOWN = [1.4, 0.2, 0.0, -0.2]


def screenshot(html: Path, png: Path) -> np.ndarray:
    """Render ``html`` with headless Chromium; the picture as RGB floats, shape (768, 1024, 3)."""
    with tempfile.TemporaryDirectory(prefix="chromium-profile-") as profile:
        cmd = [
            CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
            "--no-first-run", "--disable-background-networking", "--disable-component-update",
            "--disable-sync", "--disable-dev-shm-usage", "--enable-unsafe-swiftshader",
            f"--user-data-dir={profile}", "--window-size=1024,768",
            "--virtual-time-budget=10000", f"--screenshot={png}", f"file://{html}",
        ]
        done = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert png.is_file(), f"chromium wrote no screenshot (status {done.returncode}):\n" + \
        done.stderr[-2000:]
    img = imread(png)[..., :3]
    assert img.shape == (768, 1024, 3)
    return img


def colour_mask(img: np.ndarray, hue_deg: tuple[float, float], min_sat: float = 0.6,
                min_val: float = 0.3) -> np.ndarray:
    hsv = rgb_to_hsv(np.clip(img, 0.0, 1.0))
    hue = hsv[..., 0] * 360.0
    return (hue >= hue_deg[0]) & (hue <= hue_deg[1]) & (hsv[..., 1] >= min_sat) & \
        (hsv[..., 2] >= min_val)


def centroid(mask: np.ndarray) -> np.ndarray:
    ys, xs = np.nonzero(mask)
    return np.array([xs.mean(), ys.mean()])


@pytest.fixture(scope="module")
def renders(tmp_path_factory):
    """Four static pages rendered once: the full scene, the arm up, the arm down, an animation."""
    out = tmp_path_factory.mktemp("browser")
    rng = np.random.default_rng(0)
    with ArmViewer() as v:
        pages = {}
        v.show(ARM_UP)
        pages["up"] = v.save_static(out / "up.html")
        v.show(ARM_DOWN)
        pages["down"] = v.save_static(out / "down.html")
        v.animate(np.linspace(ARM_DOWN, ARM_UP, 15), fps=30)
        pages["animated"] = v.save_static(out / "animated.html")
        v.show([0.2, 0.4, -0.5, -0.9])
        grid = np.stack(np.meshgrid(np.linspace(-0.05, 0.25, 5), np.linspace(0.0, 0.3, 5),
                                    indexing="ij"), axis=-1).reshape(-1, 2)
        v.lattice(np.column_stack([np.full(25, 0.22), grid]), 5, 5)
        v.points(rng.uniform([0.05, -0.05, -0.05], [0.3, 0.3, 0.3], (2000, 3)), POINTS_GREEN)
        pages["scene"] = v.save_static(out / "scene.html")
    return {k: screenshot(p, p.with_suffix(".png")) for k, p in pages.items()}


def test_arm_lattice_and_points_appear_in_the_browser(renders):
    img = renders["scene"]
    assert colour_mask(img, ORANGE).sum() > 300, "the arm's orange is missing"
    assert colour_mask(img, BLUE).sum() > 300, "the lattice's blue is missing"
    assert colour_mask(img, GREEN, min_sat=0.5).sum() > 300, "the points' green is missing"


def test_a_scene_without_lattice_has_no_lattice_blue(renders):
    # the control for the test above: the classes do not fire on the robot or background
    img = renders["up"]
    assert colour_mask(img, ORANGE).sum() > 300
    assert colour_mask(img, BLUE).sum() < 20
    assert colour_mask(img, GREEN, min_sat=0.5).sum() < 20


def test_animation_plays_in_the_static_page(renders):
    up, down = (centroid(colour_mask(renders[k], ORANGE)) for k in ("up", "down"))
    assert np.linalg.norm(up - down) > 30, "the two postures should look different"
    end = centroid(colour_mask(renders["animated"], ORANGE))
    # down -> up in half a second: after the page's ten seconds it rests on the last frame
    assert np.linalg.norm(end - up) < 0.2 * np.linalg.norm(end - down)
