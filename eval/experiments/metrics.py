"""The experiments' measures: Table 1's quantization error, the reach error, the pointing angle.

Every measure compares a model's answer with the target *the model was
given* (the camera's estimate of the marker), as the paper does ("the 3-D
position of the marker was taken as ground truth"). The reached point is the
marker on the hand, run through forward kinematics at the predicted posture:
the babbling taught the maps where the marker goes (``babbling``'s X), so the
marker is the point they learn to place, and it is the point the analytic IK
is asked to place too.

- ``quantization_mm``: distance from the target to the weights of its
  winning input-map unit (the paper's Table 1 protocol, Sec. 4.1);
  undefined for the IK, which has no map.
- ``reach_mm``: distance from the target to the marker at the predicted
  posture (what the robot would really do; the paper never measured it).
- ``pointing_deg``: angle at the shoulder between the rays to the reached
  marker and to the target.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from eval.experiments.stats import Summary
from nao_kin import NaoModel, pointing_angle_deg, solve_ik

#: The frame whose position the models learn and are judged on.
REACH_FRAME = "LMarker"
METRICS = ("quantization_mm", "reach_mm", "pointing_deg")
#: The analytic IK baseline's name in tables, files and figures.
IK_LABEL = "ik"


@dataclass(frozen=True)
class Errors:
    """Per-target errors of one model, shape (n,) each.

    ``quantization_mm`` is None for a model without an input map (the IK).
    """

    reach_mm: np.ndarray
    pointing_deg: np.ndarray
    quantization_mm: np.ndarray | None = None

    def summaries(self, mask: np.ndarray | None = None) -> dict[str, Summary | None]:
        """Mean, SD and n of each metric, over ``mask`` (boolean, (n,)) if given."""
        sel = slice(None) if mask is None else np.asarray(mask, dtype=bool)
        out: dict[str, Summary | None] = {}
        for name in METRICS:
            values = getattr(self, name)
            out[name] = None if values is None else Summary.of(values[sel])
        return out


def reach_errors(
    nao: NaoModel, q_arm: np.ndarray, p_target: np.ndarray, frame: str = REACH_FRAME
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Reached point, reach error and pointing angle of postures against targets.

    Parameters
    ----------
    nao : NaoModel
    q_arm : ndarray, shape (n, 4), rad
        Predicted postures (clamped to the limits if a readout strays outside).
    p_target : ndarray, shape (n, 3), m
        Targets, torso frame.
    frame : str
        The point judged (the marker by default).

    Returns
    -------
    p_reached : ndarray, shape (n, 3), m
    reach_mm : ndarray, shape (n,)
    pointing_deg : ndarray, shape (n,)
    """
    q = nao.check_arm(q_arm, clip=True)
    p_reached = nao.chain(frame).positions(q)
    reach_mm = 1000.0 * np.linalg.norm(p_reached - p_target, axis=-1)
    angle = pointing_angle_deg(nao, q, p_target, frame=frame)
    return p_reached, reach_mm, angle


def model_errors(nao: NaoModel, model, X: np.ndarray, frame: str = REACH_FRAME) -> Errors:
    """Errors of a trained :class:`som.HebbianAssociation` on targets ``X`` (n, 3) m."""
    q = model.predict(X)
    _, reach_mm, angle = reach_errors(nao, q, X, frame)
    return Errors(
        reach_mm=reach_mm,
        pointing_deg=angle,
        quantization_mm=1000.0 * model.input_distance(X),
    )


def ik_errors(
    nao: NaoModel, X: np.ndarray, frame: str = REACH_FRAME
) -> tuple[Errors, np.ndarray]:
    """Errors of the analytic IK baseline on targets ``X`` (n, 3) m, and its status per target."""
    result = solve_ik(nao, X, frame=frame)
    _, reach_mm, angle = reach_errors(nao, result.q, X, frame)
    return Errors(reach_mm=reach_mm, pointing_deg=angle), result.status
