"""Look at a body in 3-D: its arm, babbling clouds, map lattices and pointing, in meshcat.

:class:`ArmViewer` draws any :class:`~nao_kin.body.Body` (the Nao by
default) from its URDF's visual geometry (:mod:`nao_kin.viewer.robot`), in
the body's base frame, and adds overlays from plain arrays: point clouds,
lattices (a map's units and grid edges), a target, a ray and the camera's
view frustum. It opens on a view that frames the body and what is drawn
(:mod:`nao_kin.viewer.framing`) and keeps a legend of what each colour is
(:mod:`nao_kin.viewer.legend`). It serves the scene live (open
:attr:`ArmViewer.url` in a browser) and exports it as one self-contained
HTML file.

Scene tree (below meshcat's ``/meshcat``): the robot under its body's name
(``nao``), overlays under ``overlays/<name>``. Every drawn thing is a group
node that carries its pose, its geometry in child nodes, so that animations
play in static files too (see :mod:`nao_kin.viewer.robot`).

meshcat is imported when a viewer is made, not with :mod:`nao_kin`.
"""

from __future__ import annotations

import numpy as np

from nao_kin.body import Body
from nao_kin.camera import PinholeCamera
from nao_kin.errors import InputError
from nao_kin.model import NaoModel
from nao_kin.viewer import legend as lg
from nao_kin.viewer import scene as vs
from nao_kin.viewer.animation import (
    build_animation,
    check_playback,
    check_sequences,
    empty_animation,
)
from nao_kin.viewer.canvas import Canvas
from nao_kin.viewer.overview import Overview
from nao_kin.viewer.robot import RobotDrawing, camera_pose, check_head
from nao_kin.viewer.sight_view import SightView

#: Default sizes as fractions of the arm's workspace (the longest side of the box
#: around it, :attr:`Overview.size_m`; 0.30 m for the Nao): points, lattice units
#: and the target's radius.
POINT_SIZE = 1.0 / 200.0
UNIT_SIZE = 1.0 / 80.0
TARGET_RADIUS = 1.0 / 20.0


class ArmViewer(SightView, Canvas):
    """A meshcat scene of a body and of arrays in its base frame (x forward, y left, z up).

    Parameters
    ----------
    body : Body, optional
        The body to draw (``NaoModel.load()`` by default).
    zmq_url : str, optional
        Connect to a running ``meshcat-server`` (e.g. ``tcp://127.0.0.1:6000``)
        instead of starting an embedded one. :meth:`close` then leaves that
        server running (and its live page shows no legend; static exports do).
    open : bool
        Open :attr:`url` in the default web browser.
    timeout_s : float
        How long to wait for the server to start and to answer each command.
    serve : bool
        False: start no server and open no port; the scene is kept in memory
        for :meth:`static_html` and :meth:`save_static` only (``zmq_url`` and
        ``open`` must then be left unset; :attr:`url` is None).

    Attributes
    ----------
    body : Body
    q_arm : ndarray, shape (n_arm,)
        The posture shown (rad); starts at the rest posture (zeros, clipped).
    q_head : ndarray, shape (n_head,)
        The head angles shown (rad).

    Raises
    ------
    InputError
        If ``body`` is not a :class:`~nao_kin.body.Body`.
    URDFError
        If the body's visual geometry cannot be read.
    ViewerError
        If meshcat is not installed, the server does not start, or no server
        answers at ``zmq_url``.

    See ``docs/viewer.md`` for an example and the scene layout.
    """

    def __init__(
        self,
        body: Body | None = None,
        zmq_url: str | None = None,
        open: bool = False,
        *,
        timeout_s: float = 30.0,
        serve: bool = True,
    ) -> None:
        if body is not None and not isinstance(body, Body):
            raise InputError(f"body must be a nao_kin Body (e.g. NaoModel.load()), "
                             f"got {type(body).__name__}")
        timeout_s = vs.check_positive(timeout_s, "timeout_s")
        if not serve and open:
            raise InputError("a viewer without a server (serve=False) has no page to open")
        self.body = NaoModel.load() if body is None else body
        self._robot = RobotDrawing(self.body)
        self.q_arm = np.clip(np.zeros(self.body.n_arm), self.body.arm_lower, self.body.arm_upper)
        self.q_head = np.clip(np.zeros(self.body.n_head), self.body.head_lower,
                              self.body.head_upper)
        self._animated = False
        self._sight: list[str] = []  # the overlays of the last sight()
        self._robot.placements(self.body.full_configuration(self.q_arm, self.q_head))
        super().__init__(Overview(self._robot), zmq_url, timeout_s, serve)
        try:
            with self._link.talk() as vis:
                self._robot.draw(vis)
            self.frustum()
            self.show(self.q_arm)
            self._ready = True
            self._update_view()
            if open:
                self._link.open_browser()
        except BaseException:
            self.close()
            raise

    # ------------------------------------------------------------------ robot
    def show(self, q_arm: object, q_head: object | None = None, clip: bool = False) -> None:
        """Put the arm (and head) in one posture; stops any animation.

        Parameters
        ----------
        q_arm : array-like, shape (n_arm,), rad
            In ``body.arm_joints`` order (the Nao: ``LShoulderPitch,
            LShoulderRoll, LElbowYaw, LElbowRoll``).
        q_head : array-like, shape (n_head,), rad, optional
            In ``body.head_joints`` order; the head and its frustum keep their
            angles when None.
        clip : bool
            Clamp angles to the joint limits instead of raising.

        Raises
        ------
        InputError, JointLimitError
        """
        q_arm = self._one(self.body.check_arm(q_arm, clip), "q_arm")
        if q_head is None:
            q_head = self.q_head
        else:
            q_head = self._one(check_head(self.body, q_head, clip), "q_head")
        with self._link.talk() as vis:
            if self._animated:
                vis.set_animation(empty_animation(), play=False)
                self._animated = False
            self._robot.display(vis, self.body.full_configuration(q_arm, q_head))
            self._group("frustum").set_transform(camera_pose(self.body, q_head))
        self.q_arm, self.q_head = q_arm, q_head

    def animate(
        self,
        q_arm_seq: object,
        q_head_seq: object | None = None,
        fps: float = 30.0,
        *,
        target_seq: object | None = None,
        repetitions: int = 1,
        play: bool = True,
        clip: bool = False,
    ) -> None:
        """Play postures as a meshcat animation (the browser's Animations panel replays it).

        Parameters
        ----------
        q_arm_seq : array-like, shape (n_frames, n_arm), rad
        q_head_seq : array-like, shape (n_frames, n_head) or (n_head,), rad, optional
            The head held at :attr:`q_head` when None.
        fps : float > 0
            Frames per second.
        target_seq : array-like, shape (n_frames, 3), m, optional
            A target per frame: the ``target`` overlay and the ``ray`` from the
            shoulder to it move with the arm.
        repetitions : int >= 1
            How many times the browser plays it (the last frame stays).
        play : bool
            Start playing as soon as a browser has the scene.
        clip : bool
            Clamp angles to the joint limits instead of raising.

        Raises
        ------
        InputError, JointLimitError
        """
        q_arm, q_head, targets = check_sequences(
            self.body, q_arm_seq, q_head_seq, target_seq, self.q_head, clip
        )
        fps, repetitions = check_playback(fps, repetitions)
        paths = {name: self._path(name) for name in ("frustum", "target", "ray")}
        with self._link.talk() as vis:
            anim = build_animation(vis, self._robot, q_arm, q_head, targets, paths, fps)
        if targets is not None:
            self.target(targets[0])
            self.ray(self.body.shoulder_position, targets[0])
            self._overview.widen("target", targets)
            self._overview.widen("ray", targets)
            self._update_view()
        with self._link.talk() as vis:
            self._robot.display(vis, self.body.full_configuration(q_arm[0], q_head[0]))
            vis.set_animation(anim, play=play, repetitions=repetitions)
        self._animated = True
        self.q_arm, self.q_head = q_arm[-1].copy(), q_head[-1].copy()

    # --------------------------------------------------------------- overlays
    def points(
        self, p: object, colors: object | None = None, *, name: str = "points",
        size: float | None = None, lines: bool = False, label: str | None = None,
    ) -> None:
        """A point cloud (babbling samples), sent as one float32 object.

        Parameters
        ----------
        p : array-like, shape (n, 3) or (..., 3), m
        colors : array-like, shape (n, 3) or (3,), optional
            RGB in [0, 1] (:func:`nao_kin.viewer.time_colors` colours by
            time; the legend then shows the ramp, start to end); one green
            by default.
        name : str
            Overlay name; drawing under the same name replaces the cloud.
        size : float, optional
            Point size, m (by default :data:`POINT_SIZE` of the arm's
            workspace: 1.5 mm for the Nao).
        lines : bool
            Also join consecutive points by a line in their colours (a
            trajectory).
        label : str, optional
            The legend's text (``name`` with spaces for underscores by default).
        """
        pts = vs.check_points(p)
        rgb = vs.check_colors(colors, len(pts), vs.POINT_COLOR)
        parts = vs.cloud_parts(pts, rgb, self._size(size, POINT_SIZE, "size"), lines)
        self._draw(name, parts, pts, lg.colors_entry(lg.label(label, name), rgb))

    def lattice(
        self, weights: object, rows: int, cols: int, *, name: str = "lattice",
        color: object = vs.LATTICE_COLOR, size: float | None = None, label: str | None = None,
    ) -> None:
        """A map in hand space: its units as points and its grid edges as line segments.

        Parameters
        ----------
        weights : array-like, shape (rows * cols, 3), m
            Unit ``j`` at grid row ``j // cols``, column ``j % cols``.
        rows, cols : int
        name : str
            Overlay name (draw several maps under several names).
        color : RGB triple in [0, 1]
            Blue by default.
        size : float, optional
            Unit marker size, m (by default :data:`UNIT_SIZE` of the arm's
            workspace: 3.8 mm for the Nao). The grid edges are half transparent.
        label : str, optional
            The legend's text (``name`` with spaces for underscores by default).
        """
        units, segments = vs.lattice_segments(weights, rows, cols)
        rgb = vs.check_rgb(color)
        parts = vs.lattice_parts(units, segments, rgb, self._size(size, UNIT_SIZE, "size"))
        self._draw(name, parts, units, lg.swatch_entry(lg.label(label, name), rgb))

    def target(
        self, p: object, *, name: str = "target", radius: float | None = None,
        color: object = vs.TARGET_COLOR, label: str | None = None,
    ) -> None:
        """The object to point at: a sphere at ``p`` (array-like, shape (3,), m).

        ``radius`` (m) is :data:`TARGET_RADIUS` of the arm's workspace by
        default (15 mm for the Nao).
        """
        p = vs.check_points(p, "p")
        if p.shape != (1, 3):
            raise InputError(f"p must be one point of shape (3,), got {np.shape(p)}")
        entry = lg.swatch_entry(lg.label(label, name), vs.check_rgb(color))
        sphere = vs.sphere(self._size(radius, TARGET_RADIUS, "radius"), color)
        self._draw(name, {"sphere": sphere}, p, entry)
        with self._link.talk():
            self._group(name).set_transform(vs.translation(p[0]))

    def ray(self, a: object, b: object, *, name: str = "ray", color: object = vs.RAY_COLOR,
            label: str | None = None) -> None:
        """A line from ``a`` to ``b`` (array-like, shape (3,), m): the pointing direction."""
        T, length = vs.segment_frame(a, b)
        unit = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]], np.float32)
        entry = lg.swatch_entry(lg.label(label, name), vs.check_rgb(color))
        self._draw(name, {"line": vs.line_segments(unit, color)}, np.stack([a, b]), entry)
        with self._link.talk():
            self._group(name).set_transform(T @ np.diag([length, 1.0, 1.0, 1.0]))

    def frustum(
        self, depth_m: float | None = None, camera: PinholeCamera | None = None,
        *, color: object = vs.FRUSTUM_COLOR,
    ) -> None:
        """The camera's view frustum, to ``depth_m``; it moves with the head.

        Parameters
        ----------
        depth_m : float > 0, optional
            Distance of the far rectangle, m; by default the camera's
            distance to the centre of the arm's workspace at the rest
            posture of the head (the frustum ends where the arm works).
        camera : PinholeCamera, optional
            The body's camera (``body.camera``) by default.
        """
        camera = self.body.camera if camera is None else camera
        if not isinstance(camera, PinholeCamera):
            raise InputError(f"camera must be a PinholeCamera, got {type(camera).__name__}")
        if depth_m is None:
            eye = camera_pose(self.body, self.q_head)[:3, 3]
            depth_m = float(np.linalg.norm(self._overview.workspace_centre - eye))
        lines = vs.line_segments(vs.frustum_segments(camera, depth_m), color)
        entry = lg.swatch_entry("camera's view", vs.check_rgb(color))
        self._draw("frustum", {"lines": lines}, None, entry)
        with self._link.talk():
            self._group("frustum").set_transform(camera_pose(self.body, self.q_head))

    # --------------------------------------------------------------- the rest
    def __enter__(self) -> ArmViewer:
        return self

    def __repr__(self) -> str:
        state = "closed" if self.closed else self.url
        return f"ArmViewer({self.body.name}, {state})"

    def _size(self, size: object, fraction: float, name: str) -> float:
        """``size`` (m), checked, or ``fraction`` of the arm's workspace when None."""
        if size is None:
            return fraction * self._overview.size_m
        return vs.check_positive(size, name)

    @staticmethod
    def _one(q: np.ndarray, name: str) -> np.ndarray:
        if q.ndim != 1:
            raise InputError(f"{name} must be one posture, got shape {q.shape}; use animate()")
        return q.copy()
