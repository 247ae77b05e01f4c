"""An exact k-nearest search over 3-D points that arrive one at a time: a voxel hash.

Points are bucketed by the cube of side ``cell_m`` they fall in; a hash
table (open addressing, linear probing, doubled when half full) maps a
cube to the last point added in it, and each point links to the previous
one of its cube. A query visits the cubes around the goal's in rings of
growing Chebyshev radius ``r``: every point outside rings ``0 .. r`` lies
farther than ``r * cell_m`` from the goal, so the search stops once its
``k``-th best distance is below that. When the rings would visit more cubes
than there are points (a goal far from the data, or few points) it scans
all points instead (:func:`scan_k_nearest`), so a query never costs more
than O(n). Results equal the scan's exactly: nearest first, ties to the
point added first (pairs ``(distance, index)`` compared in that order).
"""

from __future__ import annotations

import numpy as np

from babbling._jit import jit

#: Side of a voxel, m: this module's choice, about the spacing of 20,000
#: outcomes in an arm's reach (a few points per occupied voxel).
DEFAULT_CELL_M = 0.02
_OFFSET = 1 << 20  # voxel coordinates in [-2^20, 2^20): +-20 km at 2 cm
_EMPTY = -1
_GOLDEN = 0x9E3779B97F4A7C15 - (1 << 64)  # 2^64 / golden ratio, as a signed int64


@jit
def _better(d, i, best_d, best_i):
    return d < best_d or (d == best_d and i < best_i)


@jit
def _offer(d, i, idx, dist2):
    """Insert point ``i`` at squared distance ``d`` into the sorted ``idx``, ``dist2``."""
    k = idx.shape[0]
    if not _better(d, i, dist2[k - 1], idx[k - 1]):
        return
    j = k - 1
    while j > 0 and _better(d, i, dist2[j - 1], idx[j - 1]):
        dist2[j] = dist2[j - 1]
        idx[j] = idx[j - 1]
        j -= 1
    dist2[j] = d
    idx[j] = i


@jit
def _reset(idx, dist2, n_big):
    for j in range(idx.shape[0]):
        dist2[j] = np.inf
        idx[j] = n_big


@jit
def scan_k_nearest(X, n, x, idx, dist2):
    """The ``len(idx)`` rows of ``X[:n]`` (n, 3) nearest ``x`` into ``idx``, ``dist2`` (sorted)."""
    _reset(idx, dist2, n)
    last = idx.shape[0] - 1
    x0, x1, x2 = x[0], x[1], x[2]
    for i in range(n):
        a = X[i, 0] - x0
        b = X[i, 1] - x1
        c = X[i, 2] - x2
        d = a * a + b * b + c * c
        if d <= dist2[last]:  # the common case, a farther point, skips the call
            _offer(d, i, idx, dist2)


@jit
def scan_k_nearest_rows(X, n, x, idx, dist2):
    """:func:`scan_k_nearest` for rows of any width: ``X[:n]`` (n, d), ``x`` (d,).

    For the postures (``d = n_arm``), which have no voxel hash: a scan, O(n d).
    """
    _reset(idx, dist2, n)
    last = idx.shape[0] - 1
    d = x.shape[0]
    for i in range(n):
        s = 0.0
        for c in range(d):
            t = X[i, c] - x[c]
            s += t * t
        if s <= dist2[last]:
            _offer(s, i, idx, dist2)


@jit
def _key(cx, cy, cz):
    return ((cx + _OFFSET) << 42) | ((cy + _OFFSET) << 21) | (cz + _OFFSET)


@jit
def _slot(keys, key):
    """Slot of ``key`` in the table, or of the empty slot where it would go."""
    mask = keys.shape[0] - 1
    h = ((key * _GOLDEN) >> 29) & mask  # Fibonacci hashing (wraps in int64), middle bits
    while keys[h] != _EMPTY and keys[h] != key:
        h = (h + 1) & mask
    return h


@jit
def _cell(v, cell_m):
    c = np.floor(v / cell_m)  # clamped before the conversion, which cannot overflow then
    return int(min(max(c, -_OFFSET), _OFFSET - 1))


@jit
def insert(keys, heads, links, X, i, cell_m):
    """Add point ``i`` (row of ``X``) to the table; returns the number of keys added (0 or 1)."""
    key = _key(_cell(X[i, 0], cell_m), _cell(X[i, 1], cell_m), _cell(X[i, 2], cell_m))
    h = _slot(keys, key)
    added = 0
    if keys[h] == _EMPTY:
        keys[h] = key
        heads[h] = _EMPTY
        added = 1
    links[i] = heads[h]
    heads[h] = i
    return added


@jit
def rehash(keys, heads, new_keys, new_heads):
    """Move every key of the old table into the (empty, larger) new one."""
    new_keys[:] = _EMPTY
    for h in range(keys.shape[0]):
        if keys[h] != _EMPTY:
            s = _slot(new_keys, keys[h])
            new_keys[s] = keys[h]
            new_heads[s] = heads[h]


@jit
def _visit(keys, heads, links, X, cx, cy, cz, x, idx, dist2):
    h = _slot(keys, _key(cx, cy, cz))
    if keys[h] == _EMPTY:
        return
    i = heads[h]
    last = idx.shape[0] - 1
    while i != _EMPTY:
        a = X[i, 0] - x[0]
        b = X[i, 1] - x[1]
        c = X[i, 2] - x[2]
        d = a * a + b * b + c * c
        if d <= dist2[last]:
            _offer(d, i, idx, dist2)
        i = links[i]


@jit
def k_nearest(keys, heads, links, X, n, x, cell_m, idx, dist2):
    """The ``len(idx)`` (<= n) points nearest ``x``, as :func:`scan_k_nearest` gives them."""
    gx, gy, gz = _cell(x[0], cell_m), _cell(x[1], cell_m), _cell(x[2], cell_m)
    _reset(idx, dist2, n)
    r = 0
    while True:
        side = 2 * r + 1
        if side * side * side > n:
            scan_k_nearest(X, n, x, idx, dist2)
            return
        for dx in range(-r, r + 1):
            for dy in range(-r, r + 1):
                on_shell = abs(dx) == r or abs(dy) == r
                step = 1 if on_shell else 2 * r
                dz = -r
                while dz <= r:
                    _visit(keys, heads, links, X, gx + dx, gy + dy, gz + dz, x, idx, dist2)
                    dz += step if step > 0 else 1
        bound = r * cell_m
        if dist2[idx.shape[0] - 1] < bound * bound:
            return
        r += 1


class VoxelIndex:
    """The voxel hash over the rows of a growing ``(capacity, 3)`` array (m).

    Parameters
    ----------
    cell_m : float > 0, default :data:`DEFAULT_CELL_M`
        Voxel side, m (speed only: results do not depend on it).
    """

    def __init__(self, cell_m: float = DEFAULT_CELL_M) -> None:
        self.cell_m = float(cell_m)
        self._keys = np.full(1024, _EMPTY, dtype=np.int64)
        self._heads = np.empty(1024, dtype=np.int64)
        self._links = np.empty(1024, dtype=np.int64)
        self._n_keys = 0

    def add(self, X: np.ndarray, i: int) -> None:
        """Index row ``i`` of ``X`` (the rows before it are indexed already)."""
        if i >= self._links.shape[0]:
            self._links = np.concatenate([self._links, np.empty_like(self._links)])
        if 2 * (self._n_keys + 1) > self._keys.shape[0]:
            size = 2 * self._keys.shape[0]
            keys, heads = np.empty(size, dtype=np.int64), np.empty(size, dtype=np.int64)
            rehash(self._keys, self._heads, keys, heads)
            self._keys, self._heads = keys, heads
        self._n_keys += insert(self._keys, self._heads, self._links, X, i, self.cell_m)

    def k_nearest(self, X: np.ndarray, n: int, x: np.ndarray, idx: np.ndarray,
                  dist2: np.ndarray) -> None:
        """:func:`k_nearest` over the first ``n`` rows of ``X``, into ``idx``, ``dist2``."""
        k_nearest(self._keys, self._heads, self._links, X, n, x, self.cell_m, idx, dist2)


__all__ = ["DEFAULT_CELL_M", "VoxelIndex", "k_nearest", "scan_k_nearest",
           "scan_k_nearest_rows"]
