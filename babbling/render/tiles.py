"""Fixed random tiles keyed on absolute pixel coordinates: the background and the sensor noise.

A frame's background and sensor noise are windows into two fixed tiles
(made once per seed from their own generator, then cached), at an offset the
frame's generator draws. A pixel's value depends only on its absolute
coordinates in the full frame and the frame's offsets, so a region-of-interest
render holds exactly the pixels of the full-frame render there (the test of
:mod:`babbling.render` relies on it), and a frame costs only the pixels it draws.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

#: Side of both tiles, px: larger than the largest Nao image (1280 x 960).
TILE_PX = 1024
#: Each tile is stored with this many of its own rows and columns repeated after
#: it, so that a window up to this size is a view whatever its offset (px).
PAD_PX = 1024


@lru_cache(maxsize=4)
def noise_tile(seed: int) -> np.ndarray:
    """Standard normal noise, float32 (TILE_PX, TILE_PX), padded (:data:`PAD_PX`), by ``seed``."""
    t = np.random.default_rng(seed).standard_normal((TILE_PX, TILE_PX), dtype=np.float32)
    return _padded(t)


@lru_cache(maxsize=4)
def background_tile(seed: int, blur_px: float) -> np.ndarray:
    """Smoothed noise, float32 (TILE_PX, TILE_PX) (padded), zero mean and unit standard deviation.

    White noise blurred by two Gaussians (``blur_px`` and four times it) and
    summed, so that the texture has structure at two scales (blobs like an
    out-of-focus room). The blur is a circular convolution (in the Fourier
    domain), so the tile is periodic: windows that wrap show no seam.
    """
    rng = np.random.default_rng(seed + 1)
    white = rng.standard_normal((TILE_PX, TILE_PX))
    spectrum = np.fft.rfft2(white)
    fy = np.fft.fftfreq(TILE_PX)[:, None]
    fx = np.fft.rfftfreq(TILE_PX)[None, :]
    f2 = fx * fx + fy * fy
    out = np.zeros((TILE_PX, TILE_PX))
    for sigma in (blur_px, 4.0 * blur_px):
        b = np.fft.irfft2(spectrum * np.exp(-2.0 * np.pi ** 2 * sigma ** 2 * f2),
                          s=(TILE_PX, TILE_PX))
        out += b / max(float(b.std()), 1e-12)
    out -= out.mean()
    out /= max(float(out.std()), 1e-12)
    return _padded(out.astype(np.float32))


def _padded(tile: np.ndarray) -> np.ndarray:
    """``tile`` (T, T) followed by its first :data:`PAD_PX` rows and columns, read-only."""
    out = np.pad(tile, ((0, PAD_PX), (0, PAD_PX)), mode="wrap")
    out.setflags(write=False)
    return out


def window(tile: np.ndarray, x0: int, y0: int, w: int, h: int, ox: int, oy: int) -> np.ndarray:
    """The tile's pixels of the full-frame box ``[x0, x0 + w) x [y0, y0 + h)``, offset ``(ox, oy)``.

    Returns
    -------
    ndarray, shape (h, w)
        ``tile[(y + oy) % T, (x + ox) % T]`` for the box's absolute pixels ``(x, y)``
        (``T`` = :data:`TILE_PX`; ``tile`` as :func:`noise_tile` gives it, padded).
    """
    n = TILE_PX
    xs, ys = (x0 + ox) % n, (y0 + oy) % n
    if w <= PAD_PX and h <= PAD_PX:  # within the repeated border: a view
        return tile[ys:ys + h, xs:xs + w]
    rows = (np.arange(y0, y0 + h) + oy) % n
    cols = (np.arange(x0, x0 + w) + ox) % n
    return tile[np.ix_(rows, cols)]


__all__ = ["PAD_PX", "TILE_PX", "background_tile", "noise_tile", "window"]
