"""Primitive stand-ins for mesh collision objects: an oriented box from the mesh's own vertices.

The example-robot-data bodies (PR2, Romeo, Talos, TIAGo) describe most links'
collision geometry as triangle meshes. The occlusion and self-collision kernels
test primitives only, so each mesh is replaced by the box around its
vertices, as Pinocchio and coal loaded them (mesh scale applied), along the
vertices' principal axes (the eigenvectors of their covariance): the box's
centre and half sizes are the middle and half range of the vertices'
coordinates along those axes. The box contains every vertex, so it hides at
least what the mesh hides; its looseness is measured by
:attr:`StandIn.volume_ratio`, the box's volume over the mesh's convex hull's.

The stand-in replaces the mesh in the GeometryModel that coal's reference
(:mod:`nao_kin.occlusion.reference`, :mod:`nao_kin.selfcollision.reference`)
queries, so the fast kernels and coal are compared on the same geometry.
"""

from __future__ import annotations

from dataclasses import dataclass

import coal
import numpy as np
import pinocchio as pin
from scipy.spatial import ConvexHull, QhullError

from nao_kin.errors import URDFError


@dataclass(frozen=True)
class StandIn:
    """The oriented box standing in for one mesh.

    Attributes
    ----------
    placement : pinocchio.SE3
        The box's frame in the mesh's frame (centre, principal axes).
    half_m : ndarray, shape (3,), m
        Half sizes along the box's x, y, z axes.
    volume_ratio : float
        Box volume over the volume of the vertices' convex hull (>= 1; inf for
        a flat mesh, whose hull has no volume).
    """

    placement: pin.SE3
    half_m: np.ndarray
    volume_ratio: float


def mesh_vertices(geometry: object, name: str) -> np.ndarray:
    """The vertices of a coal BVH mesh, shape (n, 3), m, in the mesh's frame."""
    try:
        vertices = np.array(geometry.vertices(), dtype=np.float64).reshape(-1, 3)
    except (AttributeError, RuntimeError, TypeError) as exc:
        raise URDFError(f"cannot read the vertices of mesh collision geometry {name!r}: "
                        f"{exc}") from None
    if vertices.shape[0] == 0 or not np.isfinite(vertices).all():
        raise URDFError(f"mesh collision geometry {name!r} has no usable vertices; "
                        f"give the URDF a primitive collision shape for it")
    return vertices


def oriented_box(vertices: np.ndarray) -> StandIn:
    """The box around ``vertices`` (n, 3) along their principal axes.

    Returns
    -------
    StandIn
    """
    mean = vertices.mean(axis=0)
    centred = vertices - mean
    _, axes = np.linalg.eigh(centred.T @ centred)  # columns: principal axes, ascending
    axes = axes[:, ::-1].copy()  # longest first
    if np.linalg.det(axes) < 0.0:
        axes[:, 2] = -axes[:, 2]  # a rotation, not a reflection
    local = centred @ axes
    lo, hi = local.min(axis=0), local.max(axis=0)
    half = 0.5 * (hi - lo)
    centre = mean + axes @ (0.5 * (lo + hi))
    box_volume = float(np.prod(2.0 * half))
    try:
        hull_volume = float(ConvexHull(vertices).volume)
    except (QhullError, ValueError):
        hull_volume = 0.0
    ratio = box_volume / hull_volume if hull_volume > 0.0 else float("inf")
    return StandIn(pin.SE3(axes, centre), half, ratio)


def stand_in(obj: pin.GeometryObject) -> StandIn:
    """The oriented box standing in for mesh object ``obj``."""
    return oriented_box(mesh_vertices(obj.geometry, obj.name))


def is_mesh(geometry: object) -> bool:
    """Whether a coal geometry is a triangle mesh (a BVH model)."""
    return type(geometry).__name__.startswith("BVHModel")


def with_stand_ins(gm: pin.GeometryModel) -> tuple[pin.GeometryModel, dict[str, float]]:
    """A copy of ``gm`` whose meshes are replaced by their oriented boxes.

    Returns
    -------
    geometry_model : pinocchio.GeometryModel
        Same object names, parents and order; each mesh is a ``coal.Box``
        placed at the stand-in's placement.
    volume_ratios : dict of str to float
        :attr:`StandIn.volume_ratio` per replaced object.
    """
    out = pin.GeometryModel()
    ratios = {}
    for obj in gm.geometryObjects:
        geometry, placement = obj.geometry, obj.placement
        if is_mesh(geometry):
            box = stand_in(obj)
            geometry = coal.Box(*(2.0 * box.half_m))
            placement = obj.placement * box.placement
            ratios[obj.name] = box.volume_ratio
        copy = pin.GeometryObject(obj.name, obj.parentJoint, obj.parentFrame, placement,
                                  geometry)
        out.addGeometryObject(copy)
    return out, ratios


__all__ = ["StandIn", "is_mesh", "mesh_vertices", "oriented_box", "stand_in", "with_stand_ins"]
