"""The body's geometry and motion switched on one at a time: what each does to the results.

Four switches make the synthetic experience more like the real robot's
(:data:`SWITCHES`, each a :class:`~eval.experiments.presets.Preset` field):
the arm hiding its own marker (occlusion), the arm-collision protection
(self-collision), the head's yaw-dependent pitch range (head limits), and a
pointing arm that moves under the babbling's joint limits rather than jumping
(arm motion). :data:`CONDITIONS` runs the base preset with every switch
off, with each one on alone, and with all on, on every seed.

Each (condition, seed) is one task (:func:`condition_seed`), seeded as
``reproduce`` seeds a seed (training and test sessions, models, pointing
experiment: :func:`~eval.experiments.training.child_seeds`), so a condition
changes the experience and nothing else. It measures (:data:`MEASURES`) the
training session's detection rate and share of occluded frames, its
workspace coverage (occupied 1 cm voxels of the detections), the babbling
targets the collision protection changed, Table 1's cells (both measures,
first shares), the IK's reach error on the test session, and the pointing
experiment's errors of both maps and the IK.

:func:`summarize` gives, per condition and measure, the mean over seeds with
its 95% CI and the paired difference from ``none`` (same seeds) with its CI
and two-sided paired t-test; where the paper gives a figure
(:data:`PAPER_FIGURES`) also the paired change of the distance to it
(:func:`direction`: ``towards`` or ``away`` only at p < 0.05, else ``no
significant change``).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

import eval.experiments.paper as paper
from babbling import FrameStatus, Observer, occupied_voxels
from eval.errors import EvalInputError
from eval.experiments.metrics import IK_LABEL
from eval.experiments.pointing import pointing_observation, run_pointing
from eval.experiments.presets import DEFAULT, Preset, get_preset
from eval.experiments.robots import NAO
from eval.experiments.seed_run import pointing_means
from eval.experiments.sensitivity import Protocol, mean_ci, preset_sessions, rows_csv
from eval.experiments.stats import paired_t
from eval.experiments.table1 import FIRST, run_table1
from eval.experiments.training import comma_list
from eval.io import write_json, write_text
from eval.progress import Progress
from eval.sweep.engine import JoblibEngine
from nao_kin.bodies import get_body

#: The level of every interval and test here.
ALPHA = 0.05
#: The paper's sessions, iterations, maps and shares (``reproduce``'s).
PAPER_PROTOCOL = Protocol()


@dataclass(frozen=True)
class Switch:
    """One way the experience is made more like the real robot's.

    Attributes
    ----------
    name : str
        The condition's name.
    field : str
        The :class:`~eval.experiments.presets.Preset` field it sets.
    on, off : object
        The field's values with the switch on and off.
    what : str
        What it does (the report's words).
    """

    name: str
    field: str
    on: object
    off: object
    what: str


#: Every switch (the one list: the CLI, the report and the docs read it). ``arm_motion``
#: is the pointing experiment's setting (:func:`eval.experiments.pointing.run_pointing`), the
#: others are :class:`~eval.experiments.presets.Preset` fields.
SWITCHES: tuple[Switch, ...] = (
    Switch("occlusion", "occlusion", True, False,
           "a detection needs a clear line of sight from the camera to the marker past the "
           "body's collision geometry"),
    Switch("self_collision", "self_collision", True, False,
           "babbling targets whose path would bring the arm into the body are skipped"),
    Switch("head_limits", "head_pitch_table", True, False,
           "the head's pitch range narrows with its yaw (the published anti-collision table)"),
    Switch("arm_motion", "arm_motion", "follow", "instant",
           "in the pointing experiment the arm moves to each chosen posture under the "
           "babbling's joint speed and acceleration limits instead of jumping to it"),
)
#: The observers compared with the statistical model of ``none``, each alone (not in
#: ``all``), name -> what (the report's words): the fast model with the fields that
#: ``calibrate-observer`` fitted to ArUco (the ``detector-calibrated`` preset's), and the
#: rendered observer itself (every frame rendered and read by ArUco; the ``render``
#: extra, about 3 minutes per 40-minute session). The person's object in the pointing
#: experiment carries no printed marker: the statistical model watches it (the
#: calibrated one under ``calibrated``, the default one under ``rendered``).
OBSERVERS: dict[str, str] = {
    "calibrated": "the fast observation model with the fields fitted to ArUco on rendered "
                  "frames (preset detector-calibrated: noise, gates, blur, outliers)",
    "rendered": "every babbling frame rendered and read by OpenCV's ArUco detector (the "
                "rendered observer), the head following its detections",
}
#: The default conditions: every switch off, each alone, all together.
DEFAULT_CONDITIONS: tuple[str, ...] = ("none", *(s.name for s in SWITCHES), "all")
#: Every condition: the default ones, then the observers (run only when named).
CONDITIONS: tuple[str, ...] = (*DEFAULT_CONDITIONS, *OBSERVERS)


def condition_settings(base: Preset, condition: str) -> tuple[Preset, str]:
    """``base`` with every switch off but those of ``condition`` (``"all"``: every one).

    Returns
    -------
    preset : Preset
    arm_motion : str
        The pointing experiment's arm motion.

    Raises
    ------
    EvalInputError
        On an unknown condition (listing the valid ones).
    """
    if condition not in CONDITIONS:
        raise EvalInputError(f"unknown condition {condition!r}; valid: {','.join(CONDITIONS)}")
    values = {s.field: (s.on if condition in (s.name, "all") else s.off) for s in SWITCHES}
    arm_motion = values.pop("arm_motion")
    preset = base.replace(**values)
    if condition == "calibrated":
        fitted = get_preset("detector-calibrated")
        preset = dataclasses.replace(preset, corner_noise_px=fitted.corner_noise_px,
                                     outlier_rate=fitted.outlier_rate,
                                     observation=fitted.observation)
    elif condition == "rendered":
        preset = dataclasses.replace(preset, observation=(*preset.observation,
                                                          ("observer", "rendered")))
    return preset, arm_motion


def select_conditions(only: object = None) -> tuple[str, ...]:
    """The conditions named in ``only`` (comma list or sequence; None: all), ``none`` always first.

    Raises
    ------
    EvalInputError
        On an unknown name.
    """
    if only is None:
        return DEFAULT_CONDITIONS
    names = [str(n) for n in comma_list(only, "--only")]
    unknown = [n for n in names if n not in CONDITIONS]
    if unknown:
        raise EvalInputError(f"--only: unknown condition {unknown}; valid: "
                             f"{','.join(CONDITIONS)}")
    return tuple(c for c in CONDITIONS if c == "none" or c in names)


def _cell(size_label: str, fraction: float, measure: str) -> str:
    return f"table1 {size_label} {fraction:.0%} {measure}"


#: The paper's figure for a measure, where it gives one (mm): Table 1's is the
#: quantization error (docs/sensitivity.md), the pointing experiment's the reach error.
PAPER_FIGURES: dict[str, float] = {
    **{_cell(size.label, f, "quantization_mm"): mean for (size, f), (mean, _) in
       paper.TABLE1.items()},
    **{f"pointing {size.label} reach_mm": mean for size, (mean, _) in paper.POINTING.items()},
}


def condition_seed(preset: Preset, arm_motion: str, seed: int,
                   protocol: Protocol = PAPER_PROTOCOL) -> dict:
    """Every measure of one seed under a condition's settings, on the Nao.

    Returns
    -------
    dict
        Measure name -> value (see the module docstring); the names are the
        same for every condition and seed of one protocol.
    """
    train, test, s_models, s_pointing = preset_sessions(preset, seed, protocol)
    body, config = get_body(NAO), preset.babbling_config()
    out = {"detection_rate": train.detection_rate,
           "occluded_share": float(np.mean(train.frames.status == FrameStatus.OCCLUDED)),
           "coverage_voxels": float(occupied_voxels(train.X)),
           "collision_targets": float(train.self_collision_skipped or 0)}
    rows, models = run_table1(body, train, test, maps=protocol.maps,
                              fractions=protocol.fractions, seed=s_models,
                              training=preset.training(protocol.n_iterations))
    for row in rows:
        if row.baseline is not None:
            out["ik reach_mm"] = row.metrics["reach_mm"].mean
        elif row.sample == FIRST:
            for m in ("quantization_mm", "reach_mm"):
                out[_cell(row.map, row.fraction, m)] = row.metrics[m].mean
    full = max(protocol.fractions)
    large, small = models[(protocol.maps[-1], full)], models[(protocol.maps[0], full)]
    # the condition's camera and head; run_pointing watches the object without occlusion,
    # and with the statistical model (the object carries no printed marker: OBSERVERS)
    watch = config.observation.replace(observer="model")
    observer = Observer(pointing_observation(body, watch), config.tracking, body=body)
    result = run_pointing(body, large, small, seed=s_pointing, observer=observer,
                          arm_motion=arm_motion)
    means = pointing_means(result, {result.maps[0]: large, result.maps[1]: small})
    for tag, values in means.items():
        for m in ("reach_mm", "pointing_deg"):
            out[f"pointing {tag} {m}"] = values[m]
    ik = result.tracks[IK_LABEL]
    out["pointing ik reach_mm"] = float(np.mean(ik.error_mm[result.detected]))
    return out


def _task(item: tuple) -> tuple[str, int, dict]:
    condition, settings, seed, protocol = item
    return condition, seed, condition_seed(*settings, seed, protocol)


@dataclass(frozen=True)
class RealismResult:
    """What :func:`run_realism` measured.

    Attributes
    ----------
    conditions : tuple of str
    seeds : tuple of int
    protocol : Protocol
    base : Preset
    per_seed : dict
        ``(condition, seed) -> {measure: value}``.
    rows : list of dict
        :func:`summarize`'s rows.
    """

    conditions: tuple[str, ...]
    seeds: tuple[int, ...]
    protocol: Protocol
    base: Preset
    per_seed: dict = field(repr=False)
    rows: list = field(repr=False)


def run_realism(conditions: tuple[str, ...] = DEFAULT_CONDITIONS,
                seeds: tuple[int, ...] = (0, 1, 2, 3, 4), *,
                protocol: Protocol = PAPER_PROTOCOL, base: Preset = DEFAULT, n_jobs: int = 1,
                progress: bool = True) -> RealismResult:
    """Every condition on every seed (in parallel), then :func:`summarize`.

    Raises
    ------
    EvalInputError
        With fewer than two seeds (no interval), or ``none`` missing.
    """
    seeds = tuple(seeds)
    if len(seeds) < 2:
        raise EvalInputError(f"--seeds: give at least 2 seeds for the intervals, got {seeds}")
    if "none" not in conditions:
        raise EvalInputError("the conditions must include 'none' (the differences are from it)")
    items = [(c, condition_settings(base, c), s, protocol) for c in conditions for s in seeds]
    per_seed = {}
    with Progress(len(items), "realism", enabled=progress) as bar:
        for condition, seed, values in JoblibEngine(n_jobs).map_unordered(_task, items):
            per_seed[(condition, seed)] = values
            bar.update()
    return RealismResult(tuple(conditions), seeds, protocol, base, per_seed,
                         summarize(per_seed, conditions, seeds))


def direction(distance_change: float, p_value: float) -> str:
    """``towards`` / ``away`` from the paper when the paired change is significant, else none."""
    if not (p_value < ALPHA) or distance_change == 0.0:
        return "no significant change"
    return "towards" if distance_change < 0 else "away"


def _difference(a: list[float], b: list[float]) -> tuple[float, float, float, float]:
    """Mean of ``a - b`` over seeds, its CI, and the paired t-test's p (1 when all zero)."""
    diff = [x - y for x, y in zip(a, b, strict=True)]
    mean, low, high = mean_ci(diff)
    if all(d == 0.0 for d in diff):
        return mean, low, high, 1.0
    _, p = paired_t(np.array(a), np.array(b))
    return mean, low, high, p


def summarize(per_seed: dict, conditions: tuple[str, ...], seeds: tuple[int, ...]) -> list[dict]:
    """Per condition and measure: mean and CI, the paired change from ``none``, towards the paper.

    Returns
    -------
    list of dict
        ``condition``, ``measure``, ``n_seeds``, ``mean``, ``ci_low``,
        ``ci_high``; ``change``, ``change_ci_low``, ``change_ci_high``,
        ``change_p`` (from ``none``; NaN for ``none`` itself); ``paper`` (NaN
        where none) and ``vs_paper`` (:func:`direction`, ``""`` where not
        applicable).
    """
    measures = list(per_seed[(conditions[0], seeds[0])])
    rows = []
    for condition in conditions:
        for m in measures:
            values = [per_seed[(condition, s)][m] for s in seeds]
            base = [per_seed[("none", s)][m] for s in seeds]
            mean, low, high = mean_ci(values)
            row = {"condition": condition, "measure": m, "n_seeds": len(seeds), "mean": mean,
                   "ci_low": low, "ci_high": high, "change": math.nan,
                   "change_ci_low": math.nan, "change_ci_high": math.nan,
                   "change_p": math.nan, "paper": PAPER_FIGURES.get(m, math.nan),
                   "vs_paper": ""}
            if condition != "none":
                change = _difference(values, base)
                row.update(zip(("change", "change_ci_low", "change_ci_high", "change_p"),
                               change, strict=True))
                if m in PAPER_FIGURES:
                    ref = PAPER_FIGURES[m]
                    d_mean, _, _, d_p = _difference([abs(v - ref) for v in values],
                                                    [abs(v - ref) for v in base])
                    row["vs_paper"] = direction(d_mean, d_p)
            rows.append(row)
    return rows


def write_outputs(result: RealismResult, out_dir: str | Path, meta: dict) -> dict[str, Path]:
    """Write ``realism.csv``, ``realism_seeds.csv``, ``realism.json`` and ``README.md``.

    ``meta`` holds ``command``, ``wall_s`` and ``n_jobs``. Returns name ->
    path of every file written.
    """
    from eval.report import realism_page as page

    out = Path(out_dir)
    switches = [{"name": s.name, "field": s.field, "on": s.on, "off": s.off, "what": s.what}
                for s in SWITCHES]
    switches += [{"name": name, "field": "observation", "on": name, "off": "model", "what": what}
                 for name, what in OBSERVERS.items() if name in result.conditions]
    meta = {**meta, "seeds": list(result.seeds), "protocol": result.protocol.to_dict(),
            "preset": result.base.name, "conditions": list(result.conditions)}
    seed_rows = [{"condition": c, "seed": s, "measure": m, "value": v}
                 for (c, s), values in result.per_seed.items() for m, v in values.items()]
    return {
        "csv": write_text(out / "realism.csv", rows_csv(result.rows)),
        "seeds_csv": write_text(out / "realism_seeds.csv", rows_csv(seed_rows)),
        "json": write_json(out / "realism.json", {**meta, "switches": switches,
                                                  "alpha": ALPHA, "rows": result.rows}),
        "readme": write_text(out / "README.md", page.render(result.rows, switches, meta, ALPHA)),
    }


__all__ = ["ALPHA", "CONDITIONS", "DEFAULT_CONDITIONS", "OBSERVERS", "PAPER_FIGURES", "SWITCHES",
           "RealismResult", "Switch",
           "condition_settings", "condition_seed", "direction", "run_realism",
           "select_conditions", "summarize", "write_outputs"]
