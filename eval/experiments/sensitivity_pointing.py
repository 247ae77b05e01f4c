"""The pointing experiment as the person's distance range varies, over seeds (``sensitivity``).

The person's object (:class:`babbling.person.PersonConfig`) is moved at
distances from the shoulder that the paper never states; ``radius_m``'s
default (0.14-0.40 m) is our guess. :data:`PERSON_AXES` scales that range
about the shoulder by each of its values, the rest of the person's motion
and the default preset unchanged. For each seed one task babbles the
training session with the preset (seeded as
:func:`eval.experiments.sensitivity.table1_cells` seeds it), trains the two
100% models (5x5 and 15x15, their model seeds those of Table 1's 100%
cells) once, and runs :func:`eval.experiments.pointing.run_pointing` with
them at every scale of the range (the pointing seed is the seed's fourth
child, as ``reproduce`` derives it). Scaling keeps the seed's uniform draws,
so every frame's distance from the shoulder scales exactly by the factor and
the share of frames within the arm's reach cannot grow with it.

Per seed and scale it measures :data:`POINTING_MEASURES`: both readings'
mean errors of each map over the detected frames, the share of detected
frames the IK reaches, the share of logged frames within the arm's reach
(distance), and each reading's paired t statistic (5x5 vs 15x15). Each
measure's mean over seeds gets a 95% CI (:func:`~eval.experiments.sensitivity.mean_ci`).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from pathlib import Path

from babbling import babble
from babbling.person import PersonConfig
from eval.errors import EvalInputError
from eval.experiments.pointing import run_pointing
from eval.experiments.presets import DEFAULT, Preset
from eval.experiments.robots import NAO
from eval.experiments.sensitivity import (
    AXES,
    Protocol,
    axis_names,
    mean_ci,
    rows_csv,
    seed_list,
    select_axes,
)
from eval.experiments.training import child_seeds, comma_list, map_size, train_pair
from eval.io import write_json, write_text
from eval.progress import Progress
from eval.sweep.engine import JoblibEngine
from nao_kin.bodies import get_body

#: The two maps of the pointing experiment: the smaller (logged) and the larger (drives the arm).
POINTING_MAPS = ("5x5", "15x15")
#: Both readings of "hand position determined by the SOMs" (see pointing_result).
READINGS = ("winner", "posture")
#: Per seed and scale: each reading's mean error per map (mm), the shares, the t statistics.
POINTING_MEASURES = (
    *(f"{r}_{m}_mm" for r in READINGS for m in POINTING_MAPS),
    "within_reach_share", "within_arm_reach_share", "t_winner", "t_posture",
)
#: Detected frames per run with ``--quick`` (tests): the same code path, fewer frames.
QUICK_DETECTED = 200


@dataclass(frozen=True)
class PersonAxis:
    """One setting of the person's motion, varied as factors of its default.

    Attributes
    ----------
    name : str
        The axis' name (``--only``, files).
    field : str
        The :class:`~babbling.person.PersonConfig` field it scales.
    values : tuple of float
        The factors, increasing (1.0: the default).
    unit : str
    why : str
    """

    name: str
    field: str
    values: tuple
    unit: str
    why: str

    def quick_values(self) -> tuple:
        """The two ends of the range (``--quick``)."""
        return (self.values[0], self.values[-1])

    def person(self, factor: float, base: PersonConfig) -> PersonConfig:
        """``base`` with this field's range scaled by ``factor``."""
        return base.replace(**{self.field: tuple(factor * v for v in getattr(base, self.field))})


#: The pointing axes (the one list: the CLI, the page and the docs read it).
PERSON_AXES: tuple[PersonAxis, ...] = (
    PersonAxis("person_radius", "radius_m", (0.75, 1.0, 1.25, 1.5, 2.0), "x default",
               "the object's distances from the shoulder (default 0.14-0.40 m, our guess) "
               "scaled about the shoulder: from 0.105-0.30 m (most waypoints about the Nao's "
               "147-220 mm reach) to 0.28-0.80 m (every waypoint beyond it, still within the "
               "camera's 1 m depth range)"),
)


def select_all(only: object = None) -> tuple[tuple, tuple[PersonAxis, ...]]:
    """Table 1's axes and the pointing axes named in ``only`` (None: all of both).

    Raises
    ------
    EvalInputError
        On an unknown name (listing the valid ones) or an empty list.
    """
    if only is None:
        return AXES, PERSON_AXES
    names = [str(n) for n in comma_list(only, "--only")]
    mine = {a.name for a in PERSON_AXES}
    unknown = [n for n in names if n not in mine and n not in axis_names()]
    if unknown:
        valid = ",".join((*axis_names(), *(a.name for a in PERSON_AXES)))
        raise EvalInputError(f"--only: unknown axis {unknown}; valid: {valid}")
    rest = [n for n in names if n not in mine]
    return (select_axes(rest) if rest else ()), tuple(a for a in PERSON_AXES if a.name in names)


def _models(preset: Preset, seed: int, protocol: Protocol) -> dict:
    """The seed's 100% models of each of :data:`POINTING_MAPS` (Table 1's seeding)."""
    s_train, _, s_models, _ = child_seeds(seed, 4)
    body = get_body(NAO)
    train = babble(protocol.train_minutes, seed=s_train, strategy=preset.strategy(body),
                   body=body, config=preset.babbling_config())
    sizes, fractions = [map_size(m) for m in protocol.maps], protocol.fractions
    model_seeds = child_seeds(s_models, len(sizes) * len(fractions))
    full = fractions.index(max(fractions))
    part = train.first_fraction(max(fractions))
    training = preset.training(protocol.n_iterations)
    return {m: train_pair(part.X, part.Y, map_size(m), training=training,
                          seed=model_seeds[sizes.index(map_size(m)) * len(fractions) + full])
            for m in POINTING_MAPS}


def pointing_measures(result) -> dict:
    """:data:`POINTING_MEASURES` of one pointing run (a ``PointingResult``)."""
    s = result.summary()
    out = {f"{r}_{m}_mm": s["readings"][r]["models"][m]["all"]["mean"]
           for r in READINGS for m in POINTING_MAPS}
    out.update({"within_reach_share": s["within_reach_share"],
                "within_arm_reach_share": s["distance_m"]["within_arm_reach_share"],
                **{f"t_{r}": s["readings"][r]["ttest"]["t"] for r in READINGS}})
    return {"n_frames": s["n_frames"], "n_detected": s["n_detected"], **out}


def seed_rows(preset: Preset, seed: int, axis: PersonAxis, values: tuple,
              protocol: Protocol, person: PersonConfig) -> list[dict]:
    """One seed: train once, then the pointing run at each of ``values`` (one row each)."""
    t0 = time.perf_counter()
    models = _models(preset, seed, protocol)
    train_s = time.perf_counter() - t0
    body, s_pointing = get_body(NAO), child_seeds(seed, 4)[3]
    rows = []
    for value in values:
        cfg = axis.person(value, person)
        t1 = time.perf_counter()
        result = run_pointing(body, models["15x15"], models["5x5"], person=cfg, seed=s_pointing)
        rows.append({"axis": axis.name, "value": value, "seed": seed,
                     "radius_low_m": cfg.radius_m[0], "radius_high_m": cfg.radius_m[1],
                     **pointing_measures(result), "train_s": train_s,
                     "pointing_s": time.perf_counter() - t1})
    return rows


def _task(item: tuple) -> tuple[int, list[dict]]:
    index, *args = item
    return index, seed_rows(*args)


def summarize_pointing(rows: list[dict], base_value: float = 1.0) -> list[dict]:
    """Per axis, value and measure: ``n_seeds``, the mean over seeds and its 95% CI."""
    groups: dict[tuple, list[dict]] = {}
    for r in rows:
        groups.setdefault((r["axis"], r["value"]), []).append(r)
    out = []
    for (axis, value), group in groups.items():
        for m in POINTING_MEASURES:
            mean, low, high = mean_ci([g[m] for g in group])
            out.append({"axis": axis, "value": value, "is_base": value == base_value,
                        "radius_low_m": group[0]["radius_low_m"],
                        "radius_high_m": group[0]["radius_high_m"], "measure": m,
                        "n_seeds": len(group), "mean": mean, "ci_low": low, "ci_high": high})
    return out


@dataclass(frozen=True)
class PointingSensitivity:
    """What :func:`run_pointing_sensitivity` measured (rows as :func:`summarize_pointing`'s)."""

    axes: tuple[PersonAxis, ...]
    values: dict
    seeds: tuple[int, ...]
    person: PersonConfig
    rows: list = field(repr=False)
    seed_rows: list = field(repr=False)


def run_pointing_sensitivity(axes: tuple[PersonAxis, ...] = PERSON_AXES, seeds: object = "0-4",
                             *, protocol: Protocol | None = None, quick: bool = False,
                             base: Preset = DEFAULT, n_jobs: int = 1,
                             progress: bool = True) -> PointingSensitivity:
    """Each pointing axis over its values on every seed, one task (one training) per seed.

    With ``quick``: each axis' two ends and :data:`QUICK_DETECTED` detected
    frames per run. Any ``n_jobs`` gives the same rows (each task depends on
    its seed alone). ``protocol``: the sessions and training (default the paper's).
    """
    seeds = seed_list(seeds)
    protocol = Protocol() if protocol is None else protocol
    person = PersonConfig(n_detected=QUICK_DETECTED) if quick else PersonConfig()
    values = {a.name: a.quick_values() if quick else a.values for a in axes}
    items = [(i, base, s, a, values[a.name], protocol, person)
             for i, (a, s) in enumerate((a, s) for a in axes for s in seeds)]
    found: dict[int, list[dict]] = {}
    with Progress(len(items), "sensitivity (pointing)", enabled=progress) as bar:
        for index, rows in JoblibEngine(n_jobs).map_unordered(_task, items):
            found[index] = rows
            bar.update()
    per_seed = [r for i in range(len(items)) for r in found[i]]
    per_seed.sort(key=lambda r: ([a.name for a in axes].index(r["axis"]), r["value"], r["seed"]))
    return PointingSensitivity(tuple(axes), values, seeds, person,
                               summarize_pointing(per_seed), per_seed)


def write_pointing_outputs(result: PointingSensitivity, out_dir: str | Path, meta: dict,
                           readme: bool) -> tuple[dict[str, Path], str]:
    """Write the pointing CSVs, ``sensitivity_pointing.json`` and one figure per axis.

    With ``readme``, also ``README.md`` (the pointing section alone: no
    Table 1 axis was run). Returns the files written and the page's section
    (Markdown) for the caller to append to its README.
    """
    from eval.report import sensitivity_page as page

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    files = {"pointing_csv": write_text(out / "sensitivity_pointing.csv", rows_csv(result.rows)),
             "pointing_seeds_csv": write_text(out / "sensitivity_pointing_seeds.csv",
                                              rows_csv(result.seed_rows))}
    sections = []
    for a in result.axes:
        name = f"fig_sensitivity_{a.name}.png"
        files[name] = page.pointing_figure(result.rows, a.name, a.unit, out / name)
        sections.append(page.pointing_section(result.rows, {
            "name": a.name, "field": a.field, "values": list(result.values[a.name]),
            "unit": a.unit, "why": a.why}, name, result.person.n_detected))
    text = "\n".join(sections)
    files["pointing_json"] = write_json(out / "sensitivity_pointing.json", {
        **meta, "seeds": list(result.seeds), "person": result.person.to_dict(),
        "axes": [{"name": a.name, "field": a.field, "values": list(result.values[a.name]),
                  "unit": a.unit, "why": a.why} for a in result.axes],
        "effects": {a.name: page.pointing_effects(result.rows, a.name) for a in result.axes},
        "task_s": mean_task_s(result)})
    if readme:
        head = (f"# The pointing experiment's sensitivity to the person's distances\n\n"
                f"Seeds {', '.join(map(str, result.seeds))}; command: `{meta['command']}`; "
                f"{meta['wall_s']:.0f} s wall time with {meta['n_jobs']} worker process(es).\n\n")
        files["readme"] = write_text(out / "README.md", head + text)
    return files, text


def mean_task_s(result: PointingSensitivity) -> dict[str, float]:
    """Mean seconds per seed of the training and per pointing run (the task's time)."""
    train = {r["seed"]: r["train_s"] for r in result.seed_rows}
    run = [r["pointing_s"] for r in result.seed_rows]
    return {"train_s": math.fsum(train.values()) / len(train),
            "pointing_s": math.fsum(run) / len(run)}


__all__ = ["PERSON_AXES", "POINTING_MAPS", "POINTING_MEASURES", "QUICK_DETECTED", "READINGS",
           "PersonAxis", "PointingSensitivity", "mean_task_s", "pointing_measures",
           "run_pointing_sensitivity", "seed_rows", "select_all", "summarize_pointing",
           "write_pointing_outputs"]
