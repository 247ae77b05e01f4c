"""How the inverse-kinematics kernels are compiled (numba), and why so.

``solve_ik`` must compile quickly on a fresh install (an empty numba cache):
numba types and lowers every kernel, and LLVM optimizes and compiles each
kernel's module *with the code of every kernel it calls* (linked in and
compiled again). The kernels of :mod:`nao_kin.ik.swivel`,
:mod:`nao_kin.ik.refine` and :mod:`nao_kin.ik.search` therefore follow a few
rules:

- one entry point called from Python (:func:`~nao_kin.ik.search.solve_batch`,
  reached and pointing targets alike), which holds the search itself: the
  large pieces are compiled once, not once per caller;
- only three kernels with many callers are modules of their own
  (:func:`~nao_kin.ik.refine.evaluate`, :func:`~nao_kin.ik.refine.refine`,
  :func:`~nao_kin.ik.refine.minimize_cost`) (decorator :data:`kernel`, no
  Python wrapper);
- small helpers are inlined by LLVM (:data:`inline`): compiled once,
  however many call sites; the few pieces with one or two call sites are
  inlined by numba (:data:`inline_ir`), which copies and types them again at
  each call site (a cost growing with the square of their size: kept for
  mid-sized ones);
- arguments are float64 arrays of one type each (the geometry, a target, a
  work array: offsets as constants), never heterogeneous tuples, and never
  constant integers, which numba would compile a kernel for once per value;
- the options of :mod:`nao_kin._jit` (``cache=True``, no fast-math), no global
  numba configuration.

The geometry reaches the vectorized loops as values (:func:`values`), so
that they stay in registers.
"""

from __future__ import annotations

import numba
from numba.core import cgutils, types
from numba.core.errors import RequireLiteralValue, TypingError
from numba.extending import intrinsic

from nao_kin._jit import EXACT_OPTIONS

#: No LLVM fast-math (:data:`nao_kin._jit.EXACT_OPTIONS`): reassociation and contraction
#: round differently in freshly compiled and cached code, which would make results depend
#: on the process.
_OPTIONS = {**EXACT_OPTIONS, "error_model": "numpy"}
_INTERNAL = {"no_cpython_wrapper": True, "no_cfunc_wrapper": True, **_OPTIONS}

#: Kernels called from Python (no C-callback wrapper: never passed as a function).
entry = numba.njit(no_cfunc_wrapper=True, **_OPTIONS)
#: Kernels called from several kernels: a module of their own, no Python wrapper.
kernel = numba.njit(**_INTERNAL)
#: Small kernels, inlined into their callers by LLVM.
inline = numba.njit(forceinline=True, **_INTERNAL)
#: Kernels with one or two call sites, inlined by numba before typing.
inline_ir = numba.njit(inline="always", **_INTERNAL)


@intrinsic
def values(typingctx, array, n):  # pragma: no cover - jitted
    """The first ``n`` entries (a constant) of a 1-D contiguous array, as a tuple.

    Straight loads, emitted in the caller (numba's ``to_fixed_tuple`` builds
    the tuple in a loop, in a function of its own).
    """
    if not isinstance(n, types.IntegerLiteral):
        raise RequireLiteralValue("values(array, n): n must be a constant")
    if not (isinstance(array, types.Array) and array.ndim == 1 and array.layout == "C"):
        raise TypingError(f"values(array, n): array must be 1-D contiguous, got {array}")
    tuple_type = types.UniTuple(array.dtype, n.literal_value)

    def codegen(context, builder, signature, args):
        data = context.make_array(signature.args[0])(context, builder, args[0]).data
        out = context.get_constant_undef(tuple_type)
        for i in range(tuple_type.count):
            out = builder.insert_value(out, builder.load(cgutils.gep_inbounds(builder, data, i)), i)
        return out

    return tuple_type(array, n), codegen
