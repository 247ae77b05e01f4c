"""Large batches of a compiled kernel split over threads, the result independent of the split.

A kernel that works on a range ``[start, stop)`` of samples, compiled with
``nogil=True``, runs on consecutive ranges in threads. Range boundaries are
multiples of ``align`` (the kernel's block size), so every block of samples
is the same block as in a one-thread run and goes through the same machine
code: the bytes of the result do not depend on the number of threads.
"""

from __future__ import annotations

from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor

import numba

#: Batches smaller than this many samples per thread run on the calling thread.
MIN_SAMPLES_PER_THREAD = 1 << 16


def default_threads(n: int) -> int:
    """Threads for a batch of ``n`` samples.

    One per :data:`MIN_SAMPLES_PER_THREAD` samples, at most numba's thread
    count (``NUMBA_NUM_THREADS``: the usable cores, or what joblib's workers
    are given, so parallel seeds do not oversubscribe the cores).
    """
    return max(1, min(int(numba.config.NUMBA_NUM_THREADS), n // MIN_SAMPLES_PER_THREAD))


def ranges(n: int, n_threads: int, align: int) -> list[tuple[int, int]]:
    """Ranges ``[start, stop)`` covering ``0..n``.

    At most ``n_threads`` of them, each start a multiple of ``align``; one
    ``(0, 0)`` for an empty batch.
    """
    n_blocks = -(-n // align)
    per = -(-n_blocks // max(1, n_threads)) * align
    return [(a, min(a + per, n)) for a in range(0, n, per)] if n else [(0, 0)]


def run_split(
    kernel: Callable[[int, int], object], n: int, n_threads: int, align: int
) -> list[object]:
    """``kernel(start, stop)`` over :func:`ranges`, threaded if more than one; results in order."""
    parts = ranges(n, n_threads, align)
    if len(parts) == 1:
        return [kernel(*parts[0])]
    with ThreadPoolExecutor(len(parts)) as pool:
        return list(pool.map(lambda r: kernel(*r), parts))
