"""Figures without pyplot: a matplotlib ``Figure`` on its own Agg canvas, drawn once, PNG.

:func:`new_figure` makes a figure with no global state (no pyplot, no
backend switch, nothing to close); :func:`save_figure` draws it once and
writes the canvas's pixels as a PNG, atomically, cropped to what is drawn
(the look of matplotlib's ``bbox_inches="tight"`` without its measuring
draw). A figure whose drawing overflows its canvas (ink on the canvas's
edge: a label longer than the figure) is written by matplotlib's tight
bounding box instead, drawn a second time, so that nothing is lost.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from eval.io import atomic_write

#: Resolution of every figure, dots per inch.
DPI = 110
#: Blank kept around the drawing when a figure is cropped, inches (matplotlib's
#: ``savefig.pad_inches``).
PAD_IN = 0.1
#: zlib level of the PNGs: 1 is several times faster than PIL's default 6 and the
#: files (flat-coloured plots) barely larger; the pixels are the same.
PNG_COMPRESS_LEVEL = 1


def new_figure(size_in: tuple[float, float], **kwargs):
    """A ``matplotlib.figure.Figure`` of ``size_in`` (width, height; inches) at :data:`DPI`.

    It has its own Agg canvas (no pyplot, no display, nothing registered
    globally); ``kwargs`` go to ``Figure`` (e.g. ``layout``). Write it with
    :func:`save_figure`.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=size_in, dpi=DPI, **kwargs)
    FigureCanvasAgg(fig)
    return fig


def ink_box(rgba: np.ndarray) -> tuple[int, int, int, int] | None:
    """Rows and columns holding anything but the background: ``(r0, r1, c0, c1)``, inclusive.

    Parameters
    ----------
    rgba : ndarray, shape (height, width, 4), uint8
        A drawn canvas; its top-left pixel's colour is the background.

    Returns
    -------
    tuple of int, or None
        None if the canvas is blank.
    """
    px = np.ascontiguousarray(rgba).view(np.uint32)[..., 0]
    ink = px != px[0, 0]
    rows = np.flatnonzero(ink.any(axis=1))
    if rows.size == 0:
        return None
    cols = np.flatnonzero(ink[rows[0]:rows[-1] + 1].any(axis=0))
    return int(rows[0]), int(rows[-1]), int(cols[0]), int(cols[-1])


def save_figure(fig, path: Path, tight: bool = True) -> Path:
    """Draw ``fig`` (from :func:`new_figure`) once and write it as a PNG, atomically.

    ``tight`` crops the PNG to the drawing plus :data:`PAD_IN`; otherwise
    the PNG is the figure's size at :data:`DPI`. A tight figure whose
    drawing reaches its canvas's edge (something overflows the figure) is
    written through matplotlib's ``bbox_inches="tight"`` instead, which
    draws it again but loses nothing.

    Returns
    -------
    Path
        ``path``.
    """
    canvas = fig.canvas
    canvas.draw()
    rgba = np.asarray(canvas.buffer_rgba())
    box = ink_box(rgba) if tight else None
    height, width = rgba.shape[:2]
    if box is not None and (box[0] == 0 or box[2] == 0 or box[1] == height - 1
                            or box[3] == width - 1):
        atomic_write(path, lambda f: fig.savefig(
            f, format="png", dpi=DPI, bbox_inches="tight", pad_inches=PAD_IN,
            pil_kwargs={"compress_level": PNG_COMPRESS_LEVEL}))
    else:
        if box is not None:
            pad = round(PAD_IN * DPI)
            rgba = rgba[max(box[0] - pad, 0):box[1] + pad + 1,
                        max(box[2] - pad, 0):box[3] + pad + 1]
        atomic_write(path, lambda f: write_png(f, rgba))
    return path


def write_png(file, rgba: np.ndarray) -> None:
    """Write pixels as a PNG into the open binary ``file`` (RGB if fully opaque).

    Parameters
    ----------
    file : binary file
    rgba : ndarray, shape (height, width, 4), uint8
    """
    import matplotlib
    from PIL import Image, PngImagePlugin

    opaque = bool((rgba[..., 3] == 255).all())
    pixels = np.ascontiguousarray(rgba[..., :3] if opaque else rgba)
    info = PngImagePlugin.PngInfo()
    info.add_text("Software", f"Matplotlib version{matplotlib.__version__}, "
                              "https://matplotlib.org/")
    Image.fromarray(pixels).save(
        file, format="png", dpi=(DPI, DPI), pnginfo=info, compress_level=PNG_COMPRESS_LEVEL)


__all__ = ["DPI", "PAD_IN", "PNG_COMPRESS_LEVEL", "ink_box", "new_figure", "save_figure",
           "write_png"]
