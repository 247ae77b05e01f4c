"""The rotation about a unit axis, as nine scalars, for the compiled kernels that place links."""

from __future__ import annotations

import numba

from nao_kin._jit import EXACT_OPTIONS


@numba.njit(inline="always", **EXACT_OPTIONS)
def axis_rotation(x, y, z, c, s):  # pragma: no cover - jitted
    """Rodrigues: the rotation of cosine ``c``, sine ``s`` about the unit axis ``(x, y, z)``.

    Returns the entries ``r00, r01, r02, r10, ..., r22`` row by row.
    """
    v = 1.0 - c
    return (c + v * x * x, v * x * y - s * z, v * x * z + s * y,
            v * y * x + s * z, c + v * y * y, v * y * z - s * x,
            v * z * x - s * y, v * z * y + s * x, c + v * z * z)


__all__ = ["axis_rotation"]
