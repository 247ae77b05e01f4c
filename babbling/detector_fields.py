"""What a real fiducial detector reports per frame beyond the estimate: corners and fit.

The rendered observer (:mod:`babbling.render`) reads each frame's image with
OpenCV's ArUco detector; besides the marker's estimated position (the
dataset's ``marker_est``) it gives the four corner pixels it found and how
well the pose from them reprojects. A dataset made with it carries them as
extra columns (:data:`COLUMNS`, NaN where the detector found nothing); the
statistical observer's datasets have none (``BabblingDataset.detector`` None).
ArUco gives no decision margin (AprilTag detectors do): there is no column for one.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from babbling.errors import DataError

#: The Parquet columns, in order: corner k's pixel u, v (k = 0..3, ArUco's
#: order: top-left, top-right, bottom-right, bottom-left of the printed
#: marker), then the pose's RMS reprojection error.
CORNER_COLUMNS = tuple(f"det_corner{k}_{axis}_px" for k in range(4) for axis in "uv")
REPROJECTION_COLUMN = "det_reprojection_px"
COLUMNS = CORNER_COLUMNS + (REPROJECTION_COLUMN,)


@dataclass(frozen=True, eq=False)
class DetectorFields:
    """The detector's per-frame report (read-only arrays).

    Attributes
    ----------
    corners_px : ndarray, shape (n, 4, 2)
        The marker's corners as found, full-frame pixels; NaN where not found.
    reprojection_px : ndarray, shape (n,)
        RMS distance between those corners and the found pose's reprojection
        of the marker's corners (px); NaN where not found.
    """

    corners_px: np.ndarray
    reprojection_px: np.ndarray

    def __post_init__(self) -> None:
        corners = np.array(self.corners_px, dtype=np.float64)
        reproj = np.array(self.reprojection_px, dtype=np.float64)
        if corners.ndim != 3 or corners.shape[1:] != (4, 2):
            raise DataError(f"corners_px must have shape (n, 4, 2), got {corners.shape}")
        if reproj.shape != corners.shape[:1]:
            raise DataError(f"reprojection_px must have shape ({corners.shape[0]},), got "
                            f"{reproj.shape}")
        for name, a in (("corners_px", corners), ("reprojection_px", reproj)):
            a.setflags(write=False)
            object.__setattr__(self, name, a)

    def __len__(self) -> int:
        return int(self.reprojection_px.shape[0])

    @classmethod
    def empty(cls, n: int) -> DetectorFields:
        """``n`` frames where nothing was found (all NaN)."""
        return cls(np.full((n, 4, 2), np.nan), np.full(n, np.nan))

    def take(self, index: object) -> DetectorFields:
        """The frames ``index`` selects (a slice, indices or a boolean mask)."""
        return DetectorFields(self.corners_px[index], self.reprojection_px[index])

    def columns(self) -> dict[str, np.ndarray]:
        """The flat columns (:data:`COLUMNS`)."""
        flat = self.corners_px.reshape(len(self), 8)
        out = {name: np.ascontiguousarray(flat[:, k]) for k, name in enumerate(CORNER_COLUMNS)}
        out[REPROJECTION_COLUMN] = np.ascontiguousarray(self.reprojection_px)
        return out

    @classmethod
    def from_columns(cls, columns: dict[str, np.ndarray]) -> DetectorFields | None:
        """The fields from flat columns; None when the columns hold none of them.

        Raises
        ------
        DataError
            If only some of :data:`COLUMNS` are present.
        """
        present = [c for c in COLUMNS if c in columns]
        if not present:
            return None
        if len(present) != len(COLUMNS):
            missing = sorted(set(COLUMNS) - set(present))
            raise DataError(f"detector columns incomplete: missing {missing}")
        corners = np.stack([columns[c] for c in CORNER_COLUMNS], axis=1).reshape(-1, 4, 2)
        return cls(corners, columns[REPROJECTION_COLUMN])


__all__ = ["COLUMNS", "CORNER_COLUMNS", "REPROJECTION_COLUMN", "DetectorFields"]
