"""The pinhole camera model of the bodies' head cameras (the Nao's by default).

Pixel coordinates ``(u, v)`` are continuous: the image spans ``[0, width)``
by ``[0, height)``, ``u`` to the right and ``v`` down, so the centre of pixel
``(i, j)`` is at ``(i + 0.5, j + 0.5)`` and the optical axis meets the image at
``(cx, cy)``. Camera coordinates follow the optical-frame convention: ``z``
forward (depth), ``x`` right, ``y`` down.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from nao_kin._checks import as_array
from nao_kin.errors import InputError

#: Field of view of the Nao V4/V5 cameras (MT9M114), degrees.
NAO_HFOV_DEG = 60.97
NAO_VFOV_DEG = 47.64
#: The resolutions the Nao's cameras deliver.
NAO_RESOLUTIONS = ((160, 120), (320, 240), (640, 480), (1280, 960))


@dataclass(frozen=True)
class PinholeCamera:
    """An ideal pinhole camera (no distortion).

    Attributes
    ----------
    width, height : int
        Image size, px.
    fx, fy : float
        Focal lengths, px.
    cx, cy : float
        Principal point, px.
    """

    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float

    def __post_init__(self) -> None:
        for name in ("width", "height", "fx", "fy"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise InputError(f"PinholeCamera.{name} must be a positive number, got {value!r}")
        for name in ("cx", "cy"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value)):
                raise InputError(f"PinholeCamera.{name} must be a finite number, got {value!r}")

    @classmethod
    def nao_bottom(cls, width: int = 640, height: int = 480) -> PinholeCamera:
        """The Nao V5 bottom camera, focal lengths from the published field of view.

        At 640x480 this gives fx = 543.5 px and fy = 543.6 px, the principal
        point at the image centre.
        """
        if (width, height) not in NAO_RESOLUTIONS:
            raise InputError(
                f"the Nao camera delivers {NAO_RESOLUTIONS}, not {width}x{height}"
            )
        return cls.from_fov(width, height, NAO_HFOV_DEG, NAO_VFOV_DEG)

    @classmethod
    def from_fov(cls, width: int, height: int, hfov_deg: float,
                 vfov_deg: float) -> PinholeCamera:
        """A camera of ``width x height`` px with the given full fields of view (degrees).

        Focal lengths ``fx = (width / 2) / tan(hfov / 2)`` (likewise ``fy``),
        the principal point at the image centre.

        Raises
        ------
        InputError
            If a field of view is not in (0, 180) degrees.
        """
        for name, fov in (("hfov_deg", hfov_deg), ("vfov_deg", vfov_deg)):
            if not (isinstance(fov, (int, float)) and 0 < fov < 180):
                raise InputError(f"{name} must be in (0, 180) degrees, got {fov!r}")
        fx = 0.5 * width / math.tan(math.radians(hfov_deg) / 2)
        fy = 0.5 * height / math.tan(math.radians(vfov_deg) / 2)
        return cls(width, height, fx, fy, width / 2.0, height / 2.0)

    def resized(self, width: int, height: int) -> PinholeCamera:
        """The same camera delivering ``width x height`` images (intrinsics scaled).

        Raises
        ------
        InputError
            If the new size has another aspect ratio.
        """
        if width * self.height != height * self.width:
            raise InputError(f"{width}x{height} changes the aspect ratio of "
                             f"{self.width}x{self.height}; keep it")
        k = width / self.width
        return PinholeCamera(int(width), int(height), self.fx * k, self.fy * k,
                             self.cx * k, self.cy * k)

    def to_dict(self) -> dict:
        """Plain-dict form (for metadata)."""
        return asdict(self)

    @classmethod
    def from_dict(cls, d: dict) -> PinholeCamera:
        """Inverse of :meth:`to_dict`."""
        return cls(**d)

    def project(self, p_cam: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Project points given in the optical frame.

        Parameters
        ----------
        p_cam : array-like, shape (..., 3), m

        Returns
        -------
        uv : ndarray, shape (..., 2), px
            NaN where the point is not in front of the camera (depth <= 0).
        depth : ndarray, shape (...), m
            The ``z`` coordinate.
        """
        p = as_array(p_cam, (3,), "p_cam")
        z = p[..., 2]
        with np.errstate(divide="ignore", invalid="ignore"):
            inv = np.where(z > 0, 1.0 / z, np.nan)
        uv = np.empty(p.shape[:-1] + (2,))
        uv[..., 0] = self.fx * p[..., 0] * inv + self.cx
        uv[..., 1] = self.fy * p[..., 1] * inv + self.cy
        return uv, z.copy()

    def in_image(self, uv: np.ndarray, margin_px: float = 0.0) -> np.ndarray:
        """Whether pixel coordinates lie in the image, at least ``margin_px`` from its border.

        Parameters
        ----------
        uv : array-like, shape (..., 2), px; NaN counts as outside
        margin_px : float

        Returns
        -------
        ndarray of bool, shape (...)
        """
        a = np.asarray(uv, dtype=np.float64)
        if a.ndim < 1 or a.shape[-1] != 2:
            raise InputError(f"uv must have shape (..., 2), got shape {a.shape}")
        if not math.isfinite(margin_px) or margin_px < 0:
            raise InputError(f"margin_px must be a finite number >= 0, got {margin_px!r}")
        u, v = a[..., 0], a[..., 1]
        return (
            (u >= margin_px)
            & (u < self.width - margin_px)
            & (v >= margin_px)
            & (v < self.height - margin_px)
        )

    def backproject(self, uv: np.ndarray, depth: np.ndarray) -> np.ndarray:
        """Points in the optical frame from pixel coordinates and depth.

        Parameters
        ----------
        uv : array-like, shape (..., 2), px
        depth : array-like, shape (...), m (the ``z`` coordinate)

        Returns
        -------
        ndarray, shape (..., 3), m
        """
        uv = as_array(uv, (2,), "uv")
        z = np.asarray(depth, dtype=np.float64)
        if not np.isfinite(z).all():
            raise InputError("depth holds NaN or inf; pass finite depths")
        try:
            z = np.broadcast_to(z, uv.shape[:-1])
        except ValueError:
            raise InputError(
                f"depth of shape {z.shape} does not match uv of shape {uv.shape}"
            ) from None
        out = np.empty(uv.shape[:-1] + (3,))
        out[..., 0] = (uv[..., 0] - self.cx) / self.fx * z
        out[..., 1] = (uv[..., 1] - self.cy) / self.fy * z
        out[..., 2] = z
        return out
