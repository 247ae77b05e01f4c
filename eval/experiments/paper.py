"""The paper's protocol and results, written down once, and the one session length beside them.

Everything here but :data:`SHORT_TEST_MINUTES` comes from the paper: the
lengths of its two babbling sessions, its map sizes and training fractions,
its Table 1 and its pointing experiment. The training settings (iterations,
learning rates, spreads, the Hebbian rate) are :data:`som.PAPER_TRAINING`;
the camera's noise and detection figures are :mod:`babbling`'s configs.
Sizes not listed here are "not in the paper". Light: importing this module
imports no numpy (the command line's help prints its values).
"""

from __future__ import annotations

import inspect

from babbling.defaults import PAPER_STRATEGY
from som.size import MapSize

#: Babbling for training and for the test, minutes (the paper: about 40 and 30).
TRAIN_MINUTES = 40.0
TEST_MINUTES = 30.0
#: Not the paper's: the test session of the comparisons beyond it (sweeps, the study, other
#: bodies), minutes; 10 min gives about 17,000 targets, and the paper's 30 triples the
#: evaluation cost for little gain in precision.
SHORT_TEST_MINUTES = 10.0
#: The paper's babbling: random targets in joint space (:class:`babbling.strategies.RandomTargets`).
STRATEGY = PAPER_STRATEGY

#: Table 1 (mm, mean and SD), by map size and share of the training session.
TABLE1: dict[tuple[MapSize, float], tuple[float, float]] = {
    (MapSize(5, 5), 0.01): (46.00, 37.75),
    (MapSize(5, 5), 0.1): (29.82, 18.15),
    (MapSize(5, 5), 1.0): (29.11, 14.99),
    (MapSize(15, 15), 0.01): (39.45, 38.23),
    (MapSize(15, 15), 0.1): (17.82, 15.78),
    (MapSize(15, 15), 1.0): (14.18, 8.30),
}
#: The map sizes of Table 1, smallest first.
MAP_SIZES: tuple[MapSize, ...] = tuple(sorted({size for size, _ in TABLE1}))
#: The shares of the training session of Table 1, in increasing order.
FRACTIONS: tuple[float, ...] = tuple(sorted({fraction for _, fraction in TABLE1}))

#: The pointing experiment: precision error (mm, mean and SD) by map size.
POINTING: dict[MapSize, tuple[float, float]] = {
    MapSize(5, 5): (99.93, 32.10),
    MapSize(15, 15): (80.32, 33.41),
}
#: Its paired t-test between the two map sizes: t and degrees of freedom.
POINTING_TTEST = {"t": 76.47, "df": 1400}



def _deg(joints, values) -> str:
    import numpy as np

    return ", ".join(f"{name} {np.degrees(lo):.0f} to {np.degrees(hi):.0f}"
                     for name, (lo, hi) in zip(joints, values, strict=True)) + " deg"


def unstated(body, training=None, person=None,
             preset=None) -> list[dict]:
    """The settings the paper leaves unstated, with our defaults, read from the configs.

    Each is a dict: ``parameter`` (what it is), ``value`` (ours, as text with
    its unit) and ``source`` (where the default is written). ``nao-pointing
    sensitivity`` (docs/sensitivity.md) measures how they move Table 1.

    Parameters
    ----------
    body : nao_kin.body.Body
        Whose babbling ranges are listed.
    training : som.TrainingConfig, optional
        Default :data:`som.PAPER_TRAINING`.
    person : babbling.person.PersonConfig, optional
        The pointing experiment's object motion (default: its defaults).
    preset : eval.experiments.presets.Preset, optional
        Whose babbling strategy and marker noise ran (default: the configs'
        defaults); a value it changes names the preset as its source.
    """
    from babbling import BabblingConfig
    from babbling.person import PersonConfig
    from babbling.strategies import RandomTargets
    from som import PAPER_TRAINING, HebbianAssociation

    training = PAPER_TRAINING if training is None else training
    strategy = RandomTargets() if preset is None else preset.strategy(body)
    obs = (BabblingConfig() if preset is None else preset.babbling_config()).observation
    ranges = body.babbling_ranges_rad if strategy.ranges_rad is None else strategy.ranges_rad
    person = PersonConfig() if person is None else person
    accel = strategy.max_accel_rad_s2
    standardize = inspect.signature(HebbianAssociation).parameters["standardize"].default
    rows = [
        ("babbling joint speed limit", f"{strategy.max_speed_rad_s} rad/s",
         "babbling.strategies.RandomTargets.max_speed_rad_s"),
        ("babbling joint acceleration limit", "none" if accel is None else f"{accel} rad/s²",
         "babbling.strategies.RandomTargets.max_accel_rad_s2"),
        ("babbling joint ranges", _deg(body.arm_joints, ranges),
         f"get_body({body.name!r}).babbling_ranges_rad" if strategy.ranges_rad is None else
         f"get_body({body.name!r}).babbling_ranges_rad scaled by workspace_scale"),
        ("SOM end learning rate", f"{training.learning_rate_end:g}",
         "som.PAPER_TRAINING.learning_rate_end"),
        ("SOM end sigma", f"{training.sigma_end:g}", "som.PAPER_TRAINING.sigma_end"),
        ("annealing start (share of the iterations)", f"{training.anneal_start:g}",
         "som.PAPER_TRAINING.anneal_start"),
        ("input standardisation before the winner search", "on" if standardize else "off",
         f"som.HebbianAssociation(standardize={standardize})"),
        ("marker corner noise", f"{obs.corner_noise_px:g} px",
         "babbling.ObservationConfig.corner_noise_px"),
        ("detection dropout (base rate per frame)", f"{obs.dropout_base:g}",
         "babbling.ObservationConfig.dropout_base"),
        ("the object's distance from the shoulder (pointing experiment)",
         f"{person.radius_m[0]:g}-{person.radius_m[1]:g} m",
         "babbling.person.PersonConfig.radius_m"),
    ]
    if preset is not None and preset.name != "default":
        rows = [(p, v, f"{s} (preset {preset.name!r})") for p, v, s in rows]
    return [{"parameter": p, "value": v, "source": s} for p, v, s in rows]


__all__ = ["FRACTIONS", "MAP_SIZES", "POINTING", "POINTING_TTEST", "SHORT_TEST_MINUTES",
           "STRATEGY", "TABLE1", "TEST_MINUTES", "TRAIN_MINUTES", "unstated"]
