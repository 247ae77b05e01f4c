"""The compiled kernels of a seed, compiled (or loaded) ahead of the seeds, in parts.

On an empty numba cache a seed spends most of its time compiling, and two
processes starting their first seeds at once would compile the same kernels
twice. So the run over seeds (:func:`eval.experiments.reproduce.run_seeds`)
first hands out the :data:`PARTS` of a seed's kernels, one part per free
process: each part calls its kernels through the job's own code path on a
tiny input, so that they compile with the very types of the real run, into
the shared on-disk cache; the seeds then load them from there. On a filled
cache a part costs what its kernels' loading would have cost the process's
first seed anyway (plus milliseconds of tiny computing).

The parts, slowest first on an empty cache:

- ``"ik"``: the body's IK on a few targets, within and beyond reach, one
  batch and one tracked sequence, and the reach errors it is judged by;
- ``"pointing"``: the Nao's search for the farthest ray point off the outer
  sphere (:func:`nao_kin.ik.analytic.load_kernels`), a kernel of its own that
  the pointing experiment needs (nothing for a body with a numerical IK);
- ``"babbling"``: a few seconds of a babbling session (forward kinematics,
  limit checks, head tracking and the marker detector);
- ``"training"``: a small pair of maps trained and evaluated.

Nothing here changes a result: every kernel is deterministic whoever
compiled it (fast-math is off, or, for the forward kinematics, the same code
either way), and no random state is shared with the seeds.
"""

from __future__ import annotations

import numpy as np

#: The parts of a seed's kernels, slowest first to compile (names of :func:`warm_up`).
PARTS = ("ik", "pointing", "babbling", "training")
#: The babbling part's session, minutes.
BABBLING_MINUTES = 0.1
#: The training part's maps and iterations.
TRAINING_MAP = "2x2"
TRAINING_ITERATIONS = 20


def _ik_targets(body) -> np.ndarray:
    """Targets (6, 3) m around the shoulder: three within the arm's reach, three beyond."""
    from eval.experiments.pointing import arm_reach_m

    directions = np.array([[1.0, 0.0, 0.0], [0.7, -0.5, 0.2], [0.6, -0.3, -0.5]])
    directions /= np.linalg.norm(directions, axis=1, keepdims=True)
    scale = np.array([0.6, 0.7, 0.8, 1.5, 1.6, 1.7])[:, None] * arm_reach_m(body)
    return np.ascontiguousarray(body.shoulder_position + scale * np.vstack([directions] * 2))


def _warm_ik(config) -> None:
    from eval.experiments.metrics import ik_errors, reach_errors
    from eval.experiments.pointing import _ik_postures
    from nao_kin.bodies import get_body

    body = get_body(config.robot)
    targets = _ik_targets(body)
    detected = np.arange(len(targets)) % 3 != 2
    q, _ = _ik_postures(body, targets, targets, detected, body.marker_frame)
    ik_errors(body, targets, frame=body.marker_frame)
    reach_errors(body, np.ascontiguousarray(q), targets[detected], body.marker_frame)


def _warm_pointing(config) -> None:
    from nao_kin.bodies import get_body

    body = get_body(config.robot)
    if body.ik_closed_form:
        from nao_kin.ik.analytic import load_kernels

        load_kernels(body, body.marker_frame)


def _warm_babbling(config) -> None:
    from babbling import babble
    from eval.experiments.presets import get_preset
    from nao_kin.bodies import get_body

    body = get_body(config.robot)
    preset = get_preset(config.preset)
    babble(BABBLING_MINUTES, seed=0, body=body, strategy=preset.strategy(body),
           config=preset.babbling_config())


def _warm_training(config) -> None:
    from eval.experiments.metrics import model_errors
    from eval.experiments.presets import get_preset
    from eval.experiments.training import train_pair
    from nao_kin.bodies import get_body

    body = get_body(config.robot)
    rng = np.random.default_rng(0)
    lower, upper = body.arm_lower, body.arm_upper
    Y = lower + (upper - lower) * rng.uniform(0.25, 0.75, (16, body.n_arm))
    X = body.marker_position(Y)
    model = train_pair(X, Y, TRAINING_MAP, seed=0,
                       training=get_preset(config.preset).training(TRAINING_ITERATIONS))
    model_errors(body, model, X, frame=body.marker_frame)


_PART_FUNCTIONS = {"ik": _warm_ik, "pointing": _warm_pointing, "babbling": _warm_babbling,
                   "training": _warm_training}


def warm_up(part: str, config) -> str:
    """Compile (or load) one part of a seed's kernels for ``config``; returns ``part``.

    Parameters
    ----------
    part : str
        One of :data:`PARTS`.
    config : eval.experiments.reproduce.ReproduceConfig
        Its body, preset and training settings give the kernels' argument types.
    """
    _PART_FUNCTIONS[part](config)
    return part


__all__ = ["PARTS", "warm_up"]
