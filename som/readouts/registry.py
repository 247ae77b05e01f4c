"""The one registry of readouts: name -> :class:`Readout`, in a fixed order.

A readout turns targets into postures through a fitted
:class:`~som.hebbian.HebbianAssociation`; the maps and links are fixed, only
the last step differs. ``winner`` and ``weighted`` are the model's own
(``HebbianAssociation(readout=...)``, :data:`MODEL_READOUTS`); ``body`` needs
the body's forward kinematics, ``local_linear`` maps fitted on the training
pairs. :func:`readout_postures` runs one by name, :func:`postures_by_readout`
several on the same targets.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from som.errors import SomParameterError
from som.readouts.body import Forward, body_readout
from som.readouts.local_linear import LocalLinearReadout


@dataclass(frozen=True)
class Readout:
    """One readout of the registry.

    Attributes
    ----------
    name : str
    summary : str
        One line: what it returns.
    in_model : bool
        Whether ``HebbianAssociation.predict(X, readout=name)`` runs it.
    needs_forward : bool
        Whether it needs the body's forward kinematics (``forward=``).
    needs_training_pairs : bool
        Whether it needs a :class:`LocalLinearReadout` fitted on the training pairs.
    run : callable
        ``run(model, X, forward, local_linear)`` -> postures ``(n, n_out_features)``.
    """

    name: str
    summary: str
    in_model: bool
    needs_forward: bool
    needs_training_pairs: bool
    run: Callable[[Any, object, Forward | None, LocalLinearReadout | None], np.ndarray]


def _model_readout(name: str) -> Callable[..., np.ndarray]:
    def run(model: Any, X: object, forward: object, local_linear: object) -> np.ndarray:
        return model.predict(X, readout=name)

    return run


def _body(model: Any, X: object, forward: Forward | None, local_linear: object) -> np.ndarray:
    if forward is None:
        raise SomParameterError("the 'body' readout needs forward (the body's kinematics)")
    return body_readout(model, X, forward)


def _local_linear(model: Any, X: object, forward: object,
                  local_linear: LocalLinearReadout | None) -> np.ndarray:
    if local_linear is None:
        raise SomParameterError("the 'local_linear' readout needs a fitted LocalLinearReadout")
    return local_linear.predict(X)


_REGISTRY = {r.name: r for r in (
    Readout("winner", "the weights of the output unit most strongly linked to the input winner "
            "(the paper)", True, False, False, _model_readout("winner")),
    Readout("weighted", "the score-weighted mean of the top_k links' output units",
            True, False, False, _model_readout("weighted")),
    Readout("body", "the linked output unit whose forward kinematics lands nearest the target",
            False, True, False, _body),
    Readout("local_linear", "the input winner's affine map fitted on the training pairs it won",
            False, False, True, _local_linear),
)}

#: Every readout's name, in the order tables and figures list them.
READOUTS = tuple(_REGISTRY)

#: The readouts a :class:`~som.hebbian.HebbianAssociation` runs itself (its ``readout``).
MODEL_READOUTS = tuple(sorted(r.name for r in _REGISTRY.values() if r.in_model))


def readout_names() -> tuple[str, ...]:
    """Every readout's name (:data:`READOUTS`)."""
    return READOUTS


def get_readout(name: object) -> Readout:
    """The registry entry of ``name``.

    Raises
    ------
    SomParameterError
        For an unknown name, listing the known ones.
    """
    if not isinstance(name, str) or name not in _REGISTRY:
        raise SomParameterError(f"unknown readout {name!r}; choose one of {list(READOUTS)}")
    return _REGISTRY[name]


def readout_postures(
    model: Any, X: object, readout: str, *, forward: Forward | None = None,
    local_linear: LocalLinearReadout | None = None,
) -> np.ndarray:
    """Postures of one readout for targets ``X``.

    Parameters
    ----------
    model : som.HebbianAssociation
        Fitted.
    X : array-like, shape (n, n_in_features)
    readout : one of :data:`READOUTS`
    forward : callable, optional
        Needed by ``"body"`` (:func:`som.readouts.body.body_readout`).
    local_linear : LocalLinearReadout, optional
        Fitted; needed by ``"local_linear"``.

    Returns
    -------
    ndarray, shape (n, n_out_features)

    Raises
    ------
    SomParameterError
        On an unknown readout or a missing ingredient.
    """
    return get_readout(readout).run(model, X, forward, local_linear)


def postures_by_readout(
    model: Any, X: object, readouts: Sequence[str] = READOUTS, *,
    forward: Forward | None = None, X_train: object = None, Y_train: object = None,
) -> dict[str, np.ndarray]:
    """Postures of several readouts for the same targets, by name (in the order given).

    Parameters
    ----------
    model : som.HebbianAssociation
        Fitted.
    X : array-like, shape (n, n_in_features)
    readouts : sequence of str, default :data:`READOUTS`
    forward : callable, optional
        Needed by ``"body"``.
    X_train, Y_train : array-like, optional
        The training pairs; needed by ``"local_linear"`` (its maps are fitted on them).

    Returns
    -------
    dict
        Readout name -> postures, shape (n, n_out_features).
    """
    entries = [get_readout(name) for name in readouts]
    llm = None
    if any(r.needs_training_pairs for r in entries):
        if X_train is None or Y_train is None:
            raise SomParameterError("the 'local_linear' readout needs X_train and Y_train")
        llm = LocalLinearReadout().fit(model, X_train, Y_train)
    return {r.name: r.run(model, X, forward, llm) for r in entries}


__all__ = [
    "MODEL_READOUTS",
    "READOUTS",
    "Readout",
    "get_readout",
    "postures_by_readout",
    "readout_names",
    "readout_postures",
]
