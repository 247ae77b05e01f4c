"""A body's collision geometry as our kernels read it: the GeometryModel and the chains to it.

Shared by occlusion (:mod:`nao_kin.occlusion`) and self-collision
(:mod:`nao_kin.selfcollision`):

- :func:`read_collision_geometry`: the URDF's collision elements through
  Pinocchio (``pin.buildGeomFromUrdf(..., pin.COLLISION)``), each mesh
  replaced by the oriented box around its vertices
  (:func:`nao_kin.collision_geometry.standin.with_stand_ins`), so that sizes and
  placements are the GeometryModel's, never retyped, and coal's references
  query the same primitives as the compiled kernels;
- :func:`base_from_root`: the model's root frame in the body's base frame
  (Pinocchio's placements ``oMg`` are in the root frame);
- :func:`chain_to_joint`: the :class:`~nao_kin.chain.SerialChain` from the
  base frame to a joint's frame, with the arm (or head) joints on its path active;
- :func:`moved`: a chain ending at a point (and rotation) of its end frame.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pinocchio as pin

from nao_kin.body import Body
from nao_kin.chain import SerialChain
from nao_kin.collision_geometry.standin import with_stand_ins
from nao_kin.errors import URDFError


def read_collision_geometry(body: Body) -> tuple[pin.GeometryModel, dict[str, float]]:
    """``body``'s COLLISION GeometryModel with every mesh replaced by its box stand-in.

    Returns
    -------
    geometry_model : pinocchio.GeometryModel
        A fresh model (the caller may register collision pairs in it).
    volume_ratios : dict of str to float
        Per replaced mesh: box volume over mesh hull volume.

    Raises
    ------
    URDFError
        If the URDF's collision geometry cannot be read.
    """
    try:
        raw = pin.buildGeomFromUrdf(body.model, str(body.urdf_path), pin.COLLISION,
                                    package_dirs=[str(d) for d in body.package_dirs])
    except (RuntimeError, ValueError) as exc:
        raise URDFError(f"cannot read the collision geometry of {str(body.urdf_path)!r}: "
                        f"{exc}") from None
    return with_stand_ins(raw)


def base_from_root(body: Body) -> np.ndarray:
    """The model's root frame in the body's base frame, shape (4, 4) (every joint at 0)."""
    root_base = SerialChain.from_model(body.model, (), body.base_frame)
    T_base_root = np.eye(4)
    T_base_root[:3, :3] = root_base.end_R.T
    T_base_root[:3, 3] = -root_base.end_R.T @ root_base.end_t
    return T_base_root


def chain_to_joint(body: Body, joint_id: int, what: str) -> tuple[SerialChain, str]:
    """The chain from the base frame to joint ``joint_id``'s frame, and the joints it takes.

    Parameters
    ----------
    body : Body
    joint_id : int
        A joint of ``body.model`` (0: the universe).
    what : str
        Named in the error messages (the geometry object's name).

    Returns
    -------
    chain : SerialChain
        From the model's root frame (see :func:`base_from_root`) to the joint's frame.
    side : str
        ``"arm"`` or ``"head"``: which joints are active (``"arm"`` with none).

    Raises
    ------
    URDFError
        If the joint is moved by both arm and head joints, or by arm (head)
        joints that are not the first ones in order.
    """
    model = body.model
    path = []
    j = joint_id
    while j > 0:
        path.append(model.names[j])
        j = model.parents[j]
    arm = [n for n in body.arm_joints if n in path]
    head = [n for n in body.head_joints if n in path]
    if arm and head:
        raise URDFError(f"collision geometry {what!r} is moved by both arm and head joints")
    side, names = ("head", head) if head else ("arm", arm)
    joints = body.arm_joints if side == "arm" else body.head_joints
    if tuple(names) != tuple(joints[: len(names)]):
        raise URDFError(f"collision geometry {what!r} is moved by {names}, not by the first "
                        f"{side} joints in order")
    frame = _joint_frame(model, joint_id)
    chain = SerialChain.from_model(model, tuple(names), model.frames[frame].name)
    inv = model.frames[frame].placement.inverse()  # joint frame in the link frame
    return moved(chain, inv.translation, inv.rotation), side


def check_prefixes(chains: list[SerialChain], deepest: SerialChain, what: str) -> None:
    """Raise unless every chain's joints are the first joints of ``deepest``, in order.

    The kernels place every point from one pass down the deepest chain, so
    each point's chain must be a prefix of it (same placements and axes).

    Raises
    ------
    URDFError
        Naming the chain that is not (``what``: whose points these are).
    """
    for c in chains:
        k = c.n_joints
        if k and not (np.array_equal(c.fixed_R, deepest.fixed_R[:k])
                      and np.array_equal(c.fixed_t, deepest.fixed_t[:k])
                      and np.array_equal(c.axes, deepest.axes[:k])):
            raise URDFError(f"the chain to {what} {c.end_frame!r} is not a prefix of the "
                            f"chain to {deepest.end_frame!r}")


def _joint_frame(model: pin.Model, joint_id: int) -> int:
    """A frame of the model attached to joint ``joint_id`` (its JOINT frame, or the universe)."""
    for k, f in enumerate(model.frames):
        if f.parentJoint == joint_id and (f.type == pin.FrameType.JOINT or joint_id == 0):
            return k
    raise URDFError(f"the model has no frame on joint {model.names[joint_id]!r}")


def moved(chain: SerialChain, p: np.ndarray, R: np.ndarray | None = None) -> SerialChain:
    """``chain`` ending at point ``p`` (m) of its end frame (and, with ``R`` (3, 3), rotated)."""
    end_t = chain.end_t + chain.end_R @ np.asarray(p, dtype=float)
    end_R = chain.end_R if R is None else chain.end_R @ R
    return dataclasses.replace(chain, end_t=np.ascontiguousarray(end_t),
                               end_R=np.ascontiguousarray(end_R))


__all__ = ["base_from_root", "chain_to_joint", "check_prefixes", "moved",
           "read_collision_geometry"]
