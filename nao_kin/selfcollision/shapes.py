"""The self-collision pairs and the primitive shapes they are checked on.

:class:`CollisionPairs` reads the URDF's collision geometry through Pinocchio
(``pin.buildGeomFromUrdf(..., pin.COLLISION)``), like
:class:`~nao_kin.occlusion.Occluders`, and keeps the pairs that matter when the
arm babbles: every object moved by an arm joint (on the Nao the upper arm,
forearm and hand) against every object not moved by one (torso, pelvis,
thighs, the right arm at rest, the head). Left out are the *neighbours along
the chain*: an arm object against the first link with collision geometry
above its own (links without geometry, such as the Nao's shoulder, are walked
through), i.e. the upper arm against the torso it hangs from, which touch at
the shoulder by construction.

The pairs are also registered in the GeometryModel (``addCollisionPair``),
so that ``pin.computeDistances`` / ``pin.computeCollisions`` (coal) answer on
exactly the same pairs (:mod:`nao_kin.selfcollision.reference`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pinocchio as pin

from nao_kin.bodies.urdf_body import express_in
from nao_kin.body import Body
from nao_kin.collision_geometry import (
    base_from_root,
    chain_to_joint,
    check_prefixes,
    moved,
    read_collision_geometry,
)
from nao_kin.errors import URDFError
from nao_kin.selfcollision import _kernel

#: Pairs whose kernel distance bound is within this at the middle babbling
#: posture are left out (m): the self-collision margin's default
#: (:data:`nao_kin.selfcollision.MARGIN_M`), so that the babbling start is clear.
REST_CLEARANCE_M = 0.010


@dataclass(frozen=True, eq=False)
class CollisionPairs:
    """The arm's self-collision pairs and the kernel's shape table.

    Build with :meth:`from_body`.

    Attributes
    ----------
    names : tuple of str
        GeometryModel names of the objects in the table (shape ``k`` is object ``k``).
    pairs : tuple of (str, str)
        The checked pairs (arm object, other object).
    geometry_model : pinocchio.GeometryModel
        The whole collision model with :attr:`pairs` registered (coal's reference).
    kinds, firsts : ndarray of int64, shape (n_shapes,)
    sizes : ndarray, shape (n_shapes, 3), m
    pair_a, pair_b : ndarray of int64, shape (n_pairs,)
        Shape indices of each pair.
    moved_by_head : bool
        Whether a checked object moves with the head joints.
    srdf_path : pathlib.Path or None
        The robot's SRDF whose disabled pairs were left out (None: no SRDF).
    n_srdf_disabled : int
        How many candidate pairs the SRDF disables.
    disabled_at_rest : tuple of (str, str)
        Pairs left out because they are within :data:`REST_CLEARANCE_M` (kernel
        bound) at the middle babbling posture, head at 0: the loose stand-in
        boxes of meshes touch there, as SRDF generators' "always in contact"
        pairs do; checking them would block every posture.
    """

    names: tuple[str, ...]
    pairs: tuple[tuple[str, str], ...]
    geometry_model: pin.GeometryModel = field(repr=False)
    kinds: np.ndarray = field(repr=False)
    firsts: np.ndarray = field(repr=False)
    sizes: np.ndarray = field(repr=False)
    pair_a: np.ndarray = field(repr=False)
    pair_b: np.ndarray = field(repr=False)
    moved_by_head: bool = False
    srdf_path: Path | None = None
    n_srdf_disabled: int = 0
    disabled_at_rest: tuple[tuple[str, str], ...] = ()
    _point_chains: tuple = field(repr=False, default=())  # (SerialChain, "arm" | "head")

    @classmethod
    def from_body(cls, body: Body, include_head: bool = True) -> CollisionPairs:
        """Read ``body``'s collision geometry (meshes as box stand-ins) and choose its pairs.

        ``include_head=False`` leaves out the objects moved by the head joints
        (babbling checks the arm's path before the head's tracking is known).

        Raises
        ------
        URDFError
            If the geometry cannot be read or holds a shape other than a box,
            cylinder, capsule, sphere or mesh.
        """
        model = body.model
        gm, _ = read_collision_geometry(body)
        T_base_root = base_from_root(body)
        objects = list(gm.geometryObjects)
        sides = [_side(body, o.parentJoint) for o in objects]
        has_geometry = {o.parentFrame for o in objects}
        pairs = [(a, b) for a, oa in enumerate(objects) if sides[a] == "arm"
                 for b, ob in enumerate(objects)
                 if (sides[b] == "fixed" or (sides[b] == "head" and include_head))
                 and ob.parentFrame != _neighbour(model, oa.parentFrame, has_geometry)]
        srdf = srdf_path(body)
        n_candidates = len(pairs)
        if srdf is not None:
            pairs = _srdf_kept(model, gm, pairs, srdf)
        n_srdf = n_candidates - len(pairs)
        table = _table(body, objects, sides, pairs, T_base_root)
        rest = _rest_distances(body, table, len(pairs))
        at_rest = tuple((objects[a].name, objects[b].name)
                        for (a, b), d in zip(pairs, rest, strict=True) if d <= REST_CLEARANCE_M)
        if at_rest:
            pairs = [p for p, d in zip(pairs, rest, strict=True) if d > REST_CLEARANCE_M]
            table = _table(body, objects, sides, pairs, T_base_root)
        for a, b in pairs:
            gm.addCollisionPair(pin.CollisionPair(a, b))
        return cls(
            pairs=tuple((objects[a].name, objects[b].name) for a, b in pairs),
            geometry_model=gm, srdf_path=srdf, n_srdf_disabled=n_srdf,
            disabled_at_rest=at_rest, **table,
        )

    @property
    def n_points(self) -> int:
        """Points per frame the shapes need."""
        return len(self._point_chains)

    def points(self, qT_arm: np.ndarray, qT_head: np.ndarray | None) -> np.ndarray:
        """The shapes' points for a batch of frames.

        Parameters
        ----------
        qT_arm : ndarray, shape (n_arm, n), C-contiguous, rad, within the limits
        qT_head : ndarray, shape (n_head, n), rad, or None (needs
            :attr:`moved_by_head` False)

        Returns
        -------
        ndarray, shape (n, n_points, 3), m, base frame
        """
        n = qT_arm.shape[1]
        out = np.empty((n, self.n_points, 3))
        for k, (chain, side) in enumerate(self._point_chains):
            qT = qT_arm if side == "arm" else qT_head
            if chain.n_joints == 0:
                out[:, k] = chain.end_t
            else:
                out[:, k] = chain.positions_transposed(np.ascontiguousarray(qT[: chain.n_joints]))
        return out

    def guard_tables(self) -> tuple:
        """The arm tables of :mod:`nao_kin.selfcollision._guard` (its docstring), in order.

        ``(fixed_R, fixed_t, axes, point_joints, point_t, kinds, firsts, sizes, moving,
        pair_a, pair_b)``; ``moving[s]``: whether shape ``s`` moves with the arm.

        Raises
        ------
        URDFError
            If a checked object moves with the head (build with ``include_head=False``)
            or the arm objects' chains are not prefixes of one chain.
        """
        if self.moved_by_head:
            raise URDFError("the guard's tables take no head objects; use include_head=False")
        chains = [c for c, _ in self._point_chains]
        longest = max(chains, key=lambda c: c.n_joints)
        n = longest.n_joints
        check_prefixes(chains, longest, "the arm shape point")
        point_joints = np.array([c.n_joints for c in chains], dtype=np.int64)
        point_t = np.array([c.end_t for c in chains], dtype=np.float64).reshape(-1, 3)
        moving = np.array([point_joints[f] > 0 for f in self.firsts], dtype=np.bool_)
        return (np.ascontiguousarray(longest.fixed_R.reshape(n, 3, 3)),
                np.ascontiguousarray(longest.fixed_t.reshape(n, 3)),
                np.ascontiguousarray(longest.axes.reshape(n, 3)), point_joints, point_t,
                self.kinds, self.firsts, self.sizes, moving, self.pair_a, self.pair_b)


def _side(body: Body, joint_id: int) -> str:
    """``"arm"``, ``"head"`` or ``"fixed"``: which joints move an object on ``joint_id``."""
    model = body.model
    j = joint_id
    while j > 0:
        if model.names[j] in body.arm_joints:
            return "arm"
        if model.names[j] in body.head_joints:
            return "head"
        j = model.parents[j]
    return "fixed"


def _neighbour(model: pin.Model, frame: int, has_geometry: set) -> int:
    """The first link above link ``frame`` that holds collision geometry (-1: none)."""
    f = model.frames[frame].parentFrame
    while f > 0:
        if model.frames[f].type == pin.FrameType.BODY and f in has_geometry:
            return f
        f = model.frames[f].parentFrame
    return -1


def _primitive(obj: pin.GeometryObject) -> tuple[int, list, tuple]:
    """The kernel's kind, the points in the object's frame and the sizes."""
    g = obj.geometry
    name = type(g).__name__
    if name == "Sphere":
        return _kernel.SPHERE, [np.zeros(3)], (g.radius, 0.0, 0.0)
    if name == "Cylinder":
        return _kernel.CYLINDER, [np.zeros(3), *np.eye(3)], (g.radius, float(g.halfLength), 0.0)
    if name == "Capsule":
        h = float(g.halfLength)
        return (_kernel.CAPSULE, [np.array([0.0, 0.0, -h]), np.array([0.0, 0.0, h])],
                (g.radius, 0.0, 0.0))
    if name == "Box":
        return _kernel.BOX, [np.zeros(3), *np.eye(3)], tuple(float(v) for v in g.halfSide)
    raise URDFError(f"collision geometry {obj.name!r} is a {name}; self-collision handles "
                    f"boxes, cylinders, capsules and spheres only (give the URDF primitive "
                    f"collision shapes)")


def _table(body: Body, objects: list, sides: list, pairs: list, T_base_root: np.ndarray
           ) -> dict:
    """The kernel's shape table of the objects in ``pairs`` (:class:`CollisionPairs` fields)."""
    used = sorted({k for p in pairs for k in p})
    names, chains, kinds, firsts, sizes = [], [], [], [], []
    for k in used:
        obj = objects[k]
        kind, local_points, size = _primitive(obj)
        chain, side = chain_to_joint(body, obj.parentJoint, obj.name)
        chain = express_in(T_base_root, chain)
        kinds.append(kind)
        firsts.append(len(chains))
        sizes.append(size)
        chains += [(moved(chain, obj.placement.act(p)), side) for p in local_points]
        names.append(obj.name)
    index = {k: used.index(k) for k in used}
    return dict(
        names=tuple(names),
        kinds=np.array(kinds, dtype=np.int64), firsts=np.array(firsts, dtype=np.int64),
        sizes=np.array(sizes, dtype=np.float64).reshape(-1, 3),
        pair_a=np.array([index[a] for a, _ in pairs], dtype=np.int64),
        pair_b=np.array([index[b] for _, b in pairs], dtype=np.int64),
        moved_by_head=any(sides[k] == "head" for k in used),
        _point_chains=tuple(chains),
    )


def _rest_distances(body: Body, table: dict, n_pairs: int) -> np.ndarray:
    """Each pair's kernel distance bound (m) at the middle babbling posture, head at 0."""
    if n_pairs == 0:
        return np.zeros(0)
    shapes = CollisionPairs(pairs=(), geometry_model=None, **table)
    middle = np.array([0.5 * (lo + hi) for lo, hi in body.babbling_ranges_rad])
    pts = shapes.points(np.ascontiguousarray(middle[:, None]),
                        np.zeros((body.n_head, 1)) if shapes.moved_by_head else None)
    k, f, z = shapes.kinds, shapes.firsts, shapes.sizes
    return np.array([_kernel.pair_distance(pts, 0, k[a], f[a], z[a], k[b], f[b], z[b])
                     for a, b in zip(shapes.pair_a, shapes.pair_b, strict=True)])


def _srdf_kept(model: pin.Model, gm: pin.GeometryModel, pairs: list, srdf: Path) -> list:
    """``pairs`` without those the SRDF's ``disable_collisions`` entries name."""
    probe = pin.GeometryModel()
    for obj in gm.geometryObjects:
        probe.addGeometryObject(obj)
    for a, b in pairs:
        probe.addCollisionPair(pin.CollisionPair(a, b))
    try:
        pin.removeCollisionPairs(model, probe, str(srdf))
    except (RuntimeError, ValueError) as exc:
        raise URDFError(f"cannot read the SRDF {str(srdf)!r}: {exc}") from None
    kept = {tuple(sorted((cp.first, cp.second))) for cp in probe.collisionPairs}
    return [p for p in pairs if tuple(sorted(p)) in kept]


def srdf_path(body: Body) -> Path | None:
    """The robot's SRDF beside its URDF, or None.

    example-robot-data keeps them in ``<package>/srdf/``; the one whose name
    (without ``.srdf``) is the longest prefix of the URDF's name is taken
    (``talos_reduced.urdf``: ``talos.srdf``). The Nao's URDF has none: its
    primitive shapes need no SRDF.
    """
    stem = Path(body.urdf_path).stem
    for parent in Path(body.urdf_path).resolve().parents[:3]:
        folder = parent / "srdf"
        if folder.is_dir():
            found = [p for p in folder.glob("*.srdf") if stem.startswith(p.stem)]
            if found:
                return max(found, key=lambda p: len(p.stem))
    return None


__all__ = ["REST_CLEARANCE_M", "CollisionPairs", "srdf_path"]
