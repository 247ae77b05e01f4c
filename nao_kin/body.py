"""The body: what the pipeline needs of a robot, whatever the robot.

A :class:`Body` is a Pinocchio model read from a URDF plus the choices that
make it a babbling body: the arm joints it babbles with (by name) and their
babbling ranges, the tracked frame (the marker the camera follows and the
maps learn to place), the hand frame, the base frame every position is given
in, and the camera (an optical frame moved by two head joints, pan then
tilt, or a fixed one when ``head_joints`` is empty).

Every kinematic quantity comes from :class:`~nao_kin.chain.SerialChain`\\ s
read off the model, expressed in the base frame, so the model stays the one
source of every dimension. Subclasses supply :meth:`look_at`,
:meth:`solve_ik` and :meth:`reachable` (the Nao, :class:`~nao_kin.model.NaoModel`:
closed forms; the URDF bodies, :class:`~nao_kin.bodies.UrdfBody`: numerical).

Conventions: postures ``q_arm`` are ``(..., n_arm)`` in :attr:`arm_joints`
order, head angles ``q_head`` ``(..., n_head)`` in :attr:`head_joints` order
(rad); points ``(..., 3)`` in the base frame (m); poses ``(..., 4, 4)``.
Joints of the model that are neither arm nor head joints are held at 0.
The built-in bodies are in :mod:`nao_kin.bodies` (``get_body(name)``).
"""

from __future__ import annotations

import dataclasses
from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, ClassVar

import numpy as np
import pinocchio as pin

from nao_kin._checks import as_array, check_limits, transposed_within_limits
from nao_kin.camera import PinholeCamera
from nao_kin.chain import SerialChain
from nao_kin.errors import InputError, URDFError

if TYPE_CHECKING:
    from nao_kin.gaze.pitch_limits import PitchLimits


@dataclass(frozen=True, eq=False)
class Body(ABC):
    """A robot as the babbling, the maps' evaluation and the viewer see it.

    Attributes
    ----------
    name : str
        The registry name (``"nao"``, ``"romeo"``, ...); stored in datasets.
    model : pinocchio.Model
        The model built from the URDF.
    urdf_path : pathlib.Path
    package_dirs : tuple of pathlib.Path
        Where the URDF's ``package://`` mesh paths resolve (empty when the
        URDF has primitives only).
    base_frame : str
        The frame every position is given in (the torso).
    arm_joints : tuple of str
        The babbling joints, root to tip.
    arm_lower, arm_upper : ndarray, shape (n_arm,)
        Their limits (rad), from the URDF.
    babbling_ranges_rad : ndarray, shape (n_arm, 2)
        The default babbling sub-ranges of the limits, ``[low, high]`` per joint.
    head_joints : tuple of str
        The two joints moving the camera, root to tip: pan then tilt on most
        heads (Talos tilts first); empty for a fixed camera.
    head_lower, head_upper : ndarray, shape (n_head,)
    hand_frame, marker_frame, camera_frame : str
        The hand point, the tracked point (its +z the marker's normal where
        :attr:`marker_has_normal`), the camera's optical frame (z forward,
        x right, y down).
    marker_has_normal : bool
        Whether the marker frame's z axis is the side the camera must see (the
        viewing-angle gate applies only then).
    camera : PinholeCamera
        The camera's intrinsics at its default resolution.
    shoulder_position : ndarray, shape (3,)
        The origin of the first arm joint, base frame (m): the root of the
        pointing ray.
    """

    name: str
    model: pin.Model = field(repr=False)
    urdf_path: Path
    package_dirs: tuple[Path, ...]
    base_frame: str
    arm_joints: tuple[str, ...]
    arm_lower: np.ndarray
    arm_upper: np.ndarray
    babbling_ranges_rad: np.ndarray
    head_joints: tuple[str, ...]
    head_lower: np.ndarray
    head_upper: np.ndarray
    hand_frame: str
    marker_frame: str
    camera_frame: str
    marker_has_normal: bool
    camera: PinholeCamera
    shoulder_position: np.ndarray
    _chains: dict = field(repr=False)

    # ------------------------------------------------------------------ sizes
    @property
    def n_arm(self) -> int:
        """Number of babbling joints."""
        return len(self.arm_joints)

    @property
    def n_head(self) -> int:
        """Number of head joints (2, or 0 for a fixed camera)."""
        return len(self.head_joints)

    @property
    def has_head(self) -> bool:
        """Whether the camera is moved by head joints (and can track)."""
        return self.n_head > 0

    #: Whether :meth:`solve_ik` is a closed form (cheap per call: the pointing
    #: experiment solves once per frame) rather than an iterative solver
    #: (solved in batches). A class attribute: the solver is the class's.
    ik_closed_form: ClassVar[bool] = False

    @property
    def rest_posture_rad(self) -> np.ndarray:
        """The arm's posture before any target, shape ``(n_arm,)`` rad.

        The middle of the babbling ranges (the numerical IK's default start);
        a body with a posture of its own overrides it.
        """
        return self.babbling_ranges_rad.mean(axis=1)

    # ----------------------------------------------------------------- checks
    def check_arm(self, q_arm: object, clip: bool = False) -> np.ndarray:
        """``q_arm`` as a float64 ``(..., n_arm)`` array within the arm limits.

        Raises
        ------
        InputError, JointLimitError
        """
        q = as_array(q_arm, (self.n_arm,), "q_arm", check_finite=False)
        return check_limits(q, self.arm_lower, self.arm_upper, self.arm_joints, clip)

    def check_head(self, q_head: object, clip: bool = False) -> np.ndarray:
        """``q_head`` as a float64 ``(..., n_head)`` array within the head limits."""
        q = as_array(q_head, (self.n_head,), "q_head", check_finite=False)
        return check_limits(q, self.head_lower, self.head_upper, self.head_joints, clip)

    def chain(self, frame: str) -> SerialChain:
        """The :class:`SerialChain` to ``frame``, in the base frame.

        Arm frames (hand, marker) take the arm joints; the camera frame takes
        the head joints.

        Raises
        ------
        URDFError
            For a frame the body has no chain to.
        """
        try:
            return self._chains[frame]
        except KeyError:
            known = sorted(self._chains)
            raise URDFError(f"body {self.name!r} has no chain to {frame!r}; known: {known}") \
                from None

    # -------------------------------------------------------------- kinematics
    def frame_position(self, frame: str, q_arm: object, clip: bool = False) -> np.ndarray:
        """Origin of an arm frame in the base frame, ``(..., 3)`` m."""
        chain = self.chain(frame)
        if clip:
            return chain.positions(self.check_arm(q_arm, clip=True))
        q = as_array(q_arm, (self.n_arm,), "q_arm", check_finite=False)
        qT = transposed_within_limits(q, self.arm_lower, self.arm_upper, self.arm_joints)
        return chain.positions_transposed(qT).reshape(q.shape[:-1] + (3,))

    def hand_position(self, q_arm: object, clip: bool = False) -> np.ndarray:
        """Hand point in the base frame.

        Parameters
        ----------
        q_arm : array-like, shape (..., n_arm), rad
        clip : bool
            Clamp angles to the limits instead of raising.

        Returns
        -------
        ndarray, shape (..., 3), m
        """
        return self.frame_position(self.hand_frame, q_arm, clip)

    def marker_position(self, q_arm: object, clip: bool = False) -> np.ndarray:
        """The tracked point (the marker's centre) in the base frame, ``(..., 3)`` m.

        The point the camera measures during babbling, so the point a map
        trained on babbling data learns to place.
        """
        return self.chain(self.marker_frame).positions(self.check_arm(q_arm, clip))

    def marker_pose(self, q_arm: object, clip: bool = False) -> np.ndarray:
        """Pose of the marker in the base frame, shape ``(..., 4, 4)``."""
        return self.chain(self.marker_frame).poses(self.check_arm(q_arm, clip))

    def marker_points(self, q_arm: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The marker's centre and unit normal (its frame's z axis) for validated postures.

        The normal is the difference of two points of the marker frame (its
        origin and the point 1 m along z), both from the batched position
        kernel, which is several times faster than full poses.

        Parameters
        ----------
        q_arm : ndarray, shape (n, n_arm), rad, within the limits

        Returns
        -------
        p_base : ndarray, shape (n, 3), m
        normal_base : ndarray, shape (n, 3), unit vectors
        """
        chain = self.chain(self.marker_frame)
        tip = dataclasses.replace(chain, end_t=chain.end_t + chain.end_R[:, 2])
        p = chain.positions(q_arm)
        return p, tip.positions(q_arm) - p

    def camera_pose(self, q_head: object, clip: bool = False) -> np.ndarray:
        """``T_base_cam``: the optical frame in the base frame, ``(..., 4, 4)``.

        Parameters
        ----------
        q_head : array-like, shape (..., n_head), rad
        """
        return self.chain(self.camera_frame).poses(self.check_head(q_head, clip))

    @property
    def head_pitch_limits(self) -> PitchLimits | None:
        """A published yaw-dependent pitch range of the head, or None (the box limits only).

        The Nao's is its anti-collision table (:mod:`nao_kin.gaze.pitch_limits`);
        the other bodies publish none.
        """
        return None

    @abstractmethod
    def look_at(self, p_base: object, yaw_dependent_pitch: bool = False
                ) -> tuple[np.ndarray, np.ndarray]:
        """Head angles that put ``p_base`` on the camera's optical axis.

        Parameters
        ----------
        p_base : array-like, shape (..., 3), m
        yaw_dependent_pitch : bool
            Also keep the pitch within :attr:`head_pitch_limits` at the chosen
            yaw (no effect on a body without one).

        Returns
        -------
        q_head : ndarray, shape (..., n_head), rad, within the head limits
        clipped : ndarray of bool, shape (...)
            True where the limits (or the geometry) kept the point off the axis.
        """

    @abstractmethod
    def solve_ik(self, p_base: object, q_preferred: object | None = None,
                 frame: str | None = None):
        """Arm postures that put ``frame`` (the hand frame by default) on the targets.

        Returns
        -------
        nao_kin.ik.IKResult
        """

    @abstractmethod
    def reachable(self, p_base: object, frame: str | None = None) -> np.ndarray:
        """Whether an in-limit arm posture puts ``frame`` (the hand frame) on each target.

        Returns
        -------
        ndarray of bool, shape (...)
        """

    def full_configuration(self, q_arm: object, q_head: object | None = None) -> np.ndarray:
        """Pinocchio configuration vectors ``(..., model.nq)`` for arm (and head) angles.

        Joints not given are at 0 (their neutral position).
        """
        q_arm = self.check_arm(q_arm)
        lead = q_arm.shape[:-1]
        q = np.broadcast_to(pin.neutral(self.model), lead + (self.model.nq,)).copy()
        for k, name in enumerate(self.arm_joints):
            q[..., self.model.joints[self.model.getJointId(name)].idx_q] = q_arm[..., k]
        if q_head is not None and self.has_head:
            q_head = np.broadcast_to(self.check_head(q_head), lead + (self.n_head,))
            for k, name in enumerate(self.head_joints):
                q[..., self.model.joints[self.model.getJointId(name)].idx_q] = q_head[..., k]
        return q


def as_body(body: object) -> Body:
    """``body`` if it is a :class:`Body`.

    Raises
    ------
    InputError
        Otherwise (naming what to pass).
    """
    if not isinstance(body, Body):
        raise InputError(f"body must be a nao_kin Body (NaoModel.load() or get_body(name)), "
                         f"got {type(body).__name__}")
    return body


__all__ = ["Body", "as_body"]
