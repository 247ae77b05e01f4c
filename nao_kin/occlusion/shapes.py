"""The body's collision geometry as the occlusion kernel sees it: primitives moved by chains.

:class:`Occluders` reads the URDF's collision elements through Pinocchio
(``pin.buildGeomFromUrdf(..., pin.COLLISION)``), so that the sizes and
placements are the GeometryModel's, never retyped. Each geometry object is
a box, cylinder, capsule or sphere fixed to a joint; its few defining points
(:mod:`nao_kin.occlusion._kernel`) become :class:`~nao_kin.chain.SerialChain`\\ s
from the base frame with the arm joints (or the head joints) on its path
active, evaluated by the batched FK kernels.

Left out: every object fixed to the camera's own link (the camera looks out
through that shell: on the Nao the head's sphere, which contains the optical
centre, would otherwise hide everything).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from nao_kin.bodies.urdf_body import express_in
from nao_kin.body import Body
from nao_kin.chain import SerialChain
from nao_kin.errors import URDFError
from nao_kin.occlusion import _kernel


@dataclass(frozen=True, eq=False)
class Occluders:
    """The primitive shapes that may hide the marker, and how to place them.

    Build with :meth:`from_body`.

    Attributes
    ----------
    names : tuple of str
        The geometry objects kept (GeometryModel names, e.g. ``"LForeArm_0"``).
    excluded : tuple of str
        The objects fixed to the camera's link, left out.
    geometry_model : pinocchio.GeometryModel
        The whole collision model, as Pinocchio read it (coal's reference uses it).
    T_base_root : ndarray, shape (4, 4)
        The model's root frame in the body's base frame (every joint at 0);
        Pinocchio's placements ``oMg`` are in the root frame.
    kinds, firsts, owner : ndarray of int64, shape (n_shapes,)
    sizes : ndarray, shape (n_shapes, 3), m
        The kernel's shape table (a capsule is three shapes of one owner).
    """

    names: tuple[str, ...]
    excluded: tuple[str, ...]
    geometry_model: pin.GeometryModel = field(repr=False)
    T_base_root: np.ndarray = field(repr=False)
    kinds: np.ndarray = field(repr=False)
    firsts: np.ndarray = field(repr=False)
    sizes: np.ndarray = field(repr=False)
    owner: np.ndarray = field(repr=False)
    _point_chains: tuple = field(repr=False)  # (SerialChain, "arm" | "head") per point

    @classmethod
    def from_body(cls, body: Body) -> Occluders:
        """Read ``body``'s collision geometry.

        Raises
        ------
        URDFError
            If the URDF's collision geometry cannot be read, holds a shape
            other than a box, cylinder, capsule or sphere, or an object moved
            by both arm and head joints.
        """
        model = body.model
        try:
            gm = pin.buildGeomFromUrdf(model, str(body.urdf_path), pin.COLLISION,
                                       package_dirs=[str(d) for d in body.package_dirs])
        except (RuntimeError, ValueError) as exc:
            raise URDFError(f"cannot read the collision geometry of {str(body.urdf_path)!r}: "
                            f"{exc}") from None
        root_base = SerialChain.from_model(model, (), body.base_frame)
        T_base_root = np.eye(4)
        T_base_root[:3, :3] = root_base.end_R.T
        T_base_root[:3, 3] = -root_base.end_R.T @ root_base.end_t
        camera_joint = model.frames[model.getFrameId(body.camera_frame)].parentJoint
        names, excluded, chains = [], [], []
        kinds, firsts, sizes, owner = [], [], [], []
        for obj in gm.geometryObjects:
            if obj.parentJoint == camera_joint:
                excluded.append(obj.name)
                continue
            shapes, local_points = _primitive(obj)
            chain, side = _chain_to_joint(body, obj.parentJoint, obj.name)
            chain = express_in(T_base_root, chain)
            first = len(chains)
            for p in local_points:  # placement of the object in its joint, then the point
                chains.append((_moved(chain, obj.placement.act(p)), side))
            for kind, offset, size in shapes:
                kinds.append(kind)
                firsts.append(first + offset)
                sizes.append(size)
                owner.append(len(names))
            names.append(obj.name)
        return cls(
            names=tuple(names), excluded=tuple(excluded), geometry_model=gm,
            T_base_root=T_base_root,
            kinds=np.array(kinds, dtype=np.int64), firsts=np.array(firsts, dtype=np.int64),
            sizes=np.array(sizes, dtype=np.float64).reshape(-1, 3),
            owner=np.array(owner, dtype=np.int64), _point_chains=tuple(chains),
        )

    @property
    def n_points(self) -> int:
        """Points per frame the shapes need."""
        return len(self._point_chains)

    def points(self, qT_arm: np.ndarray, qT_head: np.ndarray) -> np.ndarray:
        """The shapes' points for a batch of frames.

        Parameters
        ----------
        qT_arm : ndarray, shape (n_arm, n), C-contiguous, rad, within the limits
        qT_head : ndarray, shape (n_head, n), C-contiguous, rad, within the limits

        Returns
        -------
        ndarray, shape (n, n_points, 3), m, base frame
        """
        n = qT_arm.shape[1]
        out = np.empty((n, self.n_points, 3))
        for k, (chain, side) in enumerate(self._point_chains):
            qT = qT_arm if side == "arm" else qT_head
            out[:, k] = chain.positions_transposed(np.ascontiguousarray(qT[: chain.n_joints]))
        return out


def _primitive(obj: pin.GeometryObject) -> tuple[list, list]:
    """The kernel's shapes ``(kind, first point, size)`` and the points in the object's frame."""
    g = obj.geometry
    name = type(g).__name__
    if name == "Sphere":
        return [(_kernel.SPHERE, 0, (g.radius, 0.0, 0.0))], [np.zeros(3)]
    if name in ("Cylinder", "Capsule"):
        h = float(g.halfLength)
        ends = [np.array([0.0, 0.0, -h]), np.array([0.0, 0.0, h])]
        shapes = [(_kernel.CYLINDER, 0, (g.radius, 2.0 * h, 0.0))]
        if name == "Capsule":
            shapes += [(_kernel.SPHERE, k, (g.radius, 0.0, 0.0)) for k in (0, 1)]
        return shapes, ends
    if name == "Box":
        half = np.asarray(g.halfSide, dtype=float)
        return [(_kernel.BOX, 0, tuple(half))], [np.zeros(3), *np.eye(3)]
    raise URDFError(f"collision geometry {obj.name!r} is a {name}; occlusion handles boxes, "
                    f"cylinders, capsules and spheres only (give the URDF primitive "
                    f"collision shapes)")


def _chain_to_joint(body: Body, joint_id: int, what: str) -> tuple[SerialChain, str]:
    """The chain from the base frame to joint ``joint_id``'s frame, and the joints it takes."""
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
    return _moved(chain, inv.translation, inv.rotation), side


def _joint_frame(model: pin.Model, joint_id: int) -> int:
    """A frame of the model attached to joint ``joint_id`` (its JOINT frame, or the universe)."""
    for k, f in enumerate(model.frames):
        if f.parentJoint == joint_id and (f.type == pin.FrameType.JOINT or joint_id == 0):
            return k
    raise URDFError(f"the model has no frame on joint {model.names[joint_id]!r}")


def _moved(chain: SerialChain, p: np.ndarray, R: np.ndarray | None = None) -> SerialChain:
    """``chain`` ending at point ``p`` of its end frame (and, with ``R``, rotated by it)."""
    end_t = chain.end_t + chain.end_R @ np.asarray(p, dtype=float)
    end_R = chain.end_R if R is None else chain.end_R @ R
    return dataclasses.replace(chain, end_t=np.ascontiguousarray(end_t),
                               end_R=np.ascontiguousarray(end_R))


__all__ = ["Occluders"]
