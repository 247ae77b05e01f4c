"""The body's collision geometry as the occlusion kernel sees it: primitives moved by chains.

:class:`Occluders` reads the URDF's collision elements through Pinocchio
(``pin.buildGeomFromUrdf(..., pin.COLLISION)``), so that the sizes and
placements are the GeometryModel's, never retyped. Each geometry object is
a box, cylinder, capsule or sphere fixed to a joint; its few defining points
(:mod:`nao_kin.occlusion._segment`) are kept in the frame of the last arm joint
moving them (or in the base frame, when no joint moves them), and the kernel
places them per frame from one pass down the arm's chain
(:func:`~nao_kin.occlusion._placement.place_points`).

Objects moved by head joints (other than those fixed to the camera's link)
cannot be placed before the head's posture is known: they are kept apart
(``head_*`` arrays), each with its own short chain of head joints, and the
kernel moves the line of sight into the object's frame at the frame's head
posture instead (:func:`nao_kin.occlusion._placement.object_pose`).

Mesh objects (the example-robot-data bodies) are replaced by the oriented box
around their vertices (:mod:`nao_kin.collision_geometry.standin`); the stored
``geometry_model`` holds those boxes, so coal's reference sees the same
geometry.

Left out: every object fixed to the camera's own link (the camera looks out
through that shell: on the Nao the head's sphere, which contains the optical
centre, would otherwise hide everything); and every object moved by all the
arm joints (rigid with the marker) whose shape contains the marker's centre:
the example-robot-data bodies' markers are frames inside the hand, modelled
as seen from every side (an LED, a ball), so the hand's shell around them
does not hide them; the rest of the hand still does. The Nao's marker lies
outside its hand box, which is kept.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from nao_kin.bodies.urdf_body import express_in
from nao_kin.body import Body
from nao_kin.chain import SerialChain
from nao_kin.collision_geometry import (
    base_from_root,
    chain_to_joint,
    check_prefixes,
    moved,
    read_collision_geometry,
)
from nao_kin.errors import URDFError
from nao_kin.occlusion import _kernel, _placement, _segment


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
        The kernel's shape table of the objects placed before the loop (moved
        by arm joints, or by none) (a capsule is three shapes of one owner).
    head_kinds, head_firsts, head_owner, head_object : ndarray of int64, shape (n_head_shapes,)
    head_sizes : ndarray, shape (n_head_shapes, 3), m
        The same for the objects moved by head joints; ``head_firsts`` index
        ``head_points`` and ``head_object`` the rows of the ``head_chain_*`` arrays.
    head_points : ndarray, shape (n_head_points, 3), m
        Their points in their own object frame (constant).
    head_chain_R, head_chain_t, head_chain_axes : ndarray, shapes (n_head_objects, 2, 3, 3),
        (n_head_objects, 2, 3), (n_head_objects, 2, 3)
        Each head object's chain from the base frame (as
        :class:`~nao_kin.chain.SerialChain` stores it; padded to two joints).
    head_chain_n : ndarray of int64, shape (n_head_objects,)
        Its number of head joints (1: the pan joint; 2: pan and tilt).
    head_end_R, head_end_t : ndarray, shapes (n_head_objects, 3, 3), (n_head_objects, 3)
        The object's frame in its last head joint's frame.
    arm_R, arm_t, arm_axes : ndarray, shapes (n_arm_used, 3, 3), (n_arm_used, 3), (n_arm_used, 3)
        The arm's chain from the base frame through the joints that move a
        shape (as :class:`~nao_kin.chain.SerialChain` stores it).
    point_depth : ndarray of int64, shape (n_points,)
        How many of those joints move each point (0: a fixed point).
    point_local : ndarray, shape (n_points, 3), m
        Each point in its last joint's frame (in the base frame at depth 0).
    moving_points : ndarray of int64, shape (n_moving,)
        The points of depth > 0.
    bound_r : ndarray, shape (n_shapes,), m
        Each shape's bounding radius around its centre (the cheap rejection).
    behind_marker : ndarray of bool, shape (n_shapes,)
        The shapes rigid with the marker that lie wholly behind its plane
        (the Nao's hand box): no line of sight from in front of the marker
        (the viewing-angle gate passed) can meet them, so the loop skips them.
    shape_depth : ndarray of int64, shape (n_shapes,)
        How many arm joints move each shape (its points' depth).
    shape_moves : ndarray of bool, shape (n_shapes,)
        ``shape_depth > 0``: the shapes the arm moves.
    centre_local : ndarray, shape (n_shapes, 3), m
        Each shape's bounding centre in its last joint's frame (base frame
        for the fixed ones), the centre ``bound_r`` is around.
    arm_kinds : ndarray of int64, shape (n_arm_used,)
        The arm chain's joint kinds for the batched position kernel
        (:attr:`~nao_kin.chain.SerialChain.kinds`).
    volume_ratios : dict of str to float
        For each mesh replaced by its box: box volume over mesh hull volume.
    """

    names: tuple[str, ...]
    excluded: tuple[str, ...]
    geometry_model: pin.GeometryModel = field(repr=False)
    T_base_root: np.ndarray = field(repr=False)
    kinds: np.ndarray = field(repr=False)
    firsts: np.ndarray = field(repr=False)
    sizes: np.ndarray = field(repr=False)
    owner: np.ndarray = field(repr=False)
    head_kinds: np.ndarray = field(repr=False)
    head_firsts: np.ndarray = field(repr=False)
    head_sizes: np.ndarray = field(repr=False)
    head_owner: np.ndarray = field(repr=False)
    head_object: np.ndarray = field(repr=False)
    head_points: np.ndarray = field(repr=False)
    head_chain_R: np.ndarray = field(repr=False)
    head_chain_t: np.ndarray = field(repr=False)
    head_chain_axes: np.ndarray = field(repr=False)
    head_chain_n: np.ndarray = field(repr=False)
    head_end_R: np.ndarray = field(repr=False)
    head_end_t: np.ndarray = field(repr=False)
    arm_R: np.ndarray = field(repr=False)
    arm_t: np.ndarray = field(repr=False)
    arm_axes: np.ndarray = field(repr=False)
    point_depth: np.ndarray = field(repr=False)
    point_local: np.ndarray = field(repr=False)
    moving_points: np.ndarray = field(repr=False)
    bound_r: np.ndarray = field(repr=False)
    behind_marker: np.ndarray = field(repr=False)
    shape_depth: np.ndarray = field(repr=False)
    shape_moves: np.ndarray = field(repr=False)
    centre_local: np.ndarray = field(repr=False)
    arm_kinds: np.ndarray = field(repr=False)
    volume_ratios: dict = field(repr=False)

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
        gm, ratios = read_collision_geometry(body)
        T_base_root = base_from_root(body)
        camera_joint = model.frames[model.getFrameId(body.camera_frame)].parentJoint
        around_marker = _around_marker(body, gm)
        names, excluded, chains, behind = [], [], [], []
        arm_table, head_table = _Table(), _Table()
        head_points, head_chains = [], []
        for obj in gm.geometryObjects:
            shapes, local_points = _primitive(obj)
            chain, side = chain_to_joint(body, obj.parentJoint, obj.name)
            if obj.parentJoint == camera_joint or (
                    obj.name in around_marker and chain.joint_names == tuple(body.arm_joints)):
                excluded.append(obj.name)
                continue
            chain = express_in(T_base_root, chain)
            if side == "head":  # placed in the loop: the object's frame, points in it
                head_table.add(shapes, len(head_points), len(names), len(head_chains))
                head_points.extend(local_points)
                head_chains.append(moved(chain, obj.placement.translation,
                                          obj.placement.rotation))
            else:
                arm_table.add(shapes, len(chains), len(names), 0)
                behind.extend([_behind_marker(body, obj)] * len(shapes))
                for p in local_points:  # placement of the object in its joint, then the point
                    chains.append(moved(chain, obj.placement.act(p)))
            names.append(obj.name)
        table = arm_table.arrays("")
        points = _arm_point_arrays(chains)
        depth = points["point_depth"][table["firsts"]]
        return cls(
            names=tuple(names), excluded=tuple(excluded), geometry_model=gm,
            T_base_root=T_base_root, **table, **head_table.arrays("head_"),
            head_points=np.array(head_points, dtype=np.float64).reshape(-1, 3),
            **_head_chain_arrays(head_chains), **points,
            bound_r=_segment.bound_radii(table["kinds"], table["sizes"]),
            behind_marker=np.array(behind, dtype=np.bool_), shape_depth=depth,
            shape_moves=depth > 0, volume_ratios=ratios,
            centre_local=_segment.shape_centres(table["kinds"], table["firsts"],
                                                points["point_local"]),
        )

    @property
    def n_points(self) -> int:
        """Points per frame the arm's (and the fixed) shapes need."""
        return int(self.point_depth.shape[0])

    def arrays(self) -> _kernel.OccluderArrays:
        """The tables as the kernels take them (:class:`~._kernel.OccluderArrays`)."""
        return _kernel.OccluderArrays(
            self.kinds, self.firsts, self.sizes, self.owner, self.head_kinds,
            self.head_firsts, self.head_sizes, self.head_owner, self.head_object,
            self.head_points.reshape(1, -1, 3), self.head_chain_R, self.head_chain_t,
            self.head_chain_axes, self.head_chain_n, self.head_end_R, self.head_end_t,
            self.arm_R, self.arm_t, self.arm_axes,
            _placement.joint_specs(self.arm_R, self.arm_axes), self.point_depth, self.point_local,
            self.moving_points, self.bound_r, self.behind_marker, self.shape_moves,
            np.flatnonzero(self.shape_moves).astype(np.int64), self.shape_depth,
            self.centre_local, self.arm_kinds)


class _Table:
    """A shape table being filled: kind, first point, size, owner and object per shape."""

    def __init__(self) -> None:
        self.kinds, self.firsts, self.sizes, self.owner, self.objects = [], [], [], [], []

    def add(self, shapes: list, first: int, owner: int, obj: int) -> None:
        for kind, offset, size in shapes:
            self.kinds.append(kind)
            self.firsts.append(first + offset)
            self.sizes.append(size)
            self.owner.append(owner)
            self.objects.append(obj)

    def arrays(self, prefix: str) -> dict:
        ints = {"kinds": self.kinds, "firsts": self.firsts, "owner": self.owner}
        if prefix:
            ints["object"] = self.objects
        out = {prefix + k: np.array(v, dtype=np.int64) for k, v in ints.items()}
        out[prefix + "sizes"] = np.array(self.sizes, dtype=np.float64).reshape(-1, 3)
        return out


def _head_chain_arrays(chains: list[SerialChain]) -> dict:
    """The head objects' chains as padded arrays (identity rotation, zero axis past the end)."""
    k = len(chains)
    R = np.broadcast_to(np.eye(3), (k, 2, 3, 3)).copy()
    t, axes = np.zeros((k, 2, 3)), np.zeros((k, 2, 3))
    for i, c in enumerate(chains):
        m = c.n_joints
        R[i, :m], t[i, :m], axes[i, :m] = c.fixed_R, c.fixed_t, c.axes
    return {"head_chain_R": R, "head_chain_t": t, "head_chain_axes": axes,
            "head_chain_n": np.array([c.n_joints for c in chains], dtype=np.int64),
            "head_end_R": np.array([c.end_R for c in chains], dtype=np.float64).reshape(k, 3, 3),
            "head_end_t": np.array([c.end_t for c in chains], dtype=np.float64).reshape(k, 3)}


def _arm_point_arrays(chains: list[SerialChain]) -> dict:
    """The points' chains as one arm chain (the deepest), a depth and a local point each.

    Every point's chain runs through the first arm joints in order
    (:func:`nao_kin.collision_geometry.chain_to_joint`), so it is a prefix of the deepest one.
    """
    deepest = max(chains, key=lambda c: c.n_joints, default=None)
    m = 0 if deepest is None else deepest.n_joints
    if deepest is not None:
        check_prefixes(chains, deepest, "the collision point of")
    depth = np.array([c.n_joints for c in chains], dtype=np.int64)
    local = np.array([c.end_t for c in chains], dtype=np.float64).reshape(-1, 3)
    fixed_R = deepest.fixed_R if m else np.zeros((0, 3, 3))
    fixed_t = deepest.fixed_t if m else np.zeros((0, 3))
    axes = deepest.axes if m else np.zeros((0, 3))
    kinds = deepest.kinds if m else np.zeros(0, dtype=np.int64)
    return {"arm_kinds": np.ascontiguousarray(kinds, dtype=np.int64),
            "arm_R": np.ascontiguousarray(fixed_R, dtype=np.float64),
            "arm_t": np.ascontiguousarray(fixed_t, dtype=np.float64),
            "arm_axes": np.ascontiguousarray(axes, dtype=np.float64),
            "point_depth": depth, "point_local": local,
            "moving_points": np.flatnonzero(depth > 0).astype(np.int64)}


def _primitive(obj: pin.GeometryObject) -> tuple[list, list]:
    """The kernel's shapes ``(kind, first point, size)`` and the points in the object's frame."""
    g = obj.geometry
    name = type(g).__name__
    if name == "Sphere":
        return [(_segment.SPHERE, 0, (g.radius, 0.0, 0.0))], [np.zeros(3)]
    if name in ("Cylinder", "Capsule"):
        h = float(g.halfLength)
        ends = [np.array([0.0, 0.0, -h]), np.array([0.0, 0.0, h])]
        shapes = [(_segment.CYLINDER, 0, (g.radius, 2.0 * h, 0.0))]
        if name == "Capsule":
            shapes += [(_segment.SPHERE, k, (g.radius, 0.0, 0.0)) for k in (0, 1)]
        return shapes, ends
    if name == "Box":
        half = np.asarray(g.halfSide, dtype=float)
        return [(_segment.BOX, 0, tuple(half))], [np.zeros(3), *np.eye(3)]
    raise URDFError(f"collision geometry {obj.name!r} is a {name}; occlusion handles boxes, "
                    f"cylinders, capsules, spheres and meshes only (give the URDF primitive "
                    f"collision shapes)")


#: How far behind the marker's plane every corner of a shape must lie to skip it (m).
BEHIND_MARGIN_M = 1e-6


def _half_extents(obj: pin.GeometryObject) -> np.ndarray:
    """Half sides of a box around the primitive, centred on the object's frame (m)."""
    g = obj.geometry
    name = type(g).__name__
    if name == "Box":
        return np.asarray(g.halfSide, dtype=float)
    if name == "Sphere":
        return np.full(3, float(g.radius))
    r, h = float(g.radius), float(g.halfLength)  # Cylinder, Capsule (along z)
    return np.array([r, r, h + (r if name == "Capsule" else 0.0)])


def _behind_marker(body: Body, obj: pin.GeometryObject) -> bool:
    """Whether ``obj`` is rigid with the marker and wholly behind the marker's plane.

    Only for a marker with a normal (its frame's +z): every corner of the
    box around the primitive, in the marker frame, has z below
    ``-BEHIND_MARGIN_M``. A segment from a point in front of that plane to
    the marker then never meets the object.
    """
    model = body.model
    frame = model.frames[model.getFrameId(body.marker_frame)]
    if not body.marker_has_normal or obj.parentJoint != frame.parentJoint:
        return False
    signs = np.array(np.meshgrid([-1, 1], [-1, 1], [-1, 1])).reshape(3, -1).T
    corners = signs * _half_extents(obj)  # object frame
    in_joint = corners @ obj.placement.rotation.T + obj.placement.translation
    in_marker = (in_joint - frame.placement.translation) @ frame.placement.rotation
    return bool(np.max(in_marker[:, 2]) < -BEHIND_MARGIN_M)


def _around_marker(body: Body, gm: pin.GeometryModel) -> set[str]:
    """The objects whose shape contains the marker's centre at the arm's rest posture."""
    model = body.model
    data, gdata = model.createData(), gm.createData()
    q = body.full_configuration(body.rest_posture_rad,
                                np.zeros(body.n_head) if body.has_head else None)
    pin.forwardKinematics(model, data, q)
    pin.updateGeometryPlacements(model, data, gm, gdata, q)
    marker = pin.updateFramePlacement(model, data, model.getFrameId(body.marker_frame))
    inside = set()
    for k, obj in enumerate(gm.geometryObjects):
        p = gdata.oMg[k].actInv(marker.translation)
        g = obj.geometry
        name = type(g).__name__
        if name == "Box":
            hit = bool((np.abs(p) <= np.asarray(g.halfSide)).all())
        elif name == "Sphere":
            hit = bool(np.linalg.norm(p) <= g.radius)
        elif name in ("Cylinder", "Capsule"):
            h = float(g.halfLength)
            axial = abs(p[2]) if name == "Cylinder" else 0.0
            radial = np.hypot(p[0], p[1]) if name == "Cylinder" else np.linalg.norm(
                p - np.array([0.0, 0.0, np.clip(p[2], -h, h)]))
            hit = bool(axial <= h and radial <= g.radius)
        else:
            hit = False
        if hit:
            inside.add(obj.name)
    return inside


__all__ = ["Occluders"]
