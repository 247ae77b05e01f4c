"""Babbling's names and defaults as plain values (no numpy), for help texts.

The command line prints these before any of :mod:`babbling` is imported; the
configs and the strategy registry they describe read them or are checked
against them (tests/eval/test_startup.py).
"""

#: The strategies of :mod:`babbling.strategies`, sorted: ``--strategy``'s choices.
STRATEGIES = ("random_targets", "random_walk", "uniform")
#: The paper's strategy: random targets in joint space (:class:`babbling.strategies.RandomTargets`).
PAPER_STRATEGY = "random_targets"
#: The pointing experiment's object motion (:class:`babbling.person.PersonConfig`): the paper's
#: "approximately 2.5 minutes", s, logged at t(1400), i.e. 1,400 frames.
PERSON_DURATION_S = 150.0
PERSON_FRAMES = 1400
#: The observers that can watch a session (``ObservationConfig.observer``): the
#: statistical model, or frames rendered and read by OpenCV's ArUco detector.
OBSERVERS = ("model", "rendered")
#: The marker corners' pixel noise, px (:attr:`babbling.config.ObservationConfig.corner_noise_px`).
CORNER_NOISE_PX = 0.3

__all__ = ["CORNER_NOISE_PX", "OBSERVERS", "PAPER_STRATEGY", "PERSON_DURATION_S", "PERSON_FRAMES",
           "STRATEGIES"]
