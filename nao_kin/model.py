"""The Nao's head, bottom camera and left arm as a Pinocchio model, with batched kinematics."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pinocchio as pin

from nao_kin._checks import as_array, check_limits, transposed_within_limits
from nao_kin.chain import SerialChain
from nao_kin.errors import URDFError
from nao_kin.gaze import GazeGeometry
from nao_kin.gaze import look_at as _look_at
from nao_kin.loading import build_model, joint_limits
from nao_kin.paths import default_urdf_path

#: The four babbling joints of the paper, shoulder to elbow.
ARM_JOINTS = ("LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll")
#: The head joints, in the order of ``q_head``.
HEAD_JOINTS = ("HeadYaw", "HeadPitch")
#: Frames the model must have.
HAND_FRAME = "LHand"
MARKER_FRAME = "LMarker"
CAMERA_FRAME = "CameraBottom_optical_frame"
#: Frames drawn by :meth:`NaoModel.arm_points`: shoulder, elbow, wrist, hand.
ARM_POINT_FRAMES = ("LShoulderPitch", "LElbowYaw", "LWristYaw", HAND_FRAME)


@dataclass(frozen=True, eq=False)
class NaoModel:
    """The Nao V5 body: Pinocchio model plus batched closed-form kinematics.

    Build it with :meth:`load`. Postures ``q_arm`` are ``(..., 4)`` in
    :data:`ARM_JOINTS` order (LWristYaw is held at 0); head angles ``q_head``
    are ``(..., 2)`` [HeadYaw, HeadPitch]. All kinematics methods check their
    input (shape, finiteness, joint limits unless ``clip=True``), batch over
    leading axes and return float64 in the torso frame (x forward, y left,
    z up; metres).

    Attributes
    ----------
    model : pinocchio.Model
        The model built from the URDF; the only source of the dimensions.
    urdf_path : pathlib.Path
    arm_joints, head_joints : tuple of str
    arm_lower, arm_upper : ndarray, shape (4,)
        Arm joint limits (rad).
    head_lower, head_upper : ndarray, shape (2,)
        Head joint limits (rad), box limits: the real head's pitch range
        shrinks with |HeadYaw| (an anti-collision table) and this model does
        not apply that table.
    shoulder_position : ndarray, shape (3,)
        The shoulder centre (LShoulderPitch and LShoulderRoll axes), m.
    """

    model: pin.Model
    urdf_path: Path
    arm_joints: tuple[str, ...]
    head_joints: tuple[str, ...]
    arm_lower: np.ndarray
    arm_upper: np.ndarray
    head_lower: np.ndarray
    head_upper: np.ndarray
    shoulder_position: np.ndarray
    _chains: dict = field(repr=False)
    _gaze: GazeGeometry = field(repr=False)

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
            model=model,
            urdf_path=path,
            arm_joints=ARM_JOINTS,
            head_joints=HEAD_JOINTS,
            arm_lower=arm_lower,
            arm_upper=arm_upper,
            head_lower=head_lower,
            head_upper=head_upper,
            shoulder_position=shoulder,
            _chains=chains,
            _gaze=gaze,
        )

    # ------------------------------------------------------------------ checks
    def check_arm(self, q_arm: object, clip: bool = False) -> np.ndarray:
        """``q_arm`` as a float64 ``(..., 4)`` array within the arm limits.

        Raises
        ------
        InputError, JointLimitError
        """
        q = as_array(q_arm, (4,), "q_arm", check_finite=False)
        return check_limits(q, self.arm_lower, self.arm_upper, self.arm_joints, clip)

    def check_head(self, q_head: object, clip: bool = False) -> np.ndarray:
        """``q_head`` as a float64 ``(..., 2)`` array within the head limits."""
        q = as_array(q_head, (2,), "q_head", check_finite=False)
        return check_limits(q, self.head_lower, self.head_upper, self.head_joints, clip)

    def chain(self, frame: str) -> SerialChain:
        """The :class:`SerialChain` to ``frame`` (``LHand``, ``LMarker``, camera, ...)."""
        try:
            return self._chains[frame]
        except KeyError:
            known = sorted(self._chains)
            raise URDFError(f"no chain for frame {frame!r}; known: {known}") from None

    # -------------------------------------------------------------- kinematics
    def hand_position(self, q_arm: object, clip: bool = False) -> np.ndarray:
        """Hand point in the torso frame.

        Parameters
        ----------
        q_arm : array-like, shape (..., 4), rad
        clip : bool
            Clamp angles to the limits instead of raising.

        Returns
        -------
        ndarray, shape (..., 3), m
        """
        chain = self._chains[HAND_FRAME]
        if clip:
            return chain.positions(self.check_arm(q_arm, clip=True))
        q = as_array(q_arm, (4,), "q_arm", check_finite=False)
        qT = transposed_within_limits(q, self.arm_lower, self.arm_upper, self.arm_joints)
        return chain.positions_transposed(qT).reshape(q.shape[:-1] + (3,))

    def marker_position(self, q_arm: object, clip: bool = False) -> np.ndarray:
        """Centre of the hand marker in the torso frame, ``(..., 3)`` m.

        The point the camera measures during babbling, so the point a map
        trained on babbling data learns to place.
        """
        return self._chains[MARKER_FRAME].positions(self.check_arm(q_arm, clip))

    def marker_pose(self, q_arm: object, clip: bool = False) -> np.ndarray:
        """Pose of the hand marker in the torso frame, shape ``(..., 4, 4)``.

        Its z axis is the marker's normal (the side the camera must see).
        """
        return self._chains[MARKER_FRAME].poses(self.check_arm(q_arm, clip))

    def arm_points(self, q_arm: object, clip: bool = False) -> np.ndarray:
        """Shoulder, elbow, wrist and hand positions for drawing, shape ``(..., 4, 3)`` (m)."""
        q = self.check_arm(q_arm, clip)
        out = np.empty(q.shape[:-1] + (4, 3))
        out[..., 0, :] = self.shoulder_position
        for k, name in enumerate(ARM_POINT_FRAMES[1:3], start=1):
            out[..., k, :] = self._chains[name].positions(q[..., : _n_before(name)])
        out[..., 3, :] = self._chains[HAND_FRAME].positions(q)
        return out

    def camera_pose(self, q_head: object, clip: bool = False) -> np.ndarray:
        """``T_torso_cam``: the bottom camera's optical frame in the torso frame.

        Parameters
        ----------
        q_head : array-like, shape (..., 2), rad, [HeadYaw, HeadPitch]

        Returns
        -------
        ndarray, shape (..., 4, 4)
            Maps camera coordinates (z forward, x right, y down) to torso ones.
        """
        return self._chains[CAMERA_FRAME].poses(self.check_head(q_head, clip))

    def look_at(self, p_torso: object) -> tuple[np.ndarray, np.ndarray]:
        """Head angles that put ``p_torso`` on the bottom camera's optical axis.

        Closed form (see :mod:`nao_kin.gaze`), clipped to the head limits.

        Parameters
        ----------
        p_torso : array-like, shape (..., 3), m

        Returns
        -------
        q_head : ndarray, shape (..., 2), rad
        clipped : ndarray of bool, shape (...)
            True where the limits (or a point too close to the head) kept the
            point off the optical axis.
        """
        return _look_at(self._gaze, as_array(p_torso, (3,), "p_torso"))

    def full_configuration(self, q_arm: object, q_head: object | None = None) -> np.ndarray:
        """Pinocchio configuration vectors ``(..., model.nq)`` for arm (and head) angles.

        Joints not given (LWristYaw, and the head when ``q_head`` is None) are 0.
        """
        q_arm = self.check_arm(q_arm)
        lead = q_arm.shape[:-1]
        q = np.zeros(lead + (self.model.nq,))
        for k, name in enumerate(self.arm_joints):
            q[..., self.model.joints[self.model.getJointId(name)].idx_q] = q_arm[..., k]
        if q_head is not None:
            q_head = np.broadcast_to(self.check_head(q_head), lead + (2,))
            for k, name in enumerate(self.head_joints):
                q[..., self.model.joints[self.model.getJointId(name)].idx_q] = q_head[..., k]
        return q


def _n_before(frame: str) -> int:
    """How many arm joints move the joint frame ``frame`` (elbow: 2, wrist: 4)."""
    return {"LElbowYaw": 2, "LWristYaw": 4}[frame]
