"""The Nao's head, bottom camera and left arm as a Pinocchio model, with batched kinematics."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import ClassVar

import numpy as np

from nao_kin._checks import as_array
from nao_kin.body import Body
from nao_kin.camera import PinholeCamera
from nao_kin.chain import SerialChain
from nao_kin.errors import URDFError
from nao_kin.gaze import GazeGeometry
from nao_kin.gaze import look_at as _look_at
from nao_kin.gaze.pitch_limits import NAO_V5, PitchLimits
from nao_kin.ik.analytic import REST_POSTURE
from nao_kin.ik.analytic import reachable as _reachable
from nao_kin.ik.analytic import solve_ik as _solve_ik
from nao_kin.loading import build_model, joint_limits
from nao_kin.nao_names import (
    ARM_JOINTS,
    ARM_POINT_FRAMES,
    BABBLING_RANGES_RAD,
    CAMERA_FRAME,
    HAND_FRAME,
    HEAD_JOINTS,
    MARKER_FRAME,
)
from nao_kin.paths import default_urdf_path


@dataclass(frozen=True, eq=False)
class NaoModel(Body):
    """The Nao V5 body: Pinocchio model plus batched closed-form kinematics.

    Build it with :meth:`load`. Postures ``q_arm`` are ``(..., 4)`` in
    :data:`ARM_JOINTS` order (LWristYaw is held at 0); head angles ``q_head``
    are ``(..., 2)`` [HeadYaw, HeadPitch]. All kinematics methods check their
    input (shape, finiteness, joint limits unless ``clip=True``), batch over
    leading axes and return float64 in the torso frame (x forward, y left,
    z up; metres). See :class:`~nao_kin.body.Body` for the attributes; the
    head limits are box limits: the real head's pitch range shrinks with
    |HeadYaw| (an anti-collision table) and this model does not apply it.
    :meth:`look_at` and :meth:`solve_ik` are closed forms.
    """

    _gaze: GazeGeometry = field(default=None, repr=False)
    ik_closed_form: ClassVar[bool] = True

    @property
    def rest_posture_rad(self) -> np.ndarray:
        """:data:`nao_kin.ik.analytic.REST_POSTURE`, the analytic IK's default preferred posture."""
        return REST_POSTURE

    @classmethod
    def load(cls, urdf_path: str | Path | None = None) -> NaoModel:
        """Load the model from a URDF (the project's ``nao_v5.urdf`` by default).

        Raises
        ------
        URDFError
            If the file does not exist, cannot be parsed, or lacks a joint or
            frame this model needs.
        """
        path = Path(urdf_path) if urdf_path is not None else default_urdf_path()
        model = build_model(path)
        for name in ARM_JOINTS + HEAD_JOINTS:
            if not model.existJointName(name):
                raise URDFError(f"URDF {str(path)!r} lacks joint {name!r}; the Nao model needs it")
        for name in (HAND_FRAME, MARKER_FRAME, CAMERA_FRAME):
            if not model.existFrame(name):
                raise URDFError(f"URDF {str(path)!r} lacks frame {name!r}; the Nao model needs it")

        arm_lower, arm_upper = joint_limits(model, ARM_JOINTS)
        head_lower, head_upper = joint_limits(model, HEAD_JOINTS)
        chains = {
            HAND_FRAME: SerialChain.from_model(model, ARM_JOINTS, HAND_FRAME),
            MARKER_FRAME: SerialChain.from_model(model, ARM_JOINTS, MARKER_FRAME),
            CAMERA_FRAME: SerialChain.from_model(model, HEAD_JOINTS, CAMERA_FRAME),
        }
        for name in ARM_POINT_FRAMES[1:3]:
            chains[name] = SerialChain.from_model(model, ARM_JOINTS[: _n_before(name)], name)
        shoulder = SerialChain.from_model(model, (), "LShoulderPitch").end_t.copy()
        gaze = GazeGeometry.from_chain(chains[CAMERA_FRAME], head_lower, head_upper)
        return cls(
            name="nao",
            model=model,
            urdf_path=path,
            package_dirs=(),
            base_frame="torso",
            arm_joints=ARM_JOINTS,
            arm_lower=arm_lower,
            arm_upper=arm_upper,
            babbling_ranges_rad=np.array(BABBLING_RANGES_RAD),
            head_joints=HEAD_JOINTS,
            head_lower=head_lower,
            head_upper=head_upper,
            hand_frame=HAND_FRAME,
            marker_frame=MARKER_FRAME,
            camera_frame=CAMERA_FRAME,
            marker_has_normal=True,
            camera=PinholeCamera.nao_bottom(),
            shoulder_position=shoulder,
            _chains=chains,
            _gaze=gaze,
        )

    @property
    def head_pitch_limits(self) -> PitchLimits:
        """The published yaw-dependent pitch range (:data:`nao_kin.gaze.pitch_limits.NAO_V5`)."""
        return NAO_V5

    def arm_points(self, q_arm: object, clip: bool = False) -> np.ndarray:
        """Shoulder, elbow, wrist and hand positions for drawing, shape ``(..., 4, 3)`` (m)."""
        q = self.check_arm(q_arm, clip)
        out = np.empty(q.shape[:-1] + (4, 3))
        out[..., 0, :] = self.shoulder_position
        for k, name in enumerate(ARM_POINT_FRAMES[1:3], start=1):
            out[..., k, :] = self._chains[name].positions(q[..., : _n_before(name)])
        out[..., 3, :] = self._chains[HAND_FRAME].positions(q)
        return out

    def look_at(self, p_torso: object, yaw_dependent_pitch: bool = False
                ) -> tuple[np.ndarray, np.ndarray]:
        """Head angles that put ``p_torso`` on the bottom camera's optical axis.

        Closed form (see :mod:`nao_kin.gaze`), clipped to the head limits.

        Parameters
        ----------
        p_torso : array-like, shape (..., 3), m
        yaw_dependent_pitch : bool
            Also keep the pitch within the anti-collision table at the
            chosen yaw (:data:`nao_kin.gaze.pitch_limits.NAO_V5`); False
            (the default): the box limits only.

        Returns
        -------
        q_head : ndarray, shape (..., 2), rad
        clipped : ndarray of bool, shape (...)
            True where the limits (or a point too close to the head) kept the
            point off the optical axis.
        """
        table = self.head_pitch_limits if yaw_dependent_pitch else None
        return _look_at(self._gaze, as_array(p_torso, (3,), "p_torso"), table)

    def solve_ik(self, p_base: object, q_preferred: object | None = None,
                 frame: str | None = None):
        """The analytic IK, :func:`nao_kin.ik.analytic.solve_ik` (hand frame by default)."""
        return _solve_ik(self, p_base, q_preferred, frame=self.hand_frame if frame is None
                         else frame)

    def reachable(self, p_base: object, frame: str | None = None) -> np.ndarray:
        """The closed-form search alone, :func:`nao_kin.ik.analytic.reachable`."""
        return _reachable(self, p_base, self.hand_frame if frame is None else frame)


def _n_before(frame: str) -> int:
    """How many arm joints move the joint frame ``frame`` (elbow: 2, wrist: 4)."""
    return {"LElbowYaw": 2, "LWristYaw": 4}[frame]


#: The Nao's names (:mod:`nao_kin.nao_names`) stay importable from here.
__all__ = ["NaoModel"]
