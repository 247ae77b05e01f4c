"""The yaw-dependent head pitch limits: the table, its interpolation, look_at with it."""

from __future__ import annotations

import numpy as np
import pytest

from nao_kin.bodies import get_body
from nao_kin.errors import InputError
from nao_kin.gaze.pitch_limits import NAO_V5, PitchLimits, pitch_bounds

#: The page's degree columns (HeadYaw, HeadPitch min, max), which the radian rows must match.
DEGREES = np.array([
    [-119.52, -25.73, 18.91], [-87.49, -18.91, 11.46], [-62.45, -24.64, 17.19],
    [-51.74, -27.50, 18.91], [-43.32, -31.40, 21.20], [-27.85, -38.50, 24.18],
    [0.0, -38.50, 29.51], [27.85, -38.50, 24.18], [43.32, -31.40, 21.20],
    [51.74, -27.50, 18.91], [62.45, -24.64, 17.19], [87.49, -18.91, 11.46],
    [119.52, -25.73, 18.91],
])


@pytest.fixture(scope="module")
def nao():
    return get_body("nao")


def test_the_radian_rows_match_the_degree_columns():
    rows = np.stack(NAO_V5.arrays(), axis=1)
    np.testing.assert_allclose(rows, np.radians(DEGREES), atol=2e-4)


def test_the_table_is_symmetric_in_yaw_and_within_the_box(nao):
    np.testing.assert_array_equal(NAO_V5.yaw_rad, -NAO_V5.yaw_rad[::-1])
    np.testing.assert_array_equal(NAO_V5.pitch_min_rad, NAO_V5.pitch_min_rad[::-1])
    assert np.all(NAO_V5.pitch_min_rad >= nao.head_lower[1] - 1e-4)
    assert np.all(NAO_V5.pitch_max_rad <= nao.head_upper[1] + 2e-4)


def test_bounds_hit_the_rows_and_are_linear_between_them():
    lo, hi = NAO_V5.bounds(NAO_V5.yaw_rad)
    np.testing.assert_array_equal(lo, NAO_V5.pitch_min_rad)
    np.testing.assert_array_equal(hi, NAO_V5.pitch_max_rad)
    mid = 0.5 * (NAO_V5.yaw_rad[1:] + NAO_V5.yaw_rad[:-1])
    lo_mid, hi_mid = NAO_V5.bounds(mid)
    np.testing.assert_allclose(lo_mid, 0.5 * (NAO_V5.pitch_min_rad[1:] + NAO_V5.pitch_min_rad[:-1]),
                               atol=1e-15)
    np.testing.assert_allclose(hi_mid, 0.5 * (NAO_V5.pitch_max_rad[1:] + NAO_V5.pitch_max_rad[:-1]),
                               atol=1e-15)
    lo_out, hi_out = NAO_V5.bounds([-3.0, 3.0])  # the end rows hold beyond the table
    np.testing.assert_array_equal(lo_out, NAO_V5.pitch_min_rad[[0, -1]])
    np.testing.assert_array_equal(hi_out, NAO_V5.pitch_max_rad[[0, -1]])


def test_the_compiled_scalar_form_equals_the_array_form():
    yaw = np.random.default_rng(3).uniform(-2.3, 2.3, 2000)
    yaw[:13] = NAO_V5.yaw_rad
    lo, hi = NAO_V5.bounds(yaw)
    got = np.array([pitch_bounds(y, *NAO_V5.arrays()) for y in yaw])
    np.testing.assert_allclose(got[:, 0], lo, rtol=0, atol=1e-15)
    np.testing.assert_allclose(got[:, 1], hi, rtol=0, atol=1e-15)


def test_clip_and_contains():
    q = np.array([[0.0, 0.6], [1.5, -0.6], [0.2, 0.0]])
    c = NAO_V5.clip(q)
    assert NAO_V5.contains(c).all()
    assert list(NAO_V5.contains(q)) == [False, False, True]
    np.testing.assert_array_equal(c[2], q[2])
    np.testing.assert_array_equal(c[:, 0], q[:, 0])


@pytest.mark.parametrize("bad", [
    dict(yaw_rad=[0.0], pitch_min_rad=[0.0], pitch_max_rad=[1.0]),
    dict(yaw_rad=[1.0, 0.0], pitch_min_rad=[0.0, 0.0], pitch_max_rad=[1.0, 1.0]),
    dict(yaw_rad=[0.0, 1.0], pitch_min_rad=[0.0, 2.0], pitch_max_rad=[1.0, 1.0]),
    dict(yaw_rad=[0.0, np.nan], pitch_min_rad=[0.0, 0.0], pitch_max_rad=[1.0, 1.0]),
])
def test_a_bad_table_is_refused(bad):
    with pytest.raises(InputError):
        PitchLimits(**bad)


def test_look_at_with_the_table(nao):
    rng = np.random.default_rng(0)
    p = rng.uniform(-0.5, 0.5, (20_000, 3))
    q_box, clipped_box = nao.look_at(p)
    q, clipped = nao.look_at(p, yaw_dependent_pitch=True)
    assert NAO_V5.contains(q).all()
    assert np.all((q >= nao.head_lower) & (q <= nao.head_upper))
    np.testing.assert_array_equal(q[:, 0], q_box[:, 0])  # the yaw is the box's
    inside = NAO_V5.contains(q_box)
    np.testing.assert_array_equal(q[inside], q_box[inside])  # nothing changes within the table
    changed = ~inside
    assert changed.any() and inside.any()
    assert clipped[changed].all()  # a point the table keeps off the axis is flagged
    np.testing.assert_array_equal(clipped[inside], clipped_box[inside])


def test_bodies_without_a_table_ignore_the_switch():
    tiago = get_body("tiago")
    assert tiago.head_pitch_limits is None
    p = np.array([[0.6, 0.2, 0.3], [0.4, -0.3, 0.1]])
    q_box = tiago.look_at(p)[0]
    np.testing.assert_array_equal(q_box, tiago.look_at(p, yaw_dependent_pitch=True)[0])
