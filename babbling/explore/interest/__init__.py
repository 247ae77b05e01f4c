"""The interest models of the exploration loop, registered by name on import.

``random_motor`` (:mod:`.random_motor`), ``random_goal`` (:mod:`.random_goal`),
``learning_progress`` (:mod:`.learning_progress`, SAGG-RIAC-like),
``discretized_progress`` (:mod:`.discretized_progress`, its fixed-grid
variant) and ``gmm_progress`` (:mod:`.gmm_progress`, Explauto's GMM
competence progress); :func:`babbling.explore.protocols.make_interest` builds them.
"""

from babbling.explore.interest import (
    discretized_progress,
    gmm_progress,
    learning_progress,
    random_goal,
    random_motor,
)

__all__ = ["discretized_progress", "gmm_progress", "learning_progress", "random_goal",
           "random_motor"]
