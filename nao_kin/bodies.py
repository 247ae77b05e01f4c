"""Other robots' arms: any URDF's serial arm with a camera, batched kinematics, numerical IK.

An :class:`ArmBody` is what the babbling and the evaluation need of a body:
the Pinocchio model of a URDF, the active arm joints and their limits, the
end frame (the point the camera tracks and the maps learn to place), a base
frame the positions are given in, and a fixed camera. Kinematics come from
:class:`~nao_kin.chain.SerialChain`, read off the model as for the Nao.

The Nao's analytic IK does not carry over; :meth:`ArmBody.solve_ik` is a
numerical baseline (damped least squares on the joint box, scipy's
``least_squares`` with the trust-region-reflective method, several starts).

Built in: :func:`romeo_left_arm`, Aldebaran's Romeo from example-robot-data
(its left shoulder pitch and yaw, elbow roll and yaw; the hand frame; a
fixed camera behind and above the left shoulder looking at the arm's workspace).
"""

from __future__ import annotations

import importlib
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pinocchio as pin
from scipy.optimize import least_squares

from nao_kin._checks import as_array, check_limits
from nao_kin.camera import PinholeCamera
from nao_kin.chain import SerialChain
from nao_kin.errors import URDFError
from nao_kin.loading import build_model, joint_limits

#: Romeo's four babbling joints, shoulder to elbow (the Nao's four, by role).
ROMEO_ARM_JOINTS = ("LShoulderPitch", "LShoulderYaw", "LElbowRoll", "LElbowYaw")


def example_robot_data_path(relative: str) -> Path:
    """A file of the installed example-robot-data, e.g. ``"romeo_description/urdf/romeo.urdf"``.

    Uses the ``example_robot_data`` module when it imports, otherwise looks
    for the cmeel prefix (``cmeel.prefix/share/example-robot-data/robots``)
    on ``sys.path`` and under ``sys.prefix``.

    Raises
    ------
    URDFError
        If the file is not installed (with the pip package to install).
    """
    roots = []
    try:
        erd = importlib.import_module("example_robot_data")
        roots.append(Path(erd.getModelPath(relative)))
    except (ImportError, AttributeError, OSError, ValueError):
        pass
    bases = [Path(p) for p in sys.path if p] + [Path(sys.prefix)]
    for base in bases:
        roots.append(base / "cmeel.prefix" / "share" / "example-robot-data" / "robots")
    for root in roots:
        candidate = root / relative
        if candidate.is_file():
            return candidate
    raise URDFError(
        f"example-robot-data's {relative!r} is not installed; pip install example-robot-data"
    )


@dataclass(frozen=True, eq=False)
class ArmBody:
    """A robot arm watched by a fixed camera: what babbling and evaluation need of a body.

    Attributes
    ----------
    name : str
    model : pinocchio.Model
    arm_joints : tuple of str
        The active joints, root to tip; the others are held at 0.
    end_frame : str
        The point the camera tracks and the maps learn to place.
    base_frame : str
        Positions are given in this frame (its pose with every joint at 0).
    lower, upper : ndarray, shape (n_joints,)
        Joint limits (rad), from the URDF.
    ranges_rad : ndarray, shape (n_joints, 2)
        The babbling sub-ranges of the limits.
    T_base_cam : ndarray, shape (4, 4)
        The fixed camera's optical frame (z forward, x right, y down) in the base frame.
    camera : PinholeCamera
    """

    name: str
    model: pin.Model
    arm_joints: tuple[str, ...]
    end_frame: str
    base_frame: str
    lower: np.ndarray
    upper: np.ndarray
    ranges_rad: np.ndarray
    T_base_cam: np.ndarray
    camera: PinholeCamera
    _chain: SerialChain = field(repr=False)
    _T_root_base: np.ndarray = field(repr=False)

    @classmethod
    def from_urdf(
        cls, name: str, urdf_path: str | Path, arm_joints: tuple[str, ...], end_frame: str,
        base_frame: str, eye_m: tuple[float, float, float],
        look_at_m: tuple[float, float, float],
        ranges_rad: np.ndarray | None = None, camera: PinholeCamera | None = None,
    ) -> ArmBody:
        """Build a body from a URDF.

        Parameters
        ----------
        name : str
        urdf_path : str or Path
        arm_joints : tuple of str
            Revolute joints on the path from the root to ``end_frame``, in order.
        end_frame, base_frame : str
        eye_m : 3 floats
            The fixed camera's centre in the base frame (m) ...
        look_at_m : 3 floats
            ... and the point it looks at (image x axis level).
        ranges_rad : ndarray, shape (n_joints, 2), optional
            Babbling sub-ranges; the whole limits by default.
        camera : PinholeCamera, optional
            The Nao's 640x480 camera model by default.

        Raises
        ------
        URDFError
            On a missing file, joint or frame, or a joint off the path.
        """
        path = Path(urdf_path)
        model = build_model(path)
        chain = SerialChain.from_model(model, tuple(arm_joints), end_frame)
        lower, upper = joint_limits(model, tuple(arm_joints))
        T_root_base = _fixed_pose(model, base_frame)
        ranges = np.column_stack([lower, upper]) if ranges_rad is None else np.array(ranges_rad)
        if ranges.shape != (len(arm_joints), 2) or not (
            (ranges[:, 0] >= lower).all() and (ranges[:, 1] <= upper).all()
            and (ranges[:, 0] < ranges[:, 1]).all()
        ):
            raise URDFError(f"ranges_rad {ranges.tolist()} must be increasing sub-ranges of "
                            f"the limits {np.column_stack([lower, upper]).tolist()}")
        return cls(
            name=name, model=model, arm_joints=tuple(arm_joints), end_frame=end_frame,
            base_frame=base_frame, lower=lower, upper=upper, ranges_rad=ranges,
            T_base_cam=_look_at_pose(np.asarray(eye_m, dtype=float),
                                     np.asarray(look_at_m, dtype=float)),
            camera=PinholeCamera.nao_bottom() if camera is None else camera,
            _chain=chain, _T_root_base=T_root_base,
        )

    @property
    def n_joints(self) -> int:
        """Number of active arm joints."""
        return len(self.arm_joints)

    def check_arm(self, q: object, clip: bool = False) -> np.ndarray:
        """``q`` as float64 ``(..., n_joints)`` within the limits (clamped with ``clip``).

        Raises
        ------
        InputError, JointLimitError
        """
        a = as_array(q, (self.n_joints,), "q_arm", check_finite=False)
        return check_limits(a, self.lower, self.upper, self.arm_joints, clip)

    def positions(self, q: object, clip: bool = False) -> np.ndarray:
        """End-frame positions in the base frame, ``(..., 3)`` m, for postures ``(..., n)``."""
        p_root = self._chain.positions(self.check_arm(q, clip))
        R, t = self._T_root_base[:3, :3], self._T_root_base[:3, 3]
        return (p_root - t) @ R

    def configuration(self, q: object) -> np.ndarray:
        """Pinocchio configuration vector (``model.nq``) for one arm posture, others 0."""
        q = self.check_arm(q)
        full = pin.neutral(self.model)
        for k, name in enumerate(self.arm_joints):
            full[self.model.joints[self.model.getJointId(name)].idx_q] = q[k]
        return full

    def solve_ik(self, p_base: object, *, n_starts: int = 4, seed: int = 0,
                 tol_m: float = 1e-5) -> tuple[np.ndarray, np.ndarray]:
        """Numerical IK baseline: postures within the limits that put the end frame at targets.

        Bounded nonlinear least squares (scipy ``least_squares``, "trf") from
        the middle of the ranges and ``n_starts - 1`` random starts inside
        them; the best result is kept, stopping early once within ``tol_m``.

        Parameters
        ----------
        p_base : array-like, shape (n, 3), m
        n_starts : int
        seed : int
            Seeds the random starts.
        tol_m : float
            A target counts as reached within this distance.

        Returns
        -------
        q : ndarray, shape (n, n_joints), rad
        reached : ndarray of bool, shape (n,)
        """
        p = as_array(p_base, (3,), "p_base").reshape(-1, 3)
        rng = np.random.default_rng(seed)
        lo, hi = self.ranges_rad[:, 0], self.ranges_rad[:, 1]
        starts = np.vstack([0.5 * (lo + hi), rng.uniform(lo, hi, (max(n_starts, 1) - 1, len(lo)))])
        q_out = np.empty((p.shape[0], self.n_joints))
        err = np.full(p.shape[0], np.inf)
        for i, target in enumerate(p):
            for q0 in starts:
                sol = least_squares(lambda q, t=target: self.positions(q, clip=True) - t, q0,
                                    bounds=(self.lower, self.upper), method="trf",
                                    xtol=1e-12, ftol=1e-12, gtol=1e-12)
                e = float(np.linalg.norm(sol.fun))
                if e < err[i]:
                    err[i], q_out[i] = e, sol.x
                if e < tol_m:
                    break
        return np.clip(q_out, self.lower, self.upper), err < tol_m


def _fixed_pose(model: pin.Model, frame: str) -> np.ndarray:
    """Pose of ``frame`` in the model's root frame with every joint at 0, shape (4, 4)."""
    c = SerialChain.from_model(model, (), frame)
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = c.end_R, c.end_t
    return T


def _invert(T: np.ndarray) -> np.ndarray:
    out = np.eye(4)
    out[:3, :3] = T[:3, :3].T
    out[:3, 3] = -T[:3, :3].T @ T[:3, 3]
    return out


def _look_at_pose(eye: np.ndarray, target: np.ndarray) -> np.ndarray:
    """Optical frame (z to ``target``, x right, y down; base z up) at ``eye``, shape (4, 4)."""
    z = target - eye
    z /= np.linalg.norm(z)
    x = np.cross(z, [0.0, 0.0, 1.0])
    if np.linalg.norm(x) < 1e-9:
        raise URDFError("the camera looks straight up or down; choose another look_at_m")
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    T = np.eye(4)
    T[:3, 0], T[:3, 1], T[:3, 2], T[:3, 3] = x, y, z, eye
    return T


#: Romeo's babbling sub-ranges (rad): the arm in front of the body, in the eye camera's view.
ROMEO_RANGES_RAD = ((-1.2, 0.6), (-0.2, 1.0), (-1.2, 0.8), (-1.5, -0.2))
#: Romeo's fixed camera, from the centre of the babbling workspace (m, torso frame).
ROMEO_CAMERA_OFFSET_M = (-0.6, -0.2, 0.4)


def romeo_left_arm(ranges_rad: np.ndarray | None = None) -> ArmBody:
    """Romeo's left arm from example-robot-data, watched by a fixed camera.

    Joints :data:`ROMEO_ARM_JOINTS` (wrist and neck held at 0), end frame
    ``LHand``, positions in the ``torso`` frame. Romeo's arm reaches about
    twice as far as the Nao's, and its head cameras, kept still, see only
    about half of its babbling; so the camera is a fixed one, 1280x960 with
    the Nao's field of view, behind and above the left shoulder
    (:data:`ROMEO_CAMERA_OFFSET_M` from the centre of the babbling
    workspace, looking at it), which sees about 95% of it.

    Raises
    ------
    URDFError
        If example-robot-data is not installed.
    """
    path = example_robot_data_path("romeo_description/urdf/romeo.urdf")
    ranges = ROMEO_RANGES_RAD if ranges_rad is None else ranges_rad
    body = ArmBody.from_urdf("romeo", path, ROMEO_ARM_JOINTS, "LHand", "torso",
                             (1.0, 0.0, 0.0), (0.0, 0.0, 0.0), ranges)
    grid = np.stack(np.meshgrid(*[np.linspace(lo, hi, 5) for lo, hi in body.ranges_rad],
                                indexing="ij"), axis=-1).reshape(-1, body.n_joints)
    centre = body.positions(grid).mean(axis=0)
    return ArmBody.from_urdf(
        "romeo", path, ROMEO_ARM_JOINTS, "LHand", "torso",
        tuple(centre + np.array(ROMEO_CAMERA_OFFSET_M)), tuple(centre), ranges,
        camera=PinholeCamera.nao_bottom(1280, 960),
    )


#: Bodies known by name (``nao-pointing babble --robot NAME``).
BODIES = {"romeo": romeo_left_arm}


def load_body(name: str) -> ArmBody:
    """A built-in body by name (:data:`BODIES`).

    Raises
    ------
    URDFError
        On an unknown name (listing the known ones).
    """
    if name not in BODIES:
        raise URDFError(f"unknown robot {name!r}; choose one of {sorted(BODIES)}")
    return BODIES[name]()


__all__ = [
    "BODIES",
    "ROMEO_ARM_JOINTS",
    "ROMEO_CAMERA_OFFSET_M",
    "ROMEO_RANGES_RAD",
    "ArmBody",
    "example_robot_data_path",
    "load_body",
    "romeo_left_arm",
]
