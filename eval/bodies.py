"""Evaluation on another robot's arm: the maps and readouts against a numerical IK.

:func:`body_comparison` babbles a training and a test session on an
:class:`nao_kin.bodies.ArmBody` (:func:`babbling.bodies.babble_body`), trains
a pair, and measures the reach error (distance from the target to the end
frame at the predicted posture) of the readouts of :mod:`eval.readouts` and of
the numerical IK baseline (:meth:`~nao_kin.bodies.ArmBody.solve_ik`; the
Nao's analytic IK does not carry over to other arms).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from babbling.bodies import babble_body

from eval.readouts import LocalLinearReadout, readout_postures
from eval.stats import Summary
from eval.training import child_seeds, train_pair
from nao_kin.bodies import ArmBody

BODY_READOUTS = ("winner", "body", "local_linear")
IK_LABEL = "numerical IK"


@dataclass(frozen=True)
class BodyResult:
    """Reach errors on one body.

    Attributes
    ----------
    body : str
    map_size : str
    n_train, n_test : int
        Detections in the sessions.
    n_voxels : int
        Occupied 1 cm voxels of the training detections.
    reach_mm : dict
        Readout name (and :data:`IK_LABEL`) -> per-target errors (mm). The IK
        runs on the first ``n_ik`` test targets.
    """

    body: str
    map_size: str
    n_train: int
    n_test: int
    n_voxels: int
    reach_mm: dict

    def summaries(self) -> dict[str, Summary]:
        """Mean, SD and n of each method's reach error."""
        return {k: Summary.of(v) for k, v in self.reach_mm.items()}


def body_comparison(
    body: ArmBody, *, train_minutes: float = 40.0, test_minutes: float = 10.0,
    size: int = 15, n_iterations: int = 20000, seed: int = 0, n_test: int = 5000,
    n_ik: int = 200,
) -> BodyResult:
    """Babble, train and measure each readout and the numerical IK on ``body``.

    Parameters
    ----------
    body : ArmBody
    train_minutes, test_minutes : float
    size : int
        Both maps are ``size x size``.
    n_iterations : int
    seed : int
        One seed for the sessions and the maps.
    n_test : int
        Test targets used (the first of the test session's detections).
    n_ik : int
        Test targets given to the (slow, per-target) IK baseline.

    Returns
    -------
    BodyResult
    """
    s_train, s_test, s_map = child_seeds(seed, 3)
    train = babble_body(body, train_minutes, s_train)
    X_test = babble_body(body, test_minutes, s_test).X[:n_test]
    model = train_pair(train.X, train.Y, size, size, seed=s_map, n_iterations=n_iterations)

    def forward(q):
        return body.positions(q, clip=True)

    llm = LocalLinearReadout().fit(model, train.X, train.Y)
    reach = {}
    for name in BODY_READOUTS:
        q = readout_postures(model, X_test, name, forward=forward, local_linear=llm)
        reach[name] = 1000.0 * np.linalg.norm(forward(q) - X_test, axis=1)
    q_ik, _ = body.solve_ik(X_test[:n_ik], seed=seed)
    reach[IK_LABEL] = 1000.0 * np.linalg.norm(forward(q_ik) - X_test[:n_ik], axis=1)
    return BodyResult(body.name, f"{size}x{size}", int(train.X.shape[0]), int(X_test.shape[0]),
                      train.n_voxels(), reach)





def run_babble(args) -> int:
    """``nao-pointing babble --robot NAME``: babble on a built-in body and print a summary.

    Raises
    ------
    EvalInputError
        With ``--out``: the dataset files name the Nao's joints.
    """
    import time

    from eval.errors import EvalInputError
    from nao_kin.bodies import load_body

    if args.out:
        raise EvalInputError(f"--out is not supported with --robot {args.robot}: the Parquet "
                             "schema names the Nao's joints")
    t0 = time.perf_counter()
    session = babble_body(load_body(args.robot), args.minutes, args.seed)
    lo, hi = np.nanmin(session.X, axis=0), np.nanmax(session.X, axis=0)
    lines = [
        f"babbling session  robot {args.robot}, random walk, {args.minutes:g} min, "
        f"seed {args.seed}",
        f"frames            {session.n_frames:,} at {session.frame_rate_hz:g} Hz",
        f"detections        {session.X.shape[0]:,}",
        f"detection rate    {100 * session.detection_rate:.1f} %",
    ]
    for axis, a, b in zip("xyz", lo, hi, strict=True):
        label = "workspace (mm)    " if axis == "x" else " " * 18
        lines.append(f"{label}{axis} {1000 * a:7.1f} .. {1000 * b:7.1f}")
    lines.append(f"occupied voxels   {session.n_voxels():,} of 1 cm")
    lines.append(f"generated in      {time.perf_counter() - t0:.2f} s")
    print("\n".join(lines))
    return 0
__all__ = ["BODY_READOUTS", "IK_LABEL", "BodyResult", "body_comparison", "run_babble"]
