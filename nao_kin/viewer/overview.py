"""What a scene holds, for its default view and its legend: each overlay's extent and colours.

An :class:`Overview` keeps points that stand for the body (the corners of
its upper body's geometry at rest and the arm's babbling workspace), up to
:data:`MAX_POINTS` of each overlay drawn, and each overlay's legend entry.
From them follow the default camera
(:func:`nao_kin.viewer.framing.frame_points` of all those points, unless a
camera was set) and the legend (the robot first, then the overlays in the
order they were drawn); :meth:`Overview.send` puts both into the scene.
"""

from __future__ import annotations

import numpy as np

from nao_kin.viewer import framing
from nao_kin.viewer import legend as lg
from nao_kin.viewer import scene as vs
from nao_kin.viewer.robot import RobotDrawing

#: The background, a vertical gradient (RGB in [0, 1]): meshcat's grey.
BACKGROUND_TOP = (0.98, 0.98, 0.98)
BACKGROUND_BOTTOM = (0.80, 0.80, 0.80)


#: At most this many points of each overlay are kept for the framing.
MAX_POINTS = 2048


class Overview:
    """The extents and legend entries of a scene, and the camera they give.

    Parameters
    ----------
    robot : RobotDrawing
        The drawn body, at the posture the scene opens on.

    Attributes
    ----------
    body_points : ndarray, shape (n, 3), m
        The body as the view frames it: the bounding-box corners of the
        geometry of its base link, arm and head
        (:meth:`RobotDrawing.near_arm_and_head`) and its arm's babbling
        workspace (:func:`framing.workspace_points`).
    floor_box : ndarray, shape (2, 3), m
        ``[lo, hi]`` of all of the robot's geometry (where a floor goes).
    side : float
        The workspace's mean y: the arm's side (+ left).
    workspace_centre : ndarray, shape (3,), m
        The centre of the workspace's bounding box.
    size_m : float
        The longest side of that box, m: the scale of the default sizes.
    camera : tuple of two ndarray (3,), or None
        The camera set by hand (position, target); None frames the scene.
    """

    def __init__(self, robot: RobotDrawing) -> None:
        workspace = framing.workspace_points(robot.body)
        corners = robot.box_corners()
        upper = corners[robot.near_arm_and_head()].reshape(-1, 3)
        self.body_points = np.vstack([upper, workspace])
        self.floor_box = np.stack(framing.bounds(corners))
        self.side = float(np.mean(workspace[:, 1]))
        self.workspace_centre = np.mean(framing.bounds(workspace), axis=0)
        self.size_m = float(np.max(np.ptp(workspace, axis=0)))
        self.camera: tuple[np.ndarray, np.ndarray] | None = None
        self._robot_entry = lg.swatch_entry(f"robot ({robot.body.name})",
                                            robot.colors()[: lg.MAX_SWATCHES])
        self._points: dict[str, np.ndarray] = {}
        self._entries: dict[str, dict] = {}
        self._sent: list[dict] | None = None

    def add(self, name: str, points: np.ndarray | None, entry: dict) -> None:
        """Overlay ``name`` spans ``points`` ((n, 3), m; None: not framed) and shows ``entry``."""
        if points is None:
            self._points.pop(name, None)
        else:
            self._points[name] = _thinned(points)
        self._entries[name] = entry

    def widen(self, name: str, points: np.ndarray) -> None:
        """Overlay ``name`` also spans ``points`` ((n, 3), m): where an animation takes it."""
        more = [self._points[name]] if name in self._points else []
        self._points[name] = _thinned(np.vstack([*more, np.asarray(points).reshape(-1, 3)]))

    def drop(self, name: str) -> None:
        """Overlay ``name`` is gone."""
        self._points.pop(name, None)
        self._entries.pop(name, None)

    def framed(self) -> tuple[np.ndarray, np.ndarray]:
        """The default camera (position, target) for the body and every overlay, m."""
        return framing.frame_points(np.vstack([self.body_points, *self._points.values()]),
                                    self.side)

    def entries(self) -> list[dict]:
        """The legend: the robot, then each overlay in drawing order."""
        return [self._robot_entry, *self._entries.values()]

    def set_camera(self, position: object | None, target: object | None) -> None:
        """Keep a camera set by hand; with neither argument, frame the scene again.

        A missing ``position`` is the framed one moved with ``target``; a
        missing ``target`` is the framed centre.

        Raises
        ------
        InputError
            If a point is not of shape (3,), or the two coincide.
        """
        if position is None and target is None:
            self.camera = None
            return
        framed_position, framed_target = self.framed()
        target = framed_target if target is None else np.asarray(target, dtype=float)
        if position is None:
            position = target + (framed_position - framed_target)
        framing.meshcat_camera_offset(position, target)  # checks them
        self.camera = (np.asarray(position, dtype=float), np.asarray(target, dtype=float))

    def set_stage(self, vis) -> None:
        """The background (:data:`BACKGROUND_TOP` to :data:`BACKGROUND_BOTTOM`), no axes, a floor.

        meshcat's floor grid (20 m, 0.5 m cells) goes under the robot, scaled
        by a power of ten near a fifth of the robot's size (2 m, 5 cm cells
        for the Nao), and hidden: the controls' ``Grid`` box shows it.
        """
        vis["/Background"].set_property("top_color", list(BACKGROUND_TOP))
        vis["/Background"].set_property("bottom_color", list(BACKGROUND_BOTTOM))
        vis["/Axes"].set_property("visible", False)
        lo, hi = self.floor_box
        centre = np.mean(framing.bounds(self.body_points), axis=0)
        scale = float(10.0 ** np.round(np.log10(max(hi - lo) / 5.0)))
        vis["/Grid"].set_property("visible", False)
        vis["/Grid"].set_property("position", [float(centre[0]), float(centre[1]), float(lo[2])])
        vis["/Grid"].set_property("scale", [scale, scale, scale])

    def send(self, vis) -> None:
        """Put the camera (framed, or the one set) and the legend (when changed) into ``vis``."""
        position, target = self.framed() if self.camera is None else self.camera
        offset = framing.meshcat_camera_offset(position, target)
        vis["/Cameras/default"].set_transform(vs.translation(target))
        vis["/Cameras/default/rotated/<object>"].set_property("position", offset)
        entries = self.entries()
        if entries != self._sent:
            vis[lg.LEGEND_PATH].set_property(lg.PROPERTY, entries)
            self._sent = entries


def _thinned(points: np.ndarray) -> np.ndarray:
    """Every k-th of ``points`` ((n, 3)), at most :data:`MAX_POINTS`, and the extreme ones.

    The points lowest and highest along each axis stay, so that thinning
    keeps the bounding box of what is framed.
    """
    p = np.asarray(points, dtype=float).reshape(-1, 3)
    step = -(-len(p) // MAX_POINTS)
    if step == 1:
        return p
    extremes = p[np.concatenate([p.argmin(axis=0), p.argmax(axis=0)])]
    return np.vstack([p[::step], extremes])
