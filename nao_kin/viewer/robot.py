"""The Nao drawn by Pinocchio's ``MeshcatVisualizer``, each geometry in a group carrying its pose.

meshcat replays a scene to a browser (and into the static HTML) root node
first, so an animation arrives before the objects it moves, and the browser
binds each animation track to the object then at the track's path. A later
``set_object`` at that path swaps the object and the track moves nothing.
So each visual geometry is drawn at ``nao/visuals/<name>/shape`` and placed
through the group ``nao/visuals/<name>``, which no ``set_object`` replaces:
animations play in static files and in browsers that connect late.
"""

from __future__ import annotations

import numpy as np

from nao_kin.errors import URDFError
from nao_kin.model import NaoModel

#: Scene-tree root of the robot (below meshcat's ``/meshcat``) and the child holding geometry.
ROBOT_NODE = "nao"
SHAPE = "shape"


def robot_visualizer(nao: NaoModel, viewer):
    """Draw ``nao`` into the meshcat ``viewer``; returns the Pinocchio visualizer.

    The visual model comes from the URDF's primitives (boxes, cylinders,
    spheres) with their materials. Besides Pinocchio's ``display(q)``, the
    result has ``placements(q=None, moving_only=False)``: a list of
    ``(group path, T)`` with ``T`` of shape (4, 4), the pose of each visual
    geometry at configuration ``q`` (shape ``(model.nq,)``), for animations.

    Parameters
    ----------
    nao : NaoModel
    viewer : meshcat.Visualizer

    Raises
    ------
    URDFError
        If the URDF's visual geometry cannot be read.
    """
    import pinocchio as pin
    from pinocchio.visualize import MeshcatVisualizer
    from pinocchio.visualize.meshcat_visualizer import applyScalingOnHomegeneousTransform

    class GroupedMeshcatVisualizer(MeshcatVisualizer):
        """Geometry at ``<group>/shape``, placed through ``<group>`` (see the module docstring)."""

        def getViewerNodeName(self, geometry_object, geometry_type):  # noqa: N802 (Pinocchio's)
            return super().getViewerNodeName(geometry_object, geometry_type) + "/" + SHAPE

        def updatePlacements(self, geometry_type):  # noqa: N802 (Pinocchio's)
            for path, T in self.placements():
                self.viewer[path].set_transform(T)

        def placements(
            self, q: np.ndarray | None = None, moving_only: bool = False
        ) -> list[tuple[str, np.ndarray]]:
            """(group path, pose (4, 4)) of each visual geometry, at ``q`` or the last one."""
            if q is not None:
                pin.forwardKinematics(self.model, self.data, q)
            pin.updateGeometryPlacements(self.model, self.data, self.visual_model, self.visual_data)
            out = []
            for i, g in enumerate(self.visual_model.geometryObjects):
                if moving_only and g.parentJoint == 0:
                    continue
                M = self.visual_data.oMg[i].homogeneous
                T = applyScalingOnHomegeneousTransform(M, g.meshScale)
                out.append((self.viewerVisualGroupName + "/" + g.name, T))
            return out

    try:
        visual = pin.buildGeomFromUrdf(nao.model, str(nao.urdf_path), pin.GeometryType.VISUAL)
    except (RuntimeError, ValueError) as exc:
        path = str(nao.urdf_path)
        raise URDFError(f"cannot read the visual geometry of {path!r}: {exc}") from None
    viz = GroupedMeshcatVisualizer(nao.model, None, visual)
    viz.initViewer(viewer=viewer)
    viz.loadViewerModel(rootNodeName=ROBOT_NODE)
    return viz
