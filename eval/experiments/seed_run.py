"""The seeds of ``nao-pointing reproduce`` and one seed's run: sessions, Table 1, pointing.

:func:`parse_seeds` reads the seeds (``"0-9"``, ``"0,3,5"``, ``"7"``),
:func:`seeds_text` writes them back (both kept in :mod:`eval.experiments.seeds`,
which the command line's help reads without importing numpy).

:func:`run_seed` is what each worker of the run over seeds executes
(:func:`eval.experiments.reproduce.reproduce`, joblib's loky processes): it
takes the configuration and the seed as plain values, resolves the body by
its registry name in its own process, and returns plain results. The seed's
child seeds are derived exactly as the single-seed run always derived them
(:func:`~eval.experiments.training.child_seeds`: training session, test
session, models, pointing experiment), plus a fifth for the random control
(the first four do not depend on it), so every seed's results are those of
a run on that seed alone, whichever process ran it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from babbling import babble
from eval.experiments.pointing import PointingResult, run_pointing
from eval.experiments.presets import get_preset
from eval.experiments.seeds import DEFAULT_SEEDS, parse_seeds, seeds_text
from eval.experiments.stats import Summary
from eval.experiments.table1 import Table1Row, run_table1
from eval.experiments.training import child_seeds
from nao_kin.bodies import get_body

#: The child seeds of a seed, in the order :func:`child_seeds` derives them.
CHILD_SEEDS = ("train", "test", "models", "pointing", "control")


@dataclass(frozen=True)
class SeedResult:
    """What one seed produced.

    Attributes
    ----------
    seed : int
    child_seeds : dict of str -> int
        By :data:`CHILD_SEEDS`.
    sessions : dict
        ``train`` and ``test``: minutes, frames, detections, detection rate.
    rows : list of Table1Row
        The seed's Table 1 (the random control included).
    pointing : PointingResult
    pointing_means : dict
        Per model tag (the two maps'), per measure of
        :data:`eval.experiments.claims.MEASURES`, the mean over the detected
        frames: ``reach_mm`` the reached marker against the observed object
        (the experiment's error), ``pointing_deg`` its angle, and
        ``quantization_mm`` the distance from the observed object to its
        winning input unit's weights (Table 1's reading).
    models : dict
        ``(som.MapSize, fraction) -> HebbianAssociation``; empty unless kept.
    train_X : ndarray, shape (n, 3), m, or None
        The training session's marker positions (for the lattice figures), if kept.
    """

    seed: int
    child_seeds: dict
    sessions: dict
    rows: list[Table1Row]
    pointing: PointingResult
    pointing_means: dict
    models: dict = field(default_factory=dict, repr=False)
    train_X: np.ndarray | None = field(default=None, repr=False)


def _session(data, minutes: float) -> dict:
    return {"minutes": minutes, "n_frames": data.n_frames, "n_detections": data.n_detections,
            "detection_rate": data.detection_rate}


def run_seed(config, seed: int, keep: bool = False,
             on_stage: Callable[[str], None] | None = None) -> SeedResult:
    """Run one seed of the reproduction (no files).

    Parameters
    ----------
    config : eval.experiments.reproduce.ReproduceConfig
        Everything but the seed (its ``seeds`` are not read); its ``preset``
        gives the sessions' strategy and config, its ``training`` the models'.
    seed : int
    keep : bool
        Keep the models and the training positions (for the figures).
    on_stage : callable, optional
        Called with the name of each stage as it starts (progress), as many
        times as :func:`seed_stages` says: the two sessions, each model, the
        IK's test, the pointing experiment.
    """
    seeds = dict(zip(CHILD_SEEDS, child_seeds(seed, len(CHILD_SEEDS)), strict=True))
    body = get_body(config.robot)
    preset = get_preset(config.preset)
    stage = on_stage or (lambda name: None)
    names = iter(stage_names(config, seed))
    sessions = []
    for which, minutes in (("train", config.train_minutes), ("test", config.test_minutes)):
        stage(next(names))
        sessions.append(babble(minutes, seed=seeds[which], body=body,
                               strategy=preset.strategy(body), config=preset.babbling_config()))
    train, test = sessions
    stage(next(names))
    rows, models = run_table1(body, train, test, maps=config.maps, fractions=config.fractions,
                              seed=seeds["models"], training=config.training,
                              control_seed=seeds["control"],
                              on_step=lambda done: stage(next(names)))
    full = max(config.fractions)
    large, small = models[(config.maps[-1], full)], models[(config.maps[0], full)]
    pointing = run_pointing(body, large, small, person=config.person, seed=seeds["pointing"],
                            arm_motion=config.arm_motion)
    return SeedResult(seed, seeds, {"train": _session(train, config.train_minutes),
                                    "test": _session(test, config.test_minutes)},
                      rows, pointing, pointing_means(pointing, {pointing.maps[0]: large,
                                                                pointing.maps[1]: small}),
                      models if keep else {}, train.X if keep else None)


def stage_names(config, seed: int) -> list[str]:
    """The names :func:`run_seed` reports for ``seed``, in order (see its ``on_stage``)."""
    models = [f"seed {seed}: training {m.label} on {f:.0%}" for m in config.maps
              for f in config.fractions]
    return [f"seed {seed}: babbling the training session ({config.train_minutes:g} min)",
            f"seed {seed}: babbling the test session ({config.test_minutes:g} min)", *models,
            f"seed {seed}: testing the IK", f"seed {seed}: pointing experiment"]


def seed_stages(config) -> int:
    """How many stages :func:`run_seed` reports for one seed of ``config``."""
    return len(stage_names(config, 0))


def pointing_means(result: PointingResult, models: dict) -> dict:
    """Per map tag and measure, the mean over the detected frames (see :class:`SeedResult`)."""
    d = result.detected
    seen = result.target_obs_m[d]
    out = {}
    for tag, model in models.items():
        track = result.tracks[tag]
        out[tag] = {"quantization_mm": Summary.of(1000.0 * model.input_distance(seen)).mean,
                    "reach_mm": Summary.of(track.error_mm[d]).mean,
                    "pointing_deg": Summary.of(track.pointing_deg[d]).mean}
    return out


__all__ = ["CHILD_SEEDS", "DEFAULT_SEEDS", "SeedResult", "parse_seeds", "pointing_means",
           "run_seed", "seed_stages", "seeds_text", "stage_names"]
