"""The numba options of ``babbling``, in one place.

``cache=True`` keeps compiled kernels between processes; fast-math stays off
so that a session's bytes do not depend on whether a kernel was compiled
fresh or loaded from the cache (datasets are compared by fingerprint).
"""

from __future__ import annotations

import numba

#: Options of every ``babbling`` kernel.
OPTIONS = {"cache": True, "fastmath": False}


def jit(function):
    """Compile ``function`` with :data:`OPTIONS` (``numba.njit``)."""
    return numba.njit(**OPTIONS)(function)
