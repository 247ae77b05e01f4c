"""A sample of a rendered session's frames saved as pictures, to look at by eye."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

import numpy as np

from babbling.errors import ConfigError
from babbling.observation import FrameStatus
from babbling.render._cv import cv2
from babbling.render.image import RenderedImage


class FrameSample:
    """Keeps the rendered images of ``count`` frames spread evenly over a session.

    Parameters
    ----------
    n_frames : int
        The session's frames.
    count : int
        How many to keep (at most ``n_frames``), >= 1.

    Attributes
    ----------
    frames : tuple of int
        The frame indices kept, increasing.
    images : dict of int to RenderedImage
        Filled by :meth:`keep` (pass it as ``babble(..., keep_frame=sample.keep)``).
    """

    def __init__(self, n_frames: int, count: int) -> None:
        if isinstance(count, bool) or not isinstance(count, int) or count < 1:
            raise ConfigError(f"the number of frames to save must be an integer >= 1, got "
                              f"{count!r}")
        picks = np.unique(np.linspace(0, max(n_frames - 1, 0), min(count, n_frames)).round())
        self.frames = tuple(int(k) for k in picks)
        self._wanted = set(self.frames)
        self.images: dict[int, RenderedImage] = {}

    @property
    def keep(self) -> Callable[[int, RenderedImage], None]:
        """The callback ``keep(k, rendered)``."""
        def keep(k: int, rendered: RenderedImage) -> None:
            if k in self._wanted:
                self.images[k] = rendered
        return keep

    def write(self, folder: str | Path, status: np.ndarray) -> list[Path]:
        """Write each kept image as ``frame_KKKKKK.png`` and an index ``frames.json``.

        Parameters
        ----------
        folder : str or Path
            An existing folder.
        status : ndarray of int8, shape (n_frames,)
            The session's frame status (:class:`~babbling.observation.FrameStatus`).

        Returns
        -------
        list of Path
            The files written.
        """
        folder = Path(folder)
        written, index = [], []
        for k in sorted(self.images):
            rendered = self.images[k]
            name = f"frame_{k:06d}.png"
            if rendered.image.size:
                cv2().imwrite(str(folder / name), rendered.image)
                written.append(folder / name)
            index.append({"frame": k, "file": name if rendered.image.size else None,
                          "offset_px": [int(v) for v in rendered.offset_px],
                          "status": FrameStatus(int(status[k])).name,
                          "true_corners_px": np.asarray(rendered.corners_px).round(3).tolist()})
        path = folder / "frames.json"
        path.write_text(json.dumps({"frames": index}, indent=1), encoding="utf-8")
        return [*written, path]


__all__ = ["FrameSample"]
