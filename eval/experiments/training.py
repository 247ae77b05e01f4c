"""Training the paper's model: a pair of maps with Hebbian links, seeded reproducibly.

Map sizes are :class:`som.MapSize` values, parsed once from any spelling
(``"15x15"``, ``"15"``, ``15``, ``(15, 15)``) by :func:`map_size` or, for
comma lists, :func:`map_sizes`; every label is :attr:`som.MapSize.label`.
The training settings default to :data:`som.PAPER_TRAINING`.

A trained pair is saved with the names of the body it was trained on
(:func:`save_model`, :func:`load_model`): the body's registry name and its
joint names (a :class:`babbling.BodyLayout`) go into the model file's JSON
metadata under :data:`BODY_KEY`, as plain names (``som`` stays free of the
robot and reads the file as any other model of its own).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from babbling import BodyLayout
from babbling.errors import DataError
from eval.errors import EvalInputError
from nao_kin.body import Body
from nao_kin.files import temporary_path
from som import PAPER_TRAINING, HebbianAssociation, MapSize, SelfOrganizingMap, TrainingConfig
from som.errors import SomParameterError
from som.io import ASSOCIATION_KIND, read_model, write_model

#: The key of a model file's metadata naming the body it was trained on
#: (:meth:`babbling.BodyLayout.to_dict`: name, arm joints, head joints).
BODY_KEY = "body"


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


def save_model(model: HebbianAssociation, path: str | Path, layout: BodyLayout) -> Path:
    """Write a trained pair with the names of the body it was trained on; returns the path.

    The file is ``som``'s model file (:meth:`som.HebbianAssociation.load`
    reads it) whose metadata also holds ``layout`` under :data:`BODY_KEY`.
    It is written once, atomically, by :func:`som.io.write_model` (the pair's
    arrays and metadata come from ``som``'s own save, to a hidden temporary
    file beside ``path`` that is removed).

    Parameters
    ----------
    model : som.HebbianAssociation
        Fitted on a dataset of the body (``Y`` in ``layout.arm_joints`` order).
    path : str or Path
    layout : babbling.BodyLayout
        The body's names (``dataset.layout`` or ``BodyLayout.of(body)``).

    Raises
    ------
    EvalInputError
        If ``layout`` is not a :class:`babbling.BodyLayout` or the model's
        output dimension is not its number of arm joints.
    SomError
        If the model is not fitted or the file cannot be written.
    """
    if not isinstance(layout, BodyLayout):
        raise EvalInputError(f"layout must be a babbling.BodyLayout (dataset.layout), got "
                             f"{type(layout).__name__}")
    n_out = model.output_map.n_features_in_ if model.output_map.is_fitted else None
    if n_out is not None and n_out != len(layout.arm_joints):
        raise EvalInputError(f"the model outputs {n_out} joint angles but body "
                             f"{layout.name!r} has {len(layout.arm_joints)} arm joints")
    path = Path(path)
    tmp = temporary_path(path)
    try:
        meta, arrays = read_model(model.save(tmp), ASSOCIATION_KIND)
    finally:
        tmp.unlink(missing_ok=True)
    return write_model(path, ASSOCIATION_KIND, {**meta, BODY_KEY: layout.to_dict()}, arrays)


def load_model(path: str | Path) -> tuple[HebbianAssociation, BodyLayout | None]:
    """A trained pair and the names of its body (None for a file that names none).

    Files written by :func:`save_model` name their body; files written by
    ``som`` alone (or by an earlier release) do not.

    Raises
    ------
    EvalInputError
        If the file's body record is malformed.
    SomError
        If the file is missing or is not a model file.
    """
    model = HebbianAssociation.load(path)
    record = read_model(path, ASSOCIATION_KIND)[0].get(BODY_KEY)
    if record is None:
        return model, None
    try:
        layout = BodyLayout(record["name"], tuple(record["arm_joints"]),
                            tuple(record["head_joints"]))
    except (DataError, KeyError, TypeError) as exc:
        raise EvalInputError(f"{str(path)!r}: the record of its body is malformed: {exc}") \
            from None
    if len(layout.arm_joints) != model.output_map.n_features_in_:
        raise EvalInputError(f"{str(path)!r} names {len(layout.arm_joints)} arm joints for a "
                             f"model of {model.output_map.n_features_in_} outputs")
    return model, layout


def check_layout(layout: BodyLayout, body: Body, source: str) -> None:
    """Check that ``source`` (a dataset's or a model's, by ``layout``) is of ``body``.

    Raises
    ------
    EvalInputError
        If the body's name or its arm joints differ; the message names ``source``.
    """
    if layout.name != body.name:
        raise EvalInputError(f"{source} is of body {layout.name!r}, not {body.name!r}")
    if tuple(layout.arm_joints) != tuple(body.arm_joints):
        raise EvalInputError(f"{source} names the arm joints {list(layout.arm_joints)}, but "
                             f"body {body.name!r} babbles with {list(body.arm_joints)}")


__all__ = ["BODY_KEY", "check_layout", "child_seeds", "comma_list", "load_model", "map_size",
           "map_sizes", "model_size", "save_model", "size_labels", "train_pair"]
