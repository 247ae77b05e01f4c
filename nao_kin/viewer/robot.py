"""A body drawn from its URDF's visual geometry, each geometry in a group that carries its pose.

The visual model is Pinocchio's (``buildGeomFromUrdf`` with the body's
package folders). Meshes (STL, OBJ, Collada) go to meshcat as their file
contents in meshcat's mesh geometries, primitives (box, cylinder, sphere,
capsule, cone) as meshcat primitives, coloured by the URDF's materials.
Poses come from Pinocchio's forward kinematics on the body's full
configuration and are expressed in the body's base frame: every placement is
multiplied by the inverse of the base frame's pose at the neutral
configuration.

meshcat replays a scene to a browser (and into the static HTML) root node
first, so an animation arrives before the objects it moves, and the browser
binds each animation track to the object then at the track's path. A later
``set_object`` at that path swaps the object and the track moves nothing.
So each visual geometry is drawn at ``<body>/visuals/<name>/shape`` (a
capsule adds ``cap_top`` and ``cap_bottom``), and placed through the group
``<body>/visuals/<name>``, which no ``set_object`` replaces: animations play
in static files and in browsers that connect late. The shapes' own
transforms carry what is fixed: the mesh scale, and the turn from three.js's
y-axis cylinders to the URDF's z-axis ones. Group poses stay rigid (meshcat's
animation tracks hold a position and a quaternion only).
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from nao_kin.body import Body
from nao_kin.errors import InputError, URDFError
from nao_kin.viewer import scene as vs

#: The child of each geometry's group that holds its (main) shape.
SHAPE = "shape"
#: The turn that takes three.js's cylinder axis (y) onto the URDF's (z).
Y_TO_Z = np.array([[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, -1.0, 0.0],
                   [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]])
#: Mesh file formats meshcat draws, by suffix (lower case).
MESH_FORMATS = (".dae", ".obj", ".stl")
_UNSAFE = re.compile(r"[^A-Za-z0-9_-]")


def node_name(name: str) -> str:
    """``name`` as one scene-tree node: characters other than ``[A-Za-z0-9_-]`` become ``_``."""
    return _UNSAFE.sub("_", name) or "_"


def visual_model(body: Body):
    """The body's visual geometry as a ``pinocchio.GeometryModel``.

    Raises
    ------
    URDFError
        If the URDF's visual geometry cannot be read (a mesh not found under
        the body's ``package_dirs``, say).
    """
    import pinocchio as pin

    try:
        return pin.buildGeomFromUrdf(
            body.model, str(body.urdf_path), pin.GeometryType.VISUAL,
            package_dirs=[str(d) for d in body.package_dirs],
        )
    except (RuntimeError, ValueError) as exc:
        raise URDFError(
            f"cannot read the visual geometry of {str(body.urdf_path)!r}: {exc}"
        ) from None


def mesh_geometry(path: str | Path):
    """A meshcat mesh geometry holding the contents of the mesh file ``path``.

    Parameters
    ----------
    path : str or Path
        An STL (binary or ASCII), OBJ or Collada (``.dae``) file; the suffix
        decides, in any case.

    Raises
    ------
    URDFError
        If the file does not exist or its format is not one meshcat draws.
    """
    import meshcat.geometry as mg

    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in MESH_FORMATS:
        raise URDFError(f"mesh {str(path)!r}: meshcat draws {', '.join(MESH_FORMATS)} files; "
                        "convert it to one of them")
    if not path.is_file():
        raise URDFError(f"mesh {str(path)!r} does not exist; check the body's package_dirs")
    loader = {".dae": mg.DaeMeshGeometry, ".obj": mg.ObjMeshGeometry,
              ".stl": mg.StlMeshGeometry}[suffix]
    return loader.from_file(str(path))


def geometry_parts(geometry_object) -> dict[str, tuple[object, np.ndarray]]:
    """The meshcat geometries of one visual geometry, each with its fixed transform.

    Parameters
    ----------
    geometry_object : pinocchio.GeometryObject

    Returns
    -------
    dict
        Child name -> ``(meshcat geometry, T (4, 4))``, ``T`` the part in the
        geometry's frame, mesh scale included.

    Raises
    ------
    URDFError
        For a shape the viewer does not draw, or a mesh it cannot read.
    """
    import meshcat.geometry as mg

    g = geometry_object.geometry
    kind = type(g).__name__
    scale = np.diag(np.append(np.asarray(geometry_object.meshScale, dtype=float), 1.0))
    if kind == "Box":
        parts = {SHAPE: (mg.Box((2.0 * np.asarray(g.halfSide)).tolist()), np.eye(4))}
    elif kind == "Sphere":
        parts = {SHAPE: (mg.Sphere(float(g.radius)), np.eye(4))}
    elif kind == "Cylinder":
        parts = {SHAPE: (mg.Cylinder(2.0 * g.halfLength, float(g.radius)), Y_TO_Z)}
    elif kind == "Cone":
        cone = mg.Cylinder(2.0 * g.halfLength, radiusTop=0.0, radiusBottom=float(g.radius))
        parts = {SHAPE: (cone, Y_TO_Z)}
    elif kind == "Capsule":
        h, r = float(g.halfLength), float(g.radius)
        parts = {SHAPE: (mg.Cylinder(2.0 * h, r), Y_TO_Z),
                 "cap_top": (mg.Sphere(r), vs.translation([0.0, 0.0, h])),
                 "cap_bottom": (mg.Sphere(r), vs.translation([0.0, 0.0, -h]))}
    elif Path(geometry_object.meshPath).suffix.lower() in MESH_FORMATS:
        parts = {SHAPE: (mesh_geometry(geometry_object.meshPath), np.eye(4))}
    else:
        raise URDFError(
            f"visual geometry {geometry_object.name!r} is a {kind} "
            f"({geometry_object.meshPath!r}); the viewer draws boxes, cylinders, spheres, "
            f"capsules, cones and {'/'.join(MESH_FORMATS)} meshes"
        )
    return {child: (geom, scale @ T) for child, (geom, T) in parts.items()}


def check_head(body: Body, q_head: object, clip: bool) -> np.ndarray:
    """``body.check_head(q_head, clip)``; a body with a fixed camera takes no head angles.

    Raises
    ------
    InputError, JointLimitError
    """
    if not body.has_head:
        raise InputError(f"body {body.name!r} has a fixed camera and no head joints; "
                         "leave the head angles out (None)")
    return body.check_head(q_head, clip)


def camera_pose(body: Body, q_head: np.ndarray) -> np.ndarray:
    """``T_base_cam`` at checked head angles ``q_head`` (..., n_head): ``(..., 4, 4)``.

    A fixed camera's pose is the end of its chain (no joints), repeated.
    """
    if body.has_head:
        return body.camera_pose(q_head)
    chain = body.chain(body.camera_frame)
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = chain.end_R, chain.end_t
    return np.broadcast_to(T, np.shape(q_head)[:-1] + (4, 4)).copy()


def material(rgba: object):
    """A meshcat Phong material of the URDF colour ``rgba`` (4 floats; alpha < 1: transparent)."""
    import meshcat.geometry as mg

    rgba = np.clip(np.asarray(rgba, dtype=float), 0.0, 1.0)
    if rgba[3] < 1.0:
        return mg.MeshPhongMaterial(color=vs.rgb_int(rgba[:3]), transparent=True,
                                    opacity=float(rgba[3]))
    return mg.MeshPhongMaterial(color=vs.rgb_int(rgba[:3]))


class RobotDrawing:
    """A body's visual geometry, posed in its base frame, as meshcat scene nodes.

    Parameters
    ----------
    body : Body

    Attributes
    ----------
    body : Body
    root : str
        The scene node of the robot (below ``/meshcat``): the body's name.
    paths : list of str
        The group of each visual geometry, ``<root>/visuals/<name>``.
    T_base_world : ndarray, shape (4, 4)
        The inverse of the base frame's pose at the neutral configuration.

    Raises
    ------
    URDFError
        If the visual geometry cannot be read.
    """

    def __init__(self, body: Body) -> None:
        import pinocchio as pin

        self.body = body
        self.root = node_name(body.name)
        self.visual = visual_model(body)
        self._data = body.model.createData()
        self._geometry_data = pin.GeometryData(self.visual)
        base = body.model.getFrameId(body.base_frame)
        if base >= body.model.nframes:
            raise URDFError(f"the URDF of {body.name!r} has no base frame {body.base_frame!r}")
        pin.forwardKinematics(body.model, self._data, pin.neutral(body.model))
        pin.updateFramePlacements(body.model, self._data)
        self.T_base_world = self._data.oMf[base].inverse().homogeneous
        names: dict[str, int] = {}
        self.paths = []
        for g in self.visual.geometryObjects:
            name = node_name(g.name)
            names[name] = names.get(name, 0) + 1
            if names[name] > 1:
                name = f"{name}_{names[name] - 1}"
            self.paths.append(f"{self.root}/visuals/{name}")
        self._moving = np.array([g.parentJoint != 0 for g in self.visual.geometryObjects])

    def draw(self, vis) -> None:
        """Send every geometry to the meshcat visualizer ``vis`` (once), posed as last computed."""
        for path, g in zip(self.paths, self.visual.geometryObjects, strict=True):
            look = material(g.meshColor)
            for child, (geometry, T) in geometry_parts(g).items():
                node = vis[f"{path}/{child}"]
                node.set_object(geometry, look)
                if not np.array_equal(T, np.eye(4)):
                    node.set_transform(T)
        self.display(vis, None)

    def placements(self, q: np.ndarray | None = None,
                   moving_only: bool = False) -> list[tuple[str, np.ndarray]]:
        """(group path, pose (4, 4) in the base frame) of each visual geometry.

        Parameters
        ----------
        q : ndarray, shape (model.nq,), optional
            A full configuration (:meth:`Body.full_configuration`); the last
            one by default.
        moving_only : bool
            Leave out the geometry fixed to the model's root (for animations).
        """
        import pinocchio as pin

        if q is not None:
            pin.forwardKinematics(self.body.model, self._data, q)
        pin.updateGeometryPlacements(self.body.model, self._data, self.visual,
                                     self._geometry_data)
        out = []
        for i, path in enumerate(self.paths):
            if moving_only and not self._moving[i]:
                continue
            out.append((path, self.T_base_world @ self._geometry_data.oMg[i].homogeneous))
        return out

    def display(self, vis, q: np.ndarray | None) -> None:
        """Pose every group at the full configuration ``q`` (the last one when None)."""
        for path, T in self.placements(q):
            vis[path].set_transform(T)

    def colors(self) -> np.ndarray:
        """The distinct colours of the robot's materials, most used first, shape (k, 3)."""
        rgb = np.clip([np.asarray(g.meshColor[:3], dtype=float)
                       for g in self.visual.geometryObjects], 0.0, 1.0)
        rgb = np.round(np.asarray(rgb).reshape(-1, 3), 3)
        unique, counts = np.unique(rgb, axis=0, return_counts=True)
        return unique[np.argsort(-counts, kind="stable")]

    def box_corners(self, q: np.ndarray | None = None) -> np.ndarray:
        """The corners of each geometry's bounding box, base frame, shape (n_geom, 8, 3), m."""
        signs = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)])
        out = []
        for (_, T), g in zip(self.placements(q), self.visual.geometryObjects, strict=True):
            g.geometry.computeLocalAABB()
            lo = np.asarray(g.geometry.aabb_local.min_, dtype=float)
            hi = np.asarray(g.geometry.aabb_local.max_, dtype=float)
            local = lo + signs * (hi - lo)
            out.append(local @ T[:3, :3].T + T[:3, 3])
        return np.array(out).reshape(-1, 8, 3)

    def near_arm_and_head(self) -> np.ndarray:
        """Which geometries the default view frames: the base link's, the arm's and the head's.

        Returns
        -------
        ndarray of bool, shape (n_geom,)
            True for geometry on the base frame's link and for geometry moved
            by an arm or head joint (a humanoid's legs and other arm: False).
        """
        model = self.body.model
        chain = {model.getJointId(n) for n in self.body.arm_joints + self.body.head_joints}
        base_joint = model.frames[model.getFrameId(self.body.base_frame)].parentJoint
        keep = []
        for g in self.visual.geometryObjects:
            support = set(model.supports[g.parentJoint])
            keep.append(g.parentJoint == base_joint or bool(chain & support))
        return np.array(keep, dtype=bool)
