"""A babbling log's CSV format: its columns and the units it may use (no numpy).

:mod:`babbling.logs` reads logs in this format; the command line's help
(``nao-pointing import-log --help``) prints it without importing numpy.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

#: Length and angle units a log may use, with their factor to SI.
LENGTH_UNITS = {"m": 1.0, "mm": 1e-3}
ANGLE_UNITS = {"rad": 1.0, "deg": math.pi / 180.0}


def csv_columns(arm_joints: Sequence[str]) -> dict[str, str]:
    """The CSV column of each quantity, by default: the Parquet file's measured columns.

    Keys ``t``, ``marker_x``, ``marker_y``, ``marker_z``, one per arm joint
    (its name) and ``detected``; an exported dataset reads back as it is.
    """
    return {
        "t": "t_s",
        "marker_x": "marker_est_x_m",
        "marker_y": "marker_est_y_m",
        "marker_z": "marker_est_z_m",
        **{j: f"meas_{j}_rad" for j in arm_joints},
        "detected": "detected",
    }


__all__ = ["ANGLE_UNITS", "LENGTH_UNITS", "csv_columns"]
