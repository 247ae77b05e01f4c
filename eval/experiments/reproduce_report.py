"""The files of ``nao-pointing reproduce``: figures, tables, summary.json and the report page.

:func:`write_report` writes them into the (temporary) result folder that
:func:`eval.experiments.reproduce.reproduce` swaps into place;
:func:`body_summary`, :func:`versions` and :func:`presets_compared` are what
summary.json and the page say of the body, the packages and the presets.
"""

from __future__ import annotations

import importlib.metadata
import platform
from collections.abc import Callable
from dataclasses import asdict
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

import eval.experiments.paper as paper
from eval.errors import EvalInputError
from eval.experiments.claims import RULES, counts
from eval.experiments.over_seeds import cells_csv, seeds_csv
from eval.experiments.pointing import arm_reach_m, person_for, person_scale, pointing_observation
from eval.experiments.presets import get_preset
from eval.experiments.robots import ik_label
from eval.experiments.table1 import row_label
from eval.io import write_json, write_text
from eval.report import figures
from eval.report.page import render
from eval.report.pointing_page import pointing_figures
from eval.report.tables import table1_markdown
from nao_kin.files import package_version

if TYPE_CHECKING:
    from eval.experiments.reproduce import ReproduceConfig

#: The write phase's stages, in order (progress), before the manifest and the move.
WRITE_STAGES = ("drawing the figures", "writing the tables and summary.json",
                "writing the report page")


def versions() -> dict[str, str]:
    """Versions of the packages that made the numbers."""
    out = {"python": platform.python_version(), "nao-pointing": package_version()}
    for dist in ("numpy", "scipy", "numba", "pin", "matplotlib", "pyarrow"):
        try:
            out[dist] = importlib.metadata.version(dist)
        except importlib.metadata.PackageNotFoundError:
            out[dist] = "not installed"
    return out


def draw_figures(cfg: ReproduceConfig, body, results: list, cells: list, out: Path
             ) -> dict[str, str]:
    """Draw the figures: the first seed's lattices and trajectory; Table 1 over seeds."""
    first = results[0]
    full = max(cfg.fractions)
    figs = {**{f"lattice_{m.label}": f"fig_lattice_{m.label}.png" for m in cfg.maps},
            "trajectory": "fig_pointing_trajectory.png", "errors": "fig_errors.png",
            "table1": "fig_table1_seeds.png"}
    for m in cfg.maps:
        figures.lattice_figure(first.models[(m, full)], first.train_X,
                               out / figs[f"lattice_{m.label}"],
                               f"{m.label} input map over {body.name}'s training marker "
                               f"positions (seed {first.seed})")
    figures.trajectory_figure(first.pointing, out / figs["trajectory"])
    figs.update(pointing_figures(first.pointing, out))
    pooled = {row_label(c): np.concatenate([r.rows[k].errors.reach_mm for r in results])
              for k, c in enumerate(cells)}
    figures.errors_figure(pooled, out / figs["errors"], len(results))
    figures.table1_figure(cells, out / figs["table1"])
    return figs


def write_report(cfg: ReproduceConfig, body, results: list, cells: list, claims: list,
                 out: Path, stage: Callable[[str], None] | None = None) -> tuple[dict, dict]:
    """Write the report's files into ``out``; the figures' names and summary.json's content.

    ``stage`` is called with the name of each of the :data:`WRITE_STAGES`
    stages as it starts (progress).
    """
    stage = stage or (lambda name: None)
    first = results[0]
    per_seed = [r.rows for r in results]
    stage(WRITE_STAGES[0])
    figs = draw_figures(cfg, body, results, cells, out)
    point_summary = {"seed": first.seed, **first.pointing.summary()}
    meta = {
        "seeds": list(cfg.seeds),
        "child_seeds": {str(r.seed): r.child_seeds for r in results},
        "config": cfg.to_dict(),
        "versions": versions(),
        "sessions": {str(r.seed): r.sessions for r in results},
        "body": body_summary(body, cfg),
        "unstated": paper.unstated(body, cfg.training, cfg.person,
                                   get_preset(cfg.preset)),
        "rules": asdict(RULES),
        "preset": get_preset(cfg.preset).to_dict(),
    }
    summary = {
        **meta,
        "claims": [c.to_dict() for c in claims],
        "claim_counts": counts(claims),
        "table1": [c.to_json() for c in cells],
        "table1_seeds": [{"seed": r.seed, **row.to_record()}
                         for r in results for row in r.rows],
        "pointing": point_summary,
        "pointing_seeds": [pointing_brief(r) for r in results],
        "figures": figs,
    }
    stage(WRITE_STAGES[1])
    write_text(out / "table1.csv", cells_csv(cells))
    write_text(out / "table1_seeds.csv", seeds_csv(list(cfg.seeds), per_seed))
    write_text(out / "table1.md", table1_markdown(cells))
    first.pointing.write_csv(out / "pointing.csv")
    write_json(out / "summary.json", summary)
    stage(WRITE_STAGES[2])
    write_text(out / "README.md", render(cells, claims, point_summary, figs,
                                         {**meta, "presets": presets_compared()},
                                         cfg.command()))
    return figs, summary


def presets_compared() -> dict:
    """``default`` and ``paper-fit`` as :meth:`Preset.to_dict` (the page's "Two presets").

    An unusable fit file gives ``{"error": message}`` for ``paper-fit``.
    """
    try:
        fit = get_preset("paper-fit").to_dict()
    except EvalInputError as exc:
        fit = {"error": str(exc)}
    return {"default": get_preset("default").to_dict(), "paper-fit": fit}


def pointing_brief(result) -> dict:
    """A seed's pointing experiment in brief: frames, detections, its t-test, its means."""
    s = result.pointing.summary()
    return {"seed": result.seed, "n_frames": s["n_frames"], "n_detected": s["n_detected"],
            "n_within_reach": s["n_within_reach"], "ttest": s["ttest"],
            "means": result.pointing_means}


def body_summary(body, cfg: ReproduceConfig) -> dict:
    """What summary.json says of the body: its name, its IK, its reach, the person's motion.

    ``person`` is the motion the experiment ran (:func:`person_for`), the
    config's ``person`` scaled by ``person_scale``, and ``object`` the tag's
    side and the detector's farthest depth (:func:`pointing_observation`).
    """
    person = person_for(body, cfg.person)
    camera = pointing_observation(body)
    return {"robot": body.name, "baseline": ik_label(body), "arm_reach_m": arm_reach_m(body),
            "person_scale": person_scale(body), "person": person.to_dict(),
            "object": {"marker_side_m": camera.marker_side_m,
                       "depth_max_m": camera.depth_max_m}}

__all__ = ["WRITE_STAGES", "body_summary", "draw_figures", "pointing_brief", "presets_compared",
           "versions", "write_report"]
