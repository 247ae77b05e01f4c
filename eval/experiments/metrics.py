"""The experiments' measures: Table 1's quantization error, the reach error, the pointing angle.

Every measure compares a model's answer with the target *the model was
given* (the camera's estimate of the marker), as the paper does ("the 3-D
position of the marker was taken as ground truth"). The reached point is the
marker on the hand, run through forward kinematics at the predicted posture:
the babbling taught the maps where the marker goes (``babbling``'s X), so the
marker is the point they learn to place, and it is the point the IK is
asked to place too.

- ``quantization_mm``: distance from the target to the weights of its
  winning input-map unit (the paper's Table 1 protocol, Sec. 4.1);
  undefined for the IK, which has no map.
- ``reach_mm``: distance from the target to the marker at the predicted
  posture (what the robot would really do; the paper never measured it).
- ``pointing_deg``: angle at the shoulder between the rays to the reached
  marker and to the target.

Every function takes the body (:class:`nao_kin.body.Body`: ``NaoModel.load()``
or ``nao_kin.get_body(name)``) whose arm the postures move; the judged point
is the body's tracked frame (``body.marker_frame``) unless ``frame`` names
another arm frame, and the IK is the body's (:func:`nao_kin.solve_ik`: the
Nao's closed form, a numerical solve for the other bodies).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from eval.experiments.stats import Summary
from nao_kin import pointing_angle_deg, solve_ik
from nao_kin.body import Body
from nao_kin.nao_names import MARKER_FRAME

#: The Nao's tracked frame (``body.marker_frame`` of the Nao), for callers that name it;
#: the functions here judge ``body.marker_frame`` of the body they get when ``frame`` is None.
REACH_FRAME = MARKER_FRAME
METRICS = ("quantization_mm", "reach_mm", "pointing_deg")
#: The IK baseline's name in tables, files and figures.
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
    body: Body, q_arm: np.ndarray, p_target: np.ndarray, frame: str | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Reached point, reach error and pointing angle of postures against targets.

    Parameters
    ----------
    body : nao_kin.body.Body
        The body whose arm the postures move.
    q_arm : ndarray, shape (n, n_arm), rad
        Predicted postures in ``body.arm_joints`` order (clamped to the limits
        if a readout strays outside).
    p_target : ndarray, shape (n, 3), m
        Targets, the body's base frame.
    frame : str, optional
        The point judged: the body's tracked frame (``body.marker_frame``) by default.

    Returns
    -------
    p_reached : ndarray, shape (n, 3), m
    reach_mm : ndarray, shape (n,)
    pointing_deg : ndarray, shape (n,)
    """
    frame = body.marker_frame if frame is None else frame
    q = body.check_arm(q_arm, clip=True)
    p_reached = body.chain(frame).positions(q)
    reach_mm = 1000.0 * np.linalg.norm(p_reached - p_target, axis=-1)
    angle = pointing_angle_deg(body, q, p_target, frame=frame)
    return p_reached, reach_mm, angle


def model_errors(body: Body, model, X: np.ndarray, frame: str | None = None) -> Errors:
    """Errors of a trained :class:`som.HebbianAssociation` on targets ``X`` (n, 3) m.

    ``model`` maps ``body``'s marker positions to its arm postures (trained
    on a dataset of ``body``); ``frame`` as in :func:`reach_errors`.
    """
    q = model.predict(X)
    _, reach_mm, angle = reach_errors(body, q, X, frame)
    return Errors(
        reach_mm=reach_mm,
        pointing_deg=angle,
        quantization_mm=1000.0 * model.input_distance(X),
    )


def ik_errors(
    body: Body, X: np.ndarray, frame: str | None = None
) -> tuple[Errors, np.ndarray]:
    """Errors of the body's IK on targets ``X`` (n, 3) m, and its status per target.

    The IK is :func:`nao_kin.solve_ik` (analytic for the Nao, numerical for
    the other bodies), asked to place ``frame`` (``body.marker_frame`` by default).
    """
    frame = body.marker_frame if frame is None else frame
    result = solve_ik(body, X, frame=frame)
    _, reach_mm, angle = reach_errors(body, result.q, X, frame)
    return Errors(reach_mm=reach_mm, pointing_deg=angle), result.status
