"""The pinhole camera: published intrinsics, project/back-project round trips."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nao_kin import InputError, PinholeCamera


def test_nao_bottom_from_field_of_view():
    cam = PinholeCamera.nao_bottom()
    assert (cam.width, cam.height) == (640, 480)
    assert 543 < cam.fx < 545 and 543 < cam.fy < 545  # NAO_FACTS: about 543-545 px
    # the image edges are at half the field of view
    assert math.degrees(2 * math.atan(cam.cx / cam.fx)) == pytest.approx(60.97)
    assert math.degrees(2 * math.atan(cam.cy / cam.fy)) == pytest.approx(47.64)
    small = PinholeCamera.nao_bottom(320, 240)
    assert small.fx == pytest.approx(cam.fx / 2)


@settings(max_examples=100, deadline=None)
@given(
    st.floats(0.0, 639.99), st.floats(0.0, 479.99), st.floats(0.05, 5.0)
)
def test_backproject_then_project_round_trip(u, v, depth):
    cam = PinholeCamera.nao_bottom()
    p = cam.backproject([u, v], depth)
    uv, z = cam.project(p)
    np.testing.assert_allclose(uv, [u, v], atol=1e-9)
    assert z == pytest.approx(depth)


def test_project_then_backproject_round_trip():
    rng = np.random.default_rng(0)
    cam = PinholeCamera.nao_bottom()
    p = rng.uniform([-1, -1, 0.1], [1, 1, 3], (1000, 3))
    uv, z = cam.project(p)
    np.testing.assert_allclose(cam.backproject(uv, z), p, atol=1e-12)


def test_behind_camera_is_nan_and_outside():
    cam = PinholeCamera.nao_bottom()
    uv, z = cam.project([[0.0, 0.0, -1.0], [0.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    assert np.isnan(uv[:2]).all()
    np.testing.assert_allclose(uv[2], [cam.cx, cam.cy])
    np.testing.assert_array_equal(cam.in_image(uv), [False, False, True])


def test_in_image_margin():
    cam = PinholeCamera.nao_bottom()
    uv = np.array([[5.0, 240.0], [320.0, 240.0], [636.0, 10.0], [-0.1, 100.0], [640.0, 100.0]])
    np.testing.assert_array_equal(cam.in_image(uv), [True, True, True, False, False])
    np.testing.assert_array_equal(cam.in_image(uv, margin_px=6), [False, True, False, False, False])


@pytest.mark.parametrize(
    "kwargs", [dict(width=0), dict(fx=-1.0), dict(cy=float("nan")), dict(fy=float("inf"))]
)
def test_bad_intrinsics_raise(kwargs):
    base = dict(width=640, height=480, fx=540.0, fy=540.0, cx=320.0, cy=240.0)
    base.update(kwargs)
    with pytest.raises(InputError):
        PinholeCamera(**base)


def test_bad_inputs_raise():
    cam = PinholeCamera.nao_bottom()
    with pytest.raises(InputError, match="shape"):
        cam.project(np.zeros((5, 2)))
    with pytest.raises(InputError, match="NaN"):
        cam.project([0.0, np.nan, 1.0])
    with pytest.raises(InputError, match="does not match"):
        cam.backproject(np.zeros((4, 2)), np.ones(3))
    with pytest.raises(InputError):
        cam.in_image(np.zeros(3))
    with pytest.raises(InputError, match="resolution|delivers"):
        PinholeCamera.nao_bottom(800, 600)


def test_dict_round_trip():
    cam = PinholeCamera.nao_bottom()
    assert PinholeCamera.from_dict(cam.to_dict()) == cam
