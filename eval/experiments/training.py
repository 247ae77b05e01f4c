"""Training the paper's model: a pair of maps with Hebbian links, seeded reproducibly."""

from __future__ import annotations

import numpy as np

from eval.errors import EvalInputError
from som import HebbianAssociation, SelfOrganizingMap


def parse_map_size(text: str) -> tuple[int, int]:
    """``"15x15"`` -> ``(15, 15)``.

    Raises
    ------
    EvalInputError
        If the text is not ``ROWSxCOLS`` with positive integers.
    """
    try:
        rows, cols = (int(v) for v in str(text).lower().split("x"))
    except ValueError:
        raise EvalInputError(f"map size {text!r} is not ROWSxCOLS, e.g. 15x15") from None
    if rows < 1 or cols < 1:
        raise EvalInputError(f"map size {text!r} needs rows and cols >= 1")
    return rows, cols


def map_label(rows: int, cols: int) -> str:
    """``(15, 15)`` -> ``"15x15"``."""
    return f"{rows}x{cols}"


def child_seeds(seed: int, n: int) -> list[int]:
    """``n`` independent integer seeds derived from ``seed`` (numpy's SeedSequence)."""
    return [int(s.generate_state(1)[0]) for s in np.random.SeedSequence(seed).spawn(n)]


def train_pair(
    X: np.ndarray,
    Y: np.ndarray,
    rows: int,
    cols: int,
    *,
    seed: int = 0,
    n_iterations: int = 20000,
    map_options: dict | None = None,
    association_options: dict | None = None,
) -> HebbianAssociation:
    """Train the paper's model: two ``rows x cols`` maps on (X, Y), linked by Hebbian weights.

    Parameters
    ----------
    X : ndarray, shape (n, 3), m
        Marker positions (the input map's data).
    Y : ndarray, shape (n, 4), rad
        Arm postures (the output map's data).
    rows, cols : int
    seed : int
        Seeds the two maps' initializations and the sample draws; same seed,
        same data: identical models.
    n_iterations : int
        Online iterations (the paper: 20,000).
    map_options, association_options : dict, optional
        Further keyword arguments of :class:`som.SelfOrganizingMap` and
        :class:`som.HebbianAssociation` (e.g. ``readout="weighted"``).

    Returns
    -------
    som.HebbianAssociation
        Fitted.
    """
    s_in, s_out, s_assoc = child_seeds(seed, 3)
    opts = dict(map_options or {})
    input_map = SelfOrganizingMap(rows, cols, n_iterations=n_iterations, random_state=s_in, **opts)
    output_map = SelfOrganizingMap(
        rows, cols, n_iterations=n_iterations, random_state=s_out, **opts
    )
    model = HebbianAssociation(
        input_map, output_map, random_state=s_assoc, **dict(association_options or {})
    )
    return model.fit(X, Y)
