"""Training the paper's model: a pair of maps with Hebbian links, seeded reproducibly.

Map sizes are :class:`som.MapSize` values, parsed once from any spelling
(``"15x15"``, ``"15"``, ``15``, ``(15, 15)``) by :func:`map_size` or, for
comma lists, :func:`map_sizes`; every label is :attr:`som.MapSize.label`.
The training settings default to :data:`som.PAPER_TRAINING`.
"""

from __future__ import annotations

import numpy as np

from eval.errors import EvalInputError
from som import PAPER_TRAINING, HebbianAssociation, MapSize, SelfOrganizingMap, TrainingConfig
from som.errors import SomParameterError


def map_size(value: object, name: str = "map") -> MapSize:
    """One map size from any spelling :meth:`som.MapSize.parse` takes.

    Raises
    ------
    EvalInputError
        If ``value`` is not a map size; the message names ``name`` and the
        accepted forms.
    """
    try:
        return MapSize.parse(value)
    except SomParameterError as exc:
        raise EvalInputError(f"{name}: {exc}") from None


def comma_list(value: object, name: str) -> list:
    """The items of a comma list (``"a, b"``), a list or tuple, or one value.

    Raises
    ------
    EvalInputError
        If there is no item; the message names ``name``.
    """
    if isinstance(value, str):
        items: list = [s.strip() for s in value.split(",") if s.strip()]
    elif isinstance(value, (list, tuple)):
        items = list(value)
    else:
        items = [value]
    if not items:
        raise EvalInputError(f"{name}: give at least one value")
    return items


def map_sizes(value: object, name: str = "map") -> tuple[MapSize, ...]:
    """Map sizes from a comma list (``"5x5,15x15"``), a sequence of sizes or one size.

    A sequence is a list of sizes: ``(5, 15)`` is 5x5 and 15x15 (write
    ``"5x15"`` or ``MapSize(5, 15)`` for one rectangular size). Duplicates
    are dropped (first occurrence kept); the order is kept.

    Raises
    ------
    EvalInputError
        If the list is empty or an item is not a map size.
    """
    return tuple(dict.fromkeys(map_size(item, name) for item in comma_list(value, name)))


def size_labels(sizes) -> str:
    """``"5x5,15x15"``: sizes as the command line writes them."""
    return ",".join(map_size(s).label for s in sizes)


def child_seeds(seed: int, n: int) -> list[int]:
    """``n`` independent integer seeds derived from ``seed`` (numpy's SeedSequence)."""
    return [int(s.generate_state(1)[0]) for s in np.random.SeedSequence(seed).spawn(n)]


def train_pair(
    X: np.ndarray,
    Y: np.ndarray,
    size: object,
    *,
    seed: int = 0,
    training: TrainingConfig = PAPER_TRAINING,
    map_options: dict | None = None,
    association_options: dict | None = None,
) -> HebbianAssociation:
    """Train the paper's model: two maps of ``size`` on (X, Y), linked by Hebbian weights.

    Parameters
    ----------
    X : ndarray, shape (n, 3), m
        Marker positions (the input map's data).
    Y : ndarray, shape (n, n_joints), rad
        Arm postures (the output map's data).
    size : MapSize, str, int or (int, int)
        Both maps' size, any spelling of :func:`map_size`.
    seed : int
        Seeds the two maps' initializations and the sample draws; same seed,
        same data: identical models.
    training : som.TrainingConfig
        Iterations, learning rates, spreads and the Hebbian rate (default
        :data:`som.PAPER_TRAINING`, the paper's).
    map_options, association_options : dict, optional
        Further keyword arguments of :class:`som.SelfOrganizingMap` and
        :class:`som.HebbianAssociation` (e.g. ``readout="weighted"``).

    Returns
    -------
    som.HebbianAssociation
        Fitted.
    """
    shape = map_size(size)
    s_in, s_out, s_assoc = child_seeds(seed, 3)
    opts = {**training.map_kwargs(), **dict(map_options or {})}
    input_map = SelfOrganizingMap(shape.rows, shape.cols, random_state=s_in, **opts)
    output_map = SelfOrganizingMap(shape.rows, shape.cols, random_state=s_out, **opts)
    model = HebbianAssociation(
        input_map, output_map, random_state=s_assoc,
        **{**training.association_kwargs(), **dict(association_options or {})},
    )
    return model.fit(X, Y)


def model_size(model: HebbianAssociation) -> MapSize:
    """The size of a trained pair's input map."""
    return MapSize(model.input_map.rows, model.input_map.cols)


__all__ = ["child_seeds", "comma_list", "map_size", "map_sizes", "model_size", "size_labels",
           "train_pair"]
