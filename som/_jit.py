"""numba options of ``som``, in one place: every compiled kernel uses :data:`kernel`.

Kernels are cached on disk (``cache=True``) so that a new process loads them
instead of compiling. Fast-math stays OFF (:data:`FASTMATH`): with
reassociation or contraction, LLVM rounds differently when a kernel is
compiled fresh (callees inlined) than when it is loaded from numba's cache,
so the same seed would give different maps in two processes. The maps must
be bit-identical across processes, so no kernel of ``som`` may turn it on.
"""

from __future__ import annotations

from numba import njit

#: Fast-math for som's kernels: off, see the module docstring.
FASTMATH = False

#: The options every som kernel is compiled with.
JIT_OPTIONS = {"cache": True, "fastmath": FASTMATH}

#: Decorator for a compiled kernel of ``som``.
kernel = njit(**JIT_OPTIONS)

__all__ = ["FASTMATH", "JIT_OPTIONS", "kernel"]
