"""The rendered observer's core: the marker drawn into camera pixels, then a real detector.

Needs OpenCV (the ``render`` extra: ``pip install "nao-pointing[render]"``);
importing this package does not import it, the first call that needs it
does, raising :class:`~babbling.errors.ConfigError` when it is missing. The
rest of ``babbling`` never imports this package.

- :class:`~babbling.render.marker.MarkerSpec`: the printed ArUco marker
  (dictionary, id, side 30 mm, quiet zone), ``texture(px_per_module)``,
  ``corners_marker_m()`` (4, 3) in ArUco / IPPE-square order; the marker-frame
  convention is in :mod:`babbling.render.marker`.
- :class:`~babbling.render.config.RenderConfig`: exposure, gamma, levels,
  background, noise, region-of-interest margin, blur sampling.
- :func:`~babbling.render.image.render_marker` ``(K, width, height,
  T_cam_marker, T_cam_marker_prev, spec, cfg, rng, occluders=None, roi=True)
  -> RenderedImage(image uint8 (h, w), offset_px (x0, y0), corners_px (4, 2),
  drawn)``: the region of interest (or the full frame) of one frame.
- :func:`~babbling.render.occluders.silhouettes` ``(body, q_arm, q_head,
  T_base_cam, K) -> list[Silhouette(depth_m, polygon_px (k, 2),
  behind_marker, name)]``: the body's links as convex outlines, farthest first,
  for ``render_marker(..., occluders=)``.
- :class:`~babbling.render.detector.DetectorConfig` and
  :func:`~babbling.render.detector.detect` ``(rendered, K, spec, cfg,
  full_size, dist=None) -> Detection(found, corners_px (4, 2), p_cam_m (3,),
  R_cam_marker (3, 3), reprojection_px, n_candidates, n_other)``: OpenCV's
  ArUco and ``cv2.solvePnP(SOLVEPNP_IPPE_SQUARE)``.

Pixel coordinates given and returned are :mod:`nao_kin.camera`'s continuous
ones (pixel ``(i, j)``'s centre at ``(i + 0.5, j + 0.5)``); only the image
array itself is indexed as OpenCV does.
"""

from __future__ import annotations

from babbling.render.config import RenderConfig
from babbling.render.detector import Detection, DetectorConfig, detect
from babbling.render.image import RenderedImage, render_marker
from babbling.render.marker import MarkerSpec
from babbling.render.occluders import Silhouette, silhouettes

__all__ = ["Detection", "DetectorConfig", "MarkerSpec", "RenderConfig", "RenderedImage",
           "Silhouette", "detect", "render_marker", "silhouettes"]
