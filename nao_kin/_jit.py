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

#: Decorator: a kernel with :data:`EXACT_OPTIONS`.
exact = numba.njit(**EXACT_OPTIONS)

__all__ = ["EXACT_OPTIONS", "FK_OPTIONS", "exact"]
