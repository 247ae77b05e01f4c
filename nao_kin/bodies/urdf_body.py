"""A :class:`~nao_kin.body.Body` built from any URDF and a :class:`BodySpec`.

:meth:`UrdfBody.from_spec` reads the URDF into Pinocchio, adds the frames the
spec asks for (a marker on the hand, an optical frame on the camera), reads
the hand, marker and camera chains off the model and expresses them in the
base frame (the root->base transform, every joint at 0, composed into each
chain's first placement). Joints the spec does not name are held at 0, which
must lie within their limits. :meth:`UrdfBody.look_at` is the numerical gaze
(:mod:`nao_kin.gaze.numeric`), :meth:`UrdfBody.solve_ik` the numerical IK
(:mod:`nao_kin.ik.numerical`).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pinocchio as pin

from nao_kin._checks import as_array
from nao_kin.bodies.resources import example_robot_data_path, package_dirs_for
from nao_kin.bodies.spec import AddedFrame, BodySpec
from nao_kin.body import Body
from nao_kin.camera import PinholeCamera
from nao_kin.chain import SerialChain
from nao_kin.errors import URDFError
from nao_kin.gaze.numeric import look_at_numeric
from nao_kin.ik.numerical import reachable_numerical, solve_ik_numerical
from nao_kin.loading import build_model, joint_limits


@dataclass(frozen=True, eq=False)
class UrdfBody(Body):
    """A URDF robot as a babbling body; build it with :meth:`from_spec`.

    Attributes (beyond :class:`~nao_kin.body.Body`'s)
    -------------------------------------------------
    spec : BodySpec
        The declarative choices it was built from (``spec.sources`` says
        where each came from).
    """

    spec: BodySpec = field(default=None, repr=False)

    @classmethod
    def from_spec(cls, spec: BodySpec, urdf_path: str | Path | None = None) -> UrdfBody:
        """Build the body a spec describes.

        Parameters
        ----------
        spec : BodySpec
        urdf_path : str or Path, optional
            The URDF (default: ``spec.urdf`` in the installed example-robot-data).

        Raises
        ------
        URDFError
            On a missing file, joint or frame; a joint off its chain's path;
            a base frame moved by an arm or head joint; a held joint whose
            limits exclude 0; babbling ranges outside the limits.
        """
        path = Path(urdf_path) if urdf_path is not None else example_robot_data_path(spec.urdf)
        model = build_model(path)
        for joint in spec.arm_joints + spec.head_joints:
            if not model.existJointName(joint):
                raise URDFError(f"URDF {str(path)!r} has no joint {joint!r} ({spec.name})")
        for added in (spec.marker, spec.camera):
            if isinstance(added, AddedFrame):
                add_frame(model, added)
        _check_held_joints(model, spec.arm_joints + spec.head_joints)
        T_base_root = _base_from_root(model, spec.base_frame, spec.arm_joints + spec.head_joints)
        chains = {f: express_in(T_base_root, SerialChain.from_model(model, spec.arm_joints, f))
                  for f in (spec.hand_frame, spec.marker_frame)}
        chains[spec.camera_frame] = express_in(
            T_base_root, SerialChain.from_model(model, spec.head_joints, spec.camera_frame))
        arm_lower, arm_upper = joint_limits(model, spec.arm_joints)
        head_lower, head_upper = joint_limits(model, spec.head_joints)
        ranges = _check_ranges(spec, arm_lower, arm_upper)
        shoulder = express_in(T_base_root, SerialChain.from_model(model, (), spec.arm_joints[0]))
        width, height = spec.resolution_px
        return cls(
            name=spec.name, model=model, urdf_path=path, package_dirs=package_dirs_for(path),
            base_frame=spec.base_frame, arm_joints=tuple(spec.arm_joints),
            arm_lower=arm_lower, arm_upper=arm_upper, babbling_ranges_rad=ranges,
            head_joints=tuple(spec.head_joints), head_lower=head_lower, head_upper=head_upper,
            hand_frame=spec.hand_frame, marker_frame=spec.marker_frame,
            camera_frame=spec.camera_frame, marker_has_normal=spec.marker_has_normal,
            camera=PinholeCamera.from_fov(width, height, *spec.fov_deg),
            shoulder_position=shoulder.end_t.copy(), _chains=chains, spec=spec,
        )

    @property
    def sources(self) -> str:
        """Where the body's choices came from (``spec.sources``)."""
        return self.spec.sources

    def look_at(self, p_base: object, yaw_dependent_pitch: bool = False,
                q_start: object | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Head angles that put ``p_base`` on the optical axis, numerically.

        :func:`nao_kin.gaze.numeric.look_at_numeric` on the camera chain.

        Parameters
        ----------
        p_base : array-like, shape (..., 3), m
        yaw_dependent_pitch : bool
            No effect: these bodies publish no yaw-dependent pitch range
            (:attr:`head_pitch_limits` is None); accepted so that every body
            is called alike.
        q_start : array-like, shape (..., 2), rad, optional
            Starts (e.g. the head's current angles).

        Returns
        -------
        q_head : ndarray, shape (..., 2), rad, within the head limits
        clipped : ndarray of bool, shape (...)
        """
        p = as_array(p_base, (3,), "p_base")
        return look_at_numeric(self.chain(self.camera_frame), self.head_lower,
                               self.head_upper, p, q_start)

    def solve_ik(self, p_base: object, q_preferred: object | None = None,
                 frame: str | None = None):
        """Numerical IK, :func:`nao_kin.ik.numerical.solve_ik_numerical` (hand frame by default).

        Returns
        -------
        nao_kin.ik.IKResult
            Statuses ``"reached"``, ``"pointing"`` or ``"nearest"`` as the Nao's.
        """
        return solve_ik_numerical(self, p_base, q_preferred, frame)

    def reachable(self, p_base: object, frame: str | None = None) -> np.ndarray:
        """The numerical reaching stage alone, :func:`nao_kin.ik.numerical.reachable_numerical`."""
        return reachable_numerical(self, p_base, frame)


def add_frame(model: pin.Model, added: AddedFrame) -> None:
    """Add ``added`` to ``model`` (in place), fixed to its parent frame.

    Raises
    ------
    URDFError
        If the parent frame is missing or the name is taken.
    """
    if model.existFrame(added.name):
        raise URDFError(f"the URDF already has a frame {added.name!r}; use it or rename")
    if not model.existFrame(added.parent_frame):
        raise URDFError(f"the URDF has no frame {added.parent_frame!r} to fix "
                        f"{added.name!r} to")
    parent_id = model.getFrameId(added.parent_frame)
    parent = model.frames[parent_id]
    local = pin.SE3(pin.rpy.rpyToMatrix(*added.rpy), np.array(added.xyz, dtype=float))
    model.addFrame(pin.Frame(added.name, parent.parentJoint, parent_id,
                             parent.placement * local, pin.FrameType.OP_FRAME))


def express_in(T_base_root: np.ndarray, chain: SerialChain) -> SerialChain:
    """``chain`` (root frame) expressed in the base frame: ``T_base_root`` composed in front."""
    R, t = T_base_root[:3, :3], T_base_root[:3, 3]
    if chain.n_joints == 0:
        return dataclasses.replace(chain, end_R=np.ascontiguousarray(R @ chain.end_R),
                                   end_t=np.ascontiguousarray(R @ chain.end_t + t))
    fixed_R = chain.fixed_R.copy()
    fixed_t = chain.fixed_t.copy()
    fixed_R[0] = R @ chain.fixed_R[0]
    fixed_t[0] = R @ chain.fixed_t[0] + t
    return dataclasses.replace(chain, fixed_R=fixed_R, fixed_t=fixed_t)


def _base_from_root(model: pin.Model, base_frame: str, moving: tuple[str, ...]) -> np.ndarray:
    """``T_base_root`` (4, 4) with every joint at 0; the base must not move with ``moving``."""
    if not model.existFrame(base_frame):
        raise URDFError(f"the URDF has no base frame {base_frame!r}")
    jid = model.frames[model.getFrameId(base_frame)].parentJoint
    while jid > 0:
        if model.names[jid] in moving:
            raise URDFError(f"base frame {base_frame!r} moves with joint {model.names[jid]!r}; "
                            "choose a torso frame")
        jid = model.parents[jid]
    root_base = SerialChain.from_model(model, (), base_frame)
    T = np.eye(4)
    T[:3, :3] = root_base.end_R.T
    T[:3, 3] = -root_base.end_R.T @ root_base.end_t
    return T


def _check_held_joints(model: pin.Model, named: tuple[str, ...]) -> None:
    """Every one-dof joint not named must admit 0, where it is held."""
    for jid in range(1, model.njoints):
        joint = model.joints[jid]
        if model.names[jid] in named or joint.nq != 1:
            continue  # named, or continuous (its neutral, angle 0, is always valid)
        lo, hi = model.lowerPositionLimit[joint.idx_q], model.upperPositionLimit[joint.idx_q]
        if not lo <= 0.0 <= hi:
            raise URDFError(f"joint {model.names[jid]!r} is held at 0, outside its limits "
                            f"[{lo:.4f}, {hi:.4f}]; name it among the arm or head joints")


def _check_ranges(spec: BodySpec, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    ranges = np.array(spec.babbling_ranges_rad, dtype=float)
    ok = (ranges.shape == (len(spec.arm_joints), 2)
          and (ranges[:, 0] >= lower).all() and (ranges[:, 1] <= upper).all()
          and (ranges[:, 0] < ranges[:, 1]).all())
    if not ok:
        raise URDFError(f"{spec.name}: babbling ranges {ranges.tolist()} must be increasing "
                        f"sub-ranges of the limits {np.column_stack([lower, upper]).tolist()}")
    ranges.setflags(write=False)
    return ranges


__all__ = ["UrdfBody", "add_frame", "express_in"]
