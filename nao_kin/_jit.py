"""The numba options of ``nao_kin``, in one place.

Every kernel is cached on disk (``cache=True``). LLVM fast-math
(reassociation, contraction) rounds differently in freshly compiled and in
cached code, so results could depend on the process: it is off everywhere a
result must be bit-identical across processes (the gaze, the IK, the limit
checks) and on only for the batched forward-kinematics kernels of
:mod:`nao_kin._kernels` (checked against Pinocchio to 1e-10, not bit for bit).
No global numba configuration is changed.
"""

from __future__ import annotations

import numba

#: Options of every kernel whose results must be the same in every process.
EXACT_OPTIONS = {"cache": True, "fastmath": False}
#: Options of the batched FK kernels only.
FK_OPTIONS = {"cache": True, "fastmath": True}

#: Options of a frame loop that allocates nothing: :data:`EXACT_OPTIONS` with numba's
#: reference counting off (``_nrt=False``). With it on, every call of an inlined
#: helper that takes arrays and branches inside costs an atomic increment and
#: decrement per array (numba's pruning pass leaves them when they straddle the
#: branch): about 18 ns per array and call, measured, more than the arithmetic of
#: the per-frame helpers of the tracking loop and the occlusion gate. Such a loop
#: cannot allocate (neither can anything it calls), so its caller passes every
#: work array in.
LOOP_OPTIONS = {**EXACT_OPTIONS, "_nrt": False}

#: Decorator: a kernel with :data:`EXACT_OPTIONS`.
exact = numba.njit(**EXACT_OPTIONS)

__all__ = ["EXACT_OPTIONS", "FK_OPTIONS", "LOOP_OPTIONS", "exact"]
