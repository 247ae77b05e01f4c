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


def jit_inline(function):
    """:func:`jit`, inlined into its callers in numba's IR (``inline="always"``).

    For the small dispatchers of the tracking loop: inlined, their branch on
    the kind of head is loop-invariant, so the compiler can hoist it out of
    the loop over the frames.
    """
    return numba.njit(inline="always", **OPTIONS)(function)


def jit_loop(function):
    """:func:`jit` for a frame loop that allocates nothing (:data:`nao_kin._jit.LOOP_OPTIONS`).

    numba's reference counting is off in it: the per-frame helpers it inlines
    take many arrays, and counting their references cost more than the helpers'
    arithmetic. The caller passes every work array in.
    """
    return numba.njit(**OPTIONS, _nrt=False)(function)
