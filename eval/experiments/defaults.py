"""The experiments' names and defaults as plain values (no numpy), for help texts.

The command line prints these before any experiment is imported; the modules
they describe read them (:data:`GROWTH_FROM`, the fit's seeds) or are checked
against them (tests/eval/test_startup.py). The paper's protocol itself is
:mod:`eval.experiments.paper` (light too), the seeds :mod:`eval.experiments.seeds`.
"""

from som.size import MapSize

#: The presets (:func:`eval.experiments.presets.preset_names`), the default first.
PRESETS = ("default", "paper-fit", "detector-calibrated")
#: The preset of a run that names none: the configs' own defaults.
DEFAULT_PRESET = PRESETS[0]
#: The smallest map the study grows from, and its one seed (:mod:`eval.experiments.study`).
GROWTH_FROM = MapSize(5, 5)
STUDY_SEED = 0
#: The settings the paper-fit grid varies (:data:`eval.experiments.paper_fit.FIT_GRID`).
FIT_SETTINGS = ("max_speed_rad_s", "workspace_scale", "sigma_end")
#: The seeds the fit is chosen on, and the distinct seeds it is judged on.
FIT_SEEDS = tuple(range(100, 105))
JUDGE_SEEDS = tuple(range(10))
#: The sensitivity axes of Table 1 (:func:`eval.experiments.sensitivity.axis_names`), then
#: those of the pointing experiment (:data:`eval.experiments.sensitivity_pointing.PERSON_AXES`).
TABLE1_AXES = ("speed", "accel", "workspace", "lr_end", "sigma_end", "noise", "outliers",
               "standardize", "schedule", "activation", "hebbian_rule")
POINTING_AXES = ("person_radius",)
#: How the pointing experiment's arm reaches its postures (:mod:`eval.experiments.arm_motion`),
#: and the default: ``instant`` (the realism study's reasons: docs/realism.md, "Defaults").
ARM_MOTIONS = ("instant", "follow")
DEFAULT_ARM_MOTION = ARM_MOTIONS[0]

__all__ = ["ARM_MOTIONS", "DEFAULT_ARM_MOTION", "DEFAULT_PRESET", "FIT_SEEDS", "FIT_SETTINGS",
           "GROWTH_FROM", "JUDGE_SEEDS", "POINTING_AXES", "PRESETS", "STUDY_SEED", "TABLE1_AXES"]
