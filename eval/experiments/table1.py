"""The paper's Table 1: pointing precision of each map size trained on shares of a session.

Models are trained on the first fraction (in time order) of one babbling
session of a body and tested on an independent session; the body's own IK
(the Nao's analytic IK, another body's numerical one) is added as a row of
its own. Each cell reports the metrics of :mod:`eval.experiments.metrics`
(at the body's marker) as mean and SD, beside the paper's figure, which
exists only for the Nao (the paper's robot). The defaults are the paper's
sizes and shares (5x5 and 15x15 on 1%, 10% and 100%,
:mod:`eval.experiments.paper`).

Beside the paper's first-X% rows, a *random* control (``sample``
:data:`RANDOM`): each map trained on a random subsample of the whole
training session, as large as its first share (the smallest fraction), so
that the effect of time order is visible. Table 1 over seeds is
:mod:`eval.experiments.over_seeds`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

import eval.experiments.paper as paper
from eval.experiments.metrics import IK_LABEL, METRICS, Errors, ik_errors, model_errors
from eval.experiments.robots import NAO, ik_label
from eval.experiments.stats import Summary
from eval.experiments.training import child_seeds, map_size, train_pair
from nao_kin.ik import REACHED
from som import PAPER_TRAINING, TrainingConfig

#: How a row's training data were taken from the session: its first share in time order
#: (the paper's), a random subsample of the same size (the control), none (the IK).
FIRST, RANDOM, NONE = "first", "random", "none"
SAMPLES = (FIRST, RANDOM, NONE)
CSV_COLUMNS = (
    ["map", "sample", "fraction", "n_train", "n_test"]
    + [f"{m}_{s}" for m in METRICS for s in ("mean", "sd")]
    + ["paper_mm_mean", "paper_mm_sd"]
)


class RowPlace:
    """What Table 1's rows and its cells over seeds share: their place and their name.

    Needs ``map``, ``sample``, ``fraction`` and ``baseline`` attributes.
    """

    @property
    def is_ik(self) -> bool:
        """Whether this is the IK's row (no map, no training data)."""
        return self.sample == NONE

    @property
    def name(self) -> str:
        """How tables name the row: the map's label, or the IK's (``"analytic IK"``)."""
        return self.baseline if self.is_ik and self.baseline else self.map

    def place_record(self) -> dict:
        """The CSVs' first columns: map, sample, fraction (NaN for the IK: not applicable)."""
        return {"map": self.map, "sample": self.sample,
                "fraction": math.nan if self.fraction is None else self.fraction}


@dataclass(frozen=True)
class Table1Row(RowPlace):
    """One row of Table 1: a model (or the IK) and its test metrics.

    ``fraction`` is the share of the training session used, ``sample`` how
    it was taken (:data:`FIRST`: its first share in time order, the
    paper's; :data:`RANDOM`: a random subsample as large). The IK row
    (``map`` :data:`~eval.experiments.metrics.IK_LABEL`, ``sample``
    :data:`NONE`) uses no training data (``n_train`` 0, ``fraction`` None:
    not applicable) and is tested on the whole test session. Its
    ``quantization_mm`` is None: it has no map; ``baseline`` names it
    (``"analytic IK"``) and ``reached`` says which targets it reached.
    """

    map: str
    fraction: float | None
    n_train: int
    n_test: int
    metrics: dict[str, Summary | None]
    paper: tuple[float, float] | None
    errors: Errors = field(repr=False, compare=False)
    baseline: str | None = None
    reached: np.ndarray | None = field(default=None, repr=False, compare=False)
    sample: str = FIRST

    @property
    def key(self) -> tuple[str, str, float | None]:
        """``(map, sample, fraction)``: the row's place in Table 1, the same in every seed."""
        return (self.map, self.sample, self.fraction)

    def to_record(self) -> dict:
        """The CSV row (NaN where a value is not defined, the IK's fraction among them)."""
        rec: dict = {**self.place_record(), "n_train": self.n_train, "n_test": self.n_test}
        for name in METRICS:
            s = self.metrics[name]
            rec[f"{name}_mean"] = math.nan if s is None else s.mean
            rec[f"{name}_sd"] = math.nan if s is None else s.sd
        rec["paper_mm_mean"], rec["paper_mm_sd"] = self.paper or (math.nan, math.nan)
        return rec


def run_table1(
    body,
    train,
    test,
    *,
    maps: tuple = paper.MAP_SIZES,
    fractions: tuple[float, ...] = paper.FRACTIONS,
    seed: int = 0,
    training: TrainingConfig = PAPER_TRAINING,
    on_step=None,
    control_seed: int | None = None,
) -> tuple[list[Table1Row], dict]:
    """Train every map size on every fraction, test all on ``test``, add the body's IK.

    Parameters
    ----------
    body : nao_kin.body.Body
        The body the sessions were babbled on (the reach is judged at its marker).
    train, test : babbling.BabblingDataset
    maps : tuple of som.MapSize (or any spelling of one)
        Default: the paper's, 5x5 and 15x15.
    fractions : tuple of float
        Shares of ``train``, in time order (default: the paper's, 1%, 10%, 100%).
    seed : int
        Seeds each model (one child seed per map and fraction).
    training : som.TrainingConfig
        Default: the paper's (:data:`som.PAPER_TRAINING`).
    on_step : callable, optional
        Called with a short label after each model (progress).
    control_seed : int, optional
        With a seed, each map is also trained on a random subsample of the
        whole of ``train`` as large as its first ``min(fractions)`` (the
        random control, ``sample`` :data:`RANDOM`); the seed draws the
        subsample (one for all maps) and the control models' seeds. The
        other rows do not depend on it.

    Returns
    -------
    rows : list of Table1Row
        Maps by size then fraction, each map's random control right after
        its first share, then the IK row (the paper's figures only on the
        Nao, :data:`~nao_kin.bodies.registry.NAO`).
    models : dict
        ``(som.MapSize, fraction) -> fitted HebbianAssociation``.
    """
    X_test = test.X
    frame = body.marker_frame
    figures = paper.TABLE1 if body.name == NAO else {}
    sizes = [map_size(m) for m in maps]
    seeds = iter(child_seeds(seed, len(sizes) * len(fractions)))
    control = None if control_seed is None else _control_sample(train, min(fractions),
                                                                control_seed, len(sizes))
    rows, models = [], {}
    for k, size in enumerate(sizes):
        for fraction in fractions:
            part = train.first_fraction(fraction)
            model = train_pair(part.X, part.Y, size, seed=next(seeds), training=training)
            errors = model_errors(body, model, X_test, frame=frame)
            models[(size, fraction)] = model
            rows.append(Table1Row(size.label, fraction, part.n_detections, len(X_test),
                                  errors.summaries(), figures.get((size, fraction)), errors))
            if on_step is not None:
                on_step(f"{size.label} on {fraction:.0%}")
            if control is not None and fraction == min(fractions):
                idx, model_seeds = control
                model = train_pair(train.X[idx], train.Y[idx], size, seed=model_seeds[k],
                                   training=training)
                errors = model_errors(body, model, X_test, frame=frame)
                rows.append(Table1Row(size.label, fraction, len(idx), len(X_test),
                                      errors.summaries(), None, errors, sample=RANDOM))
    errors, status = ik_errors(body, X_test, frame=frame)
    label = ik_label(body)
    rows.append(Table1Row(IK_LABEL, None, 0, len(X_test), errors.summaries(), None, errors,
                          label, status == REACHED, sample=NONE))
    if on_step is not None:
        on_step(label)
    return rows, models


def _control_sample(train, fraction: float, seed: int, n_maps: int
                    ) -> tuple[np.ndarray, list[int]]:
    """The random control's detections (sorted indices into ``train.X``) and its model seeds.

    As many detections as ``train.first_fraction(fraction)`` holds, drawn
    without replacement from the whole session by the first child seed of
    ``seed``; the other ``n_maps`` child seeds seed the control models.
    """
    first, *model_seeds = child_seeds(seed, 1 + n_maps)
    n = train.first_fraction(fraction).n_detections
    idx = np.sort(np.random.default_rng(first).choice(train.n_detections, n, replace=False))
    return idx, model_seeds


def row_label(row: Table1Row) -> str:
    """How figures name a row: ``"15x15 100%"``, ``"5x5 random 1%"``, or the IK's name."""
    if row.is_ik:
        return row.name
    return f"{row.map} {'random ' if row.sample == RANDOM else ''}{row.fraction:.0%}"
