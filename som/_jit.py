"""numba options of ``som``, in one place: every compiled kernel uses :data:`kernel`.

Kernels are cached on disk (``cache=True``) so that a new process loads them
instead of compiling. Fast-math stays OFF (:data:`FASTMATH`): with
reassociation or contraction, LLVM rounds differently when a kernel is
compiled fresh (callees inlined) than when it is loaded from numba's cache,
so the same seed would give different maps in two processes. The maps must
be bit-identical across processes, so no kernel of ``som`` may turn it on.
"""

from __future__ import annotations

import numpy as np
from numba import njit

#: Fast-math for som's kernels: off, see the module docstring.
FASTMATH = False

#: The options every som kernel is compiled with.
JIT_OPTIONS = {"cache": True, "fastmath": FASTMATH}

#: Decorator for a compiled kernel of ``som``.
kernel = njit(**JIT_OPTIONS)



def read_only(a: np.ndarray) -> np.ndarray:
    """``a``, or a read-only view of it: one array type for a kernel whatever the caller holds.

    numba compiles a kernel once per argument type, and writable and
    read-only arrays are different types; a kernel that only reads an array
    takes it read-only so that it is compiled once.
    """
    if not a.flags.writeable:
        return a
    view = a.view()
    view.flags.writeable = False
    return view


__all__ = ["FASTMATH", "JIT_OPTIONS", "kernel", "read_only"]
