"""The paper's protocol and results, written down once, and the one session length beside them.

Everything here but :data:`SHORT_TEST_MINUTES` comes from the paper: the
lengths of its two babbling sessions, its map sizes and training fractions,
its Table 1 and its pointing experiment. The training settings (iterations,
learning rates, spreads, the Hebbian rate) are :data:`som.PAPER_TRAINING`;
the camera's noise and detection figures are :mod:`babbling`'s configs.
Sizes not listed here are "not in the paper".
"""

from __future__ import annotations

from babbling.strategies import RandomTargets
from som import MapSize

#: Babbling for training and for the test, minutes (the paper: about 40 and 30).
TRAIN_MINUTES = 40.0
TEST_MINUTES = 30.0
#: Not the paper's: the test session of the comparisons beyond it (sweeps, the study, other
#: bodies), minutes; 10 min gives about 17,000 targets, and the paper's 30 triples the
#: evaluation cost for little gain in precision.
SHORT_TEST_MINUTES = 10.0
#: The paper's babbling: random targets in joint space (:class:`babbling.strategies.RandomTargets`).
STRATEGY = RandomTargets.name

#: Table 1 (mm, mean and SD), by map size and share of the training session.
TABLE1: dict[tuple[MapSize, float], tuple[float, float]] = {
    (MapSize(5, 5), 0.01): (46.00, 37.75),
    (MapSize(5, 5), 0.1): (29.82, 18.15),
    (MapSize(5, 5), 1.0): (29.11, 14.99),
    (MapSize(15, 15), 0.01): (39.45, 38.23),
    (MapSize(15, 15), 0.1): (17.82, 15.78),
    (MapSize(15, 15), 1.0): (14.18, 8.30),
}
#: The map sizes of Table 1, smallest first.
MAP_SIZES: tuple[MapSize, ...] = tuple(sorted({size for size, _ in TABLE1}))
#: The shares of the training session of Table 1, in increasing order.
FRACTIONS: tuple[float, ...] = tuple(sorted({fraction for _, fraction in TABLE1}))

#: The pointing experiment: precision error (mm, mean and SD) by map size.
POINTING: dict[MapSize, tuple[float, float]] = {
    MapSize(5, 5): (99.93, 32.10),
    MapSize(15, 15): (80.32, 33.41),
}
#: Its paired t-test between the two map sizes: t and degrees of freedom.
POINTING_TTEST = {"t": 76.47, "df": 1400}


__all__ = ["FRACTIONS", "MAP_SIZES", "POINTING", "POINTING_TTEST", "SHORT_TEST_MINUTES",
           "STRATEGY", "TABLE1", "TEST_MINUTES", "TRAIN_MINUTES"]
