"""How much of a body's babbling a tracking head can see: the measure behind its ranges."""

from __future__ import annotations

import numpy as np

from nao_kin.errors import InputError
from nao_kin.transforms import invert_pose, transform_points

#: The depth range (optical z, m) of the measure.
DEPTH_RANGE_M = (0.1, 2.0)


def visibility_fraction(body, n_samples: int = 20000, seed: int = 0,
                        depth_range_m: tuple[float, float] = DEPTH_RANGE_M) -> float:
    """Fraction of uniform babbling postures whose marker a tracking head sees centred.

    Postures are drawn uniformly in ``body.babbling_ranges_rad``; one counts
    when :meth:`~nao_kin.body.Body.look_at` centres its marker (not
    clipped) and the marker then lies in ``depth_range_m`` in front of the
    camera. A fixed camera (no head) counts the markers in the depth range
    that project into the image. Self-occlusion and the marker's facing are
    not modelled.

    Parameters
    ----------
    body : nao_kin.body.Body
    n_samples : int
    seed : int
    depth_range_m : (float, float)

    Returns
    -------
    float, in [0, 1]

    Raises
    ------
    InputError
        On a non-positive sample count or an empty depth range.
    """
    if not (isinstance(n_samples, int) and n_samples > 0):
        raise InputError(f"n_samples must be a positive int, got {n_samples!r}")
    near, far = depth_range_m
    if not 0 <= near < far:
        raise InputError(f"depth_range_m must be (near, far) with 0 <= near < far, "
                         f"got {depth_range_m!r}")
    rng = np.random.default_rng(seed)
    lo, hi = body.babbling_ranges_rad[:, 0], body.babbling_ranges_rad[:, 1]
    p = body.marker_position(rng.uniform(lo, hi, (n_samples, body.n_arm)))
    if body.has_head:
        q_head, clipped = body.look_at(p)
        seen = ~clipped
    else:
        q_head = np.zeros((n_samples, 0))
        seen = np.ones(n_samples, dtype=bool)
    p_cam = transform_points(invert_pose(body.camera_pose(q_head)), p)
    z = p_cam[:, 2]
    if not body.has_head:
        uv, _ = body.camera.project(p_cam)
        seen &= body.camera.in_image(uv)
    return float(np.mean(seen & (z >= near) & (z <= far)))


__all__ = ["DEPTH_RANGE_M", "visibility_fraction"]
