"""Table 1 as each setting the paper leaves unstated varies, one at a time, over seeds.

An :class:`Axis` is one field of a :class:`~eval.experiments.presets.Preset`
with the values it takes and why that range (:data:`AXES`, the one list).
For each value, the rest at the default preset, every seed runs Table 1's
protocol (:func:`table1_cells`: a training and a test session babbled with
the preset's strategy and camera, the paper's six models on the first 1%,
10% and 100%, both measures on the test session), seeded as ``reproduce``
seeds it, so the default preset's cells of seed ``s`` are ``reproduce --seed
s``'s Table 1. Each cell's mean over seeds gets a 95% confidence interval
(Student's t over the per-seed means, :func:`mean_ci`).

The tasks (one per preset and seed, identical ones run once) go to
:class:`eval.sweep.JoblibEngine`, the sweep's engine; each task's numbers
depend on its preset and seed alone, so any number of processes gives the
same results as one. The figures and the page are
:mod:`eval.report.sensitivity_page`'s; the fit of ``paper-fit`` is
:mod:`eval.experiments.paper_fit`.
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass, field
from pathlib import Path

import eval.experiments.paper as paper
from babbling import babble
from eval.errors import EvalInputError
from eval.experiments.metrics import model_errors
from eval.experiments.presets import DEFAULT, Preset
from eval.experiments.robots import NAO
from eval.experiments.stats import t_quantile
from eval.experiments.training import child_seeds, comma_list, train_pair
from eval.io import write_json, write_text
from eval.progress import Progress
from eval.sweep.engine import JoblibEngine
from eval.sweep.grid import parse_axis
from nao_kin.bodies import get_body
from som import PAPER_TRAINING, MapSize

#: The measures of each Table 1 cell, averaged over seeds.
MEASURES = ("quantization_mm", "reach_mm")


@dataclass(frozen=True)
class Protocol:
    """What one seed runs: the sessions' lengths, the iterations, the maps and shares.

    The defaults are the paper's (those of ``reproduce``); :data:`QUICK` is
    a small version for tests and ``--quick``.
    """

    train_minutes: float = paper.TRAIN_MINUTES
    test_minutes: float = paper.TEST_MINUTES
    n_iterations: int = PAPER_TRAINING.n_iterations
    maps: tuple[MapSize, ...] = paper.MAP_SIZES
    fractions: tuple[float, ...] = paper.FRACTIONS

    def to_dict(self) -> dict:
        """Plain values (map sizes as labels)."""
        return {"train_minutes": self.train_minutes, "test_minutes": self.test_minutes,
                "n_iterations": self.n_iterations, "maps": [m.label for m in self.maps],
                "fractions": list(self.fractions)}


#: Short sessions and training (tests, ``--quick``): the same code path, numbers not Table 1's.
QUICK = Protocol(train_minutes=3.0, test_minutes=1.0, n_iterations=1000)


@dataclass(frozen=True)
class Axis:
    """One unstated setting and the values it takes (the default preset's among them).

    Attributes
    ----------
    name : str
        The axis' name (``--only``, files).
    field : str
        The :class:`~eval.experiments.presets.Preset` field it varies.
    values : tuple
        Its values: numbers increasing, choices the default first.
    unit : str
    why : str
        Why this range.
    log : bool
        Whether the figure's x axis is logarithmic.
    """

    name: str
    field: str
    values: tuple
    unit: str
    why: str
    log: bool = False

    def quick_values(self) -> tuple:
        """The two ends of the range (``--quick``)."""
        return (self.values[0], self.values[-1])

    def default(self) -> object:
        """The default preset's value of this axis."""
        return getattr(DEFAULT, self.field)


#: Every axis, with its range and why (the one list: the CLI, the page and the docs read it).
AXES: tuple[Axis, ...] = (
    Axis("speed", "max_speed_rad_s", (0.05, 0.1, 0.2, 0.5, 1.0, 2.0), "rad/s",
         "babbling joint speed limit: from a slow, careful babble to a brisk one, all well "
         "under the Nao's motor limits (about 7 rad/s)", log=True),
    Axis("accel", "max_accel_rad_s2", (0.5, 1.0, 2.0, 5.0, 10.0), "rad/s^2",
         "babbling joint acceleration limit: from gentle to near-instant starts", log=True),
    Axis("workspace", "workspace_scale", (0.5, 0.75, 1.0, 1.25, 1.5), "x",
         "the body's babbling ranges scaled about their centres (clipped to the joint "
         "limits): half to one and a half times the default workspace"),
    Axis("lr_end", "learning_rate_end", (0.001, 0.003, 0.01, 0.03, 0.1), "",
         "the SOMs' end learning rate: a decade either side of the default", log=True),
    Axis("sigma_end", "sigma_end", (0.02, 0.05, 0.1, 0.3, 0.7), "grid spacings",
         "the SOMs' end neighbourhood spread: from near-winner-only up to the hold "
         "phase's 0.7 (no annealing)", log=True),
    Axis("noise", "corner_noise_px", (0.1, 0.3, 1.0, 3.0, 10.0), "px",
         "marker corner noise: from a clean sub-pixel tracker to a poor one", log=True),
    Axis("outliers", "outlier_rate", (0.0, 0.01, 0.03, 0.1), "",
         "share of detections that are gross outliers (a wrong marker within an arm's "
         "reach): none, as the paper reports none, to one in ten"),
    Axis("standardize", "standardize", (False, True), "",
         "standard-score normalisation of the maps' inputs (the authors' library does it)"),
    Axis("schedule", "schedule", ("paper", "inverse_time"), "",
         "the paper's hold-then-anneal schedule, or the authors' library's 1/(1 + t/T)"),
    Axis("activation", "activation", ("tanh", "authors_tanh"), "",
         "the paper's printed activation, or the authors' library's 1/(1 + 2 tanh |d|) "
         "(the links and readout only: the quantization cannot change)"),
    Axis("hebbian_rule", "hebbian_rule", ("positive", "oja"), "",
         "the paper's positive rule, or Oja's rule (the authors' library's option; the "
         "links only: the quantization cannot change)"),
)


def axis_names() -> tuple[str, ...]:
    """The axes' names, in :data:`AXES` order."""
    return tuple(a.name for a in AXES)


def select_axes(only: object = None) -> tuple[Axis, ...]:
    """The axes named in ``only`` (a comma list or sequence; None: all), in :data:`AXES` order.

    Raises
    ------
    EvalInputError
        On an unknown name (listing the valid ones) or an empty list.
    """
    if only is None:
        return AXES
    names = [str(n) for n in comma_list(only, "--only")]
    unknown = [n for n in names if n not in axis_names()]
    if unknown:
        raise EvalInputError(f"--only: unknown axis {unknown}; valid: {','.join(axis_names())}")
    return tuple(a for a in AXES if a.name in names)


def seed_list(value: object, name: str = "--seeds") -> tuple[int, ...]:
    """Seeds from ``"0-4"``, ``"0,3,7"``, a sequence or one integer (the sweep's parser).

    Raises
    ------
    EvalInputError
        On anything that is not a non-negative integer or an inclusive range.
    """
    try:
        return parse_axis("seeds", value)
    except EvalInputError as exc:
        raise EvalInputError(str(exc).replace("seeds:", f"{name}:", 1)) from None


def preset_sessions(preset: Preset, seed: int, protocol: Protocol) -> tuple:
    """The Nao's training and test sessions of ``seed`` under ``preset``, seeded as ``reproduce``.

    Returns
    -------
    train, test : babbling.BabblingDataset
    s_models, s_pointing : int
        The seed's model and pointing child seeds.
    """
    s_train, s_test, s_models, s_pointing = child_seeds(seed, 4)
    body = get_body(NAO)
    strategy, config = preset.strategy(body), preset.babbling_config()
    train = babble(protocol.train_minutes, seed=s_train, strategy=strategy, body=body,
                   config=config)
    test = babble(protocol.test_minutes, seed=s_test, strategy=strategy, body=body,
                  config=config)
    return train, test, s_models, s_pointing


def table1_cells(preset: Preset, seed: int, protocol: Protocol = Protocol()) -> list[dict]:
    """Table 1's cells of one seed with ``preset``: map, fraction, sizes and both measures.

    Seeds as ``reproduce`` does (training session, test session, models),
    on the Nao; both sessions babble with the preset's strategy and camera.

    Returns
    -------
    list of dict
        One per (map, fraction), maps by size then fractions: ``map``,
        ``fraction``, ``seed``, ``n_train``, ``n_test`` and each of
        :data:`MEASURES` (the mean over the test session's targets, mm).
    """
    train, test, s_models, _ = preset_sessions(preset, seed, protocol)
    body, X_test = get_body(NAO), test.X
    model_seeds = iter(child_seeds(s_models, len(protocol.maps) * len(protocol.fractions)))
    training = preset.training(protocol.n_iterations)
    cells = []
    for size in protocol.maps:
        for fraction in protocol.fractions:
            part = train.first_fraction(fraction)
            model = train_pair(part.X, part.Y, size, seed=next(model_seeds), training=training)
            summaries = model_errors(body, model, X_test).summaries()
            cells.append({"map": size.label, "fraction": fraction, "seed": seed,
                          "n_train": part.n_detections, "n_test": len(X_test),
                          **{m: summaries[m].mean for m in MEASURES}})
    return cells


def _task(item: tuple) -> tuple[int, list[dict]]:
    index, preset, seed, protocol = item
    return index, table1_cells(preset, seed, protocol)


def run_presets(presets: list[Preset], seeds: tuple[int, ...], protocol: Protocol = Protocol(),
                *, n_jobs: int = 1, progress: bool = True, label: str = "sensitivity"
                ) -> list[list[dict]]:
    """Table 1's cells of every preset on every seed, in parallel; identical tasks run once.

    Returns
    -------
    list
        For each preset (in order), the cells of every seed (seeds in
        order, :func:`table1_cells`'s cells within).
    """
    tasks: dict[tuple, tuple[Preset, int]] = {}
    for preset in presets:
        for seed in seeds:
            tasks.setdefault((_identity(preset), seed), (preset, seed))
    keys = list(tasks)
    items = [(i, *tasks[k], protocol) for i, k in enumerate(keys)]
    results: dict[int, list[dict]] = {}
    with Progress(len(items), label, enabled=progress) as bar:
        for index, cells in JoblibEngine(n_jobs).map_unordered(_task, items):
            results[index] = cells
            bar.update()
    found = {k: results[i] for i, k in enumerate(keys)}
    return [[c for s in seeds for c in found[(_identity(p), s)]] for p in presets]


def _identity(preset: Preset) -> tuple:
    """What makes two presets run the same tasks: the tunable fields and the observation's."""
    return (tuple(preset.values().items()), tuple(preset.observation))


def mean_ci(values: list[float], level: float = 0.95) -> tuple[float, float, float]:
    """Mean of ``values`` and its ``level`` confidence interval (Student's t).

    Returns ``(mean, low, high)``; the interval is NaN with fewer than two values.
    """
    n = len(values)
    mean = math.fsum(values) / n
    if n < 2:
        return mean, math.nan, math.nan
    sd = math.sqrt(math.fsum((v - mean) ** 2 for v in values) / (n - 1))
    half = t_quantile(0.5 + level / 2, n - 1) * sd / math.sqrt(n)
    return mean, mean - half, mean + half


def summarize(cells: list[dict]) -> list[dict]:
    """Per (map, fraction): ``n_seeds`` and each measure's mean over seeds with its 95% CI."""
    groups: dict[tuple, list[dict]] = {}
    for c in cells:
        groups.setdefault((c["map"], c["fraction"]), []).append(c)
    out = []
    for (size, fraction), group in groups.items():
        row = {"map": size, "fraction": fraction, "n_seeds": len(group)}
        for m in MEASURES:
            mean, low, high = mean_ci([c[m] for c in group])
            row.update({f"{m}_mean": mean, f"{m}_ci_low": low, f"{m}_ci_high": high})
        out.append(row)
    return out


@dataclass(frozen=True)
class SensitivityResult:
    """What :func:`run_sensitivity` measured.

    Attributes
    ----------
    axes : tuple of Axis
    values : dict
        Axis name -> the values run.
    seeds : tuple of int
    protocol : Protocol
    base : Preset
        Where the other settings stayed.
    rows : list of dict
        One per axis value and cell: ``axis``, ``field``, ``value``,
        ``is_base`` (the base preset's value) and :func:`summarize`'s columns.
    seed_rows : list of dict
        One per axis value, cell and seed (``axis``, ``value`` and
        :func:`table1_cells`'s columns).
    """

    axes: tuple[Axis, ...]
    values: dict
    seeds: tuple[int, ...]
    protocol: Protocol
    base: Preset
    rows: list = field(repr=False)
    seed_rows: list = field(repr=False)


def run_sensitivity(axes: tuple[Axis, ...] = AXES, seeds: object = "0-4", *,
                    protocol: Protocol = Protocol(), quick_values: bool = False,
                    base: Preset = DEFAULT, n_jobs: int = 1,
                    progress: bool = True) -> SensitivityResult:
    """Vary each axis over its values, one at a time, the rest at ``base``, on every seed.

    Parameters
    ----------
    axes : tuple of Axis
    seeds : str, int or sequence of int
        Any spelling of :func:`seed_list` (default 0-4).
    protocol : Protocol
    quick_values : bool
        Run only each axis' two ends (:meth:`Axis.quick_values`).
    base : Preset
        Where the other settings stay (default: the default preset).
    n_jobs : int
        Worker processes (joblib; -1: every core).
    progress : bool
        A progress bar on stderr.

    Returns
    -------
    SensitivityResult
    """
    seeds = seed_list(seeds)
    values = {a.name: a.quick_values() if quick_values else a.values for a in axes}
    plan = [(a, v) for a in axes for v in values[a.name]]
    presets = [base.replace(**{a.field: v}) for a, v in plan]
    per_preset = run_presets(presets, seeds, protocol, n_jobs=n_jobs, progress=progress)
    rows, seed_rows = [], []
    for (axis, value), cells in zip(plan, per_preset, strict=True):
        head = {"axis": axis.name, "field": axis.field, "value": value,
                "is_base": value == getattr(base, axis.field)}
        rows.extend({**head, **r} for r in summarize(cells))
        seed_rows.extend({"axis": axis.name, "value": value, **c} for c in cells)
    return SensitivityResult(tuple(axes), values, seeds, protocol, base, rows, seed_rows)


def rows_csv(rows: list[dict]) -> str:
    """CSV text of ``rows`` (dicts with the same keys; floats to 6 significant digits)."""
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=list(rows[0]), lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in row.items()})
    return buf.getvalue()


def write_outputs(result: SensitivityResult, out_dir: str | Path, meta: dict,
                  extra: str = "") -> dict[str, Path]:
    """Write the CSVs, one figure per axis, ``sensitivity.json`` and ``README.md``.

    ``meta`` holds ``command``, ``wall_s`` and ``n_jobs`` (for the page);
    ``extra`` (Markdown) ends the page (the pointing axes' sections). Returns
    name -> path of every file written (atomically).
    """
    from eval.report import sensitivity_page as page

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    axes = [{"name": a.name, "field": a.field, "values": list(result.values[a.name]),
             "base": getattr(result.base, a.field), "unit": a.unit, "why": a.why, "log": a.log}
            for a in result.axes]
    meta = {**meta, "seeds": list(result.seeds), "protocol": result.protocol.to_dict(),
            "preset": result.base.name, "base": result.base.values()}
    files = {"csv": write_text(out / "sensitivity.csv", rows_csv(result.rows)),
             "seeds_csv": write_text(out / "sensitivity_seeds.csv", rows_csv(result.seed_rows))}
    figures = {}
    for a in axes:
        figures[a["name"]] = f"fig_sensitivity_{a['name']}.png"
        files[figures[a["name"]]] = page.axis_figure(result.rows, a, MEASURES,
                                                     out / figures[a["name"]])
    files["json"] = write_json(out / "sensitivity.json", {
        **meta, "axes": axes, "effects": page.effects(result.rows, MEASURES)})
    files["readme"] = write_text(out / "README.md",
                                 page.render(result.rows, axes, MEASURES, meta, figures)
                                 + ("\n" + extra if extra else ""))
    return files


__all__ = ["AXES", "MEASURES", "QUICK", "Axis", "Protocol", "SensitivityResult", "axis_names",
           "mean_ci", "preset_sessions", "rows_csv", "run_presets", "run_sensitivity",
           "seed_list", "select_axes", "summarize", "table1_cells", "write_outputs"]
