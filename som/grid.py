"""The map's grid: where each unit sits, and which units are neighbours.

Unit ``j`` sits at row ``j // cols`` and column ``j % cols`` (row-major). Its
position in the plane, used by the neighbourhood function, is
``(y, x) = (row * y_step, col + x_shift)``:

- ``"rectangular"``: ``y_step = 1``, ``x_shift = 0``; the grid neighbours of a
  unit are its 8 surrounding units (grid distance <= sqrt(2)).
- ``"hexagonal"``: odd rows shift right by half a unit and rows sit
  ``sqrt(3)/2`` apart, so each unit has 6 neighbours at distance 1.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from som._validation import check_int, check_option

TOPOLOGIES = ("hexagonal", "rectangular")


@dataclass(frozen=True)
class Grid:
    """A 2-D grid of ``rows * cols`` units.

    Parameters
    ----------
    rows, cols : int
        Grid size, each >= 1.
    topology : {"rectangular", "hexagonal"}
        Layout of the units (see the module docstring).
    """

    rows: int
    cols: int
    topology: str = "rectangular"

    def __post_init__(self) -> None:
        check_int(self.rows, "rows")
        check_int(self.cols, "cols")
        check_option(self.topology, "topology", TOPOLOGIES)

    @property
    def n_units(self) -> int:
        """Number of units, ``rows * cols``."""
        return self.rows * self.cols

    @property
    def hexagonal(self) -> bool:
        """Whether odd rows are shifted by half a unit."""
        return self.topology == "hexagonal"

    @property
    def y_step(self) -> float:
        """Distance between two rows in the plane."""
        return float(np.sqrt(3.0) / 2.0) if self.hexagonal else 1.0

    @property
    def neighbour_radius(self) -> float:
        """Largest plane distance at which two units count as grid neighbours."""
        return 1.0 if self.hexagonal else float(np.sqrt(2.0))

    def coordinates(self) -> np.ndarray:
        """Positions of the units in the plane.

        Returns
        -------
        ndarray, shape (n_units, 2)
            ``(y, x)`` of each unit, in unit spacings.
        """
        row, col = np.divmod(np.arange(self.n_units), self.cols)
        x = col + (0.5 * (row % 2) if self.hexagonal else 0.0)
        return np.column_stack([row * self.y_step, x]).astype(np.float64)

    def sq_distances(self) -> np.ndarray:
        """Squared plane distances between every pair of units, shape (n_units, n_units)."""
        p = self.coordinates()
        diff = p[:, None, :] - p[None, :, :]
        return np.einsum("ijk,ijk->ij", diff, diff)

    def are_neighbours(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Whether units ``a`` and ``b`` (index arrays of one shape) are grid neighbours.

        A unit is not its own neighbour. Returns a boolean array of the same shape.
        """
        p = self.coordinates()
        d = np.linalg.norm(p[a] - p[b], axis=-1)
        return (d > 0.0) & (d <= self.neighbour_radius + 1e-9)
