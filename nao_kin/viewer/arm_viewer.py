"""Look at the Nao in 3-D: the arm, babbling clouds, map lattices and pointing, in meshcat.

:class:`ArmViewer` draws the Nao model (torso, head with its cameras, left
arm) from the URDF's primitive geometry with Pinocchio's
``MeshcatVisualizer``, and adds overlays from plain arrays: point clouds,
lattices (a map's units and grid edges), a target, a ray and the bottom
camera's view frustum. It serves the scene live (open :attr:`ArmViewer.url`
in a browser) and exports it as one self-contained HTML file.

Scene tree (below meshcat's ``/meshcat``): the robot under ``nao``
(:mod:`nao_kin.viewer.robot`), overlays under ``overlays/<name>``. Every drawn
thing is a group node that carries its pose, its geometry in child nodes, so
that animations play in static files too (see :mod:`nao_kin.viewer.robot`).

meshcat is imported when a viewer is made, not with :mod:`nao_kin`.
"""

from __future__ import annotations

import contextlib
import os
import sys
from pathlib import Path

import numpy as np

from nao_kin.camera import PinholeCamera
from nao_kin.errors import InputError, ViewerError
from nao_kin.model import NaoModel
from nao_kin.viewer import scene as vs
from nao_kin.viewer.animation import (
    build_animation,
    check_playback,
    check_sequences,
    empty_animation,
)
from nao_kin.viewer.robot import robot_visualizer
from nao_kin.viewer.server import MeshcatServer, probe, set_timeouts
from nao_kin.viewer.static_html import save_html

#: Default view: the orbit target and the camera position, torso frame, m.
CAMERA_TARGET = (0.06, 0.10, 0.06)
CAMERA_POSITION = (0.62, 0.52, 0.34)
#: Height of the floor grid: the bottom of the torso box, m.
GRID_HEIGHT_M = -0.05
#: Scene-tree root of the overlays (below meshcat's ``/meshcat``).
OVERLAY_NODE = "overlays"
_INSTALL_HINT = "pip install 'meshcat>=0.3.2' (it comes with pip install nao-pointing)"


class ArmViewer:
    """A meshcat scene of the Nao and of arrays in its torso frame (x forward, y left, z up).

    Parameters
    ----------
    nao : NaoModel, optional
        The model to draw (``NaoModel.load()`` by default).
    zmq_url : str, optional
        Connect to a running ``meshcat-server`` (e.g. ``tcp://127.0.0.1:6000``)
        instead of starting an embedded one. :meth:`close` then leaves that
        server running.
    open : bool
        Open :attr:`url` in the default web browser.
    timeout_s : float
        How long to wait for the server to start and to answer each command.

    Attributes
    ----------
    nao : NaoModel
    q_arm : ndarray, shape (4,)
        The posture shown (rad); starts at the rest posture (zeros, clipped).
    q_head : ndarray, shape (2,)
        The head angles shown (rad).

    Raises
    ------
    ViewerError
        If meshcat is not installed, the server does not start, or no server
        answers at ``zmq_url``.

    See ``docs/viewer.md`` for an example and the scene layout.
    """

    def __init__(
        self,
        nao: NaoModel | None = None,
        zmq_url: str | None = None,
        open: bool = False,
        *,
        timeout_s: float = 30.0,
    ) -> None:
        try:
            import meshcat
            from meshcat.visualizer import ViewerWindow
        except ImportError as exc:
            raise ViewerError(f"the viewer needs meshcat ({exc}); {_INSTALL_HINT}") from None
        if nao is not None and not isinstance(nao, NaoModel):
            raise InputError(f"nao must be a NaoModel, got {type(nao).__name__}")
        self._timeout_s = vs.check_positive(timeout_s, "timeout_s")
        self.nao = NaoModel.load() if nao is None else nao
        self._server: MeshcatServer | None = None
        self._window = None
        self._closed = False
        self._animated = False
        self.q_arm = np.clip(np.zeros(4), self.nao.arm_lower, self.nao.arm_upper)
        self.q_head = np.zeros(2)
        try:
            if zmq_url is None:
                self._server = MeshcatServer(self._timeout_s)
                zmq_url = self._server.zmq_url
            else:
                probe(zmq_url, self._timeout_s)
            with contextlib.redirect_stdout(sys.stderr):  # meshcat prints the URL
                self._window = ViewerWindow(zmq_url, start_server=False, server_args=[])
            set_timeouts(self._window.zmq_socket, self._timeout_s)
            self._zmq_url = zmq_url
            self._web_url = self._window.web_url
            self._vis = meshcat.Visualizer(window=self._window)
            with self._talk():
                self._viz = robot_visualizer(self.nao, self._vis)
                self._set_up_scene()
            if open:
                self._vis.open()
        except BaseException:
            self.close()
            raise

    # ----------------------------------------------------------------- access
    @property
    def url(self) -> str:
        """The page to open in a browser."""
        return self._web_url

    @property
    def zmq_url(self) -> str:
        """Where scene commands go (another client can draw into the same scene)."""
        return self._zmq_url

    @property
    def server_pid(self) -> int | None:
        """Process id of the embedded server (None when connected to another one)."""
        return None if self._server is None else self._server.pid

    @property
    def closed(self) -> bool:
        """True after :meth:`close`."""
        return self._closed

    # ------------------------------------------------------------------ robot
    def show(self, q_arm: object, q_head: object | None = None, clip: bool = False) -> None:
        """Put the arm (and head) in one posture; stops any animation.

        Parameters
        ----------
        q_arm : array-like, shape (4,), rad
            ``LShoulderPitch, LShoulderRoll, LElbowYaw, LElbowRoll``.
        q_head : array-like, shape (2,), rad, optional
            ``HeadYaw, HeadPitch``; the head and its frustum keep their angles
            when None.
        clip : bool
            Clamp angles to the joint limits instead of raising.

        Raises
        ------
        InputError, JointLimitError
        """
        q_arm = self._one(self.nao.check_arm(q_arm, clip), "q_arm")
        if q_head is None:
            q_head = self.q_head
        else:
            q_head = self._one(self.nao.check_head(q_head, clip), "q_head")
        with self._talk():
            if self._animated:
                self._vis.set_animation(empty_animation(), play=False)
                self._animated = False
            self._viz.display(self.nao.full_configuration(q_arm, q_head))
            self._group("frustum").set_transform(self.nao.camera_pose(q_head))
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
        q_arm_seq : array-like, shape (n_frames, 4), rad
        q_head_seq : array-like, shape (n_frames, 2) or (2,), rad, optional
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
            self.nao, q_arm_seq, q_head_seq, target_seq, self.q_head, clip
        )
        fps, repetitions = check_playback(fps, repetitions)
        paths = {name: self._path(name) for name in ("frustum", "target", "ray")}
        anim = build_animation(self._vis, self._viz, self.nao, q_arm, q_head, targets, paths, fps)
        if targets is not None:
            self.target(targets[0])
            self.ray(self.nao.shoulder_position, targets[0])
        with self._talk():
            self._viz.display(self.nao.full_configuration(q_arm[0], q_head[0]))
            self._vis.set_animation(anim, play=play, repetitions=repetitions)
        self._animated = True
        self.q_arm, self.q_head = q_arm[-1].copy(), q_head[-1].copy()

    # --------------------------------------------------------------- overlays
    def points(
        self, p: object, colors: object | None = None, *, name: str = "points", size: float = 0.004
    ) -> None:
        """A point cloud (babbling samples), sent as one float32 object.

        Parameters
        ----------
        p : array-like, shape (n, 3) or (..., 3), m
        colors : array-like, shape (n, 3) or (3,), optional
            RGB in [0, 1] (:func:`nao_kin.viewer.scene.time_colors` colours by
            time); one green by default.
        name : str
            Overlay name; drawing under the same name replaces the cloud.
        size : float
            Point size, m.
        """
        pts = vs.check_points(p)
        rgb = vs.check_colors(colors, len(pts), vs.POINT_COLOR)
        self._draw(name, {"cloud": vs.point_cloud(pts, rgb, size)})

    def lattice(
        self,
        weights: object,
        rows: int,
        cols: int,
        *,
        name: str = "lattice",
        color: object = vs.LATTICE_COLOR,
        size: float = 0.012,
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
        size : float
            Unit marker size, m.
        """
        units, segments = vs.lattice_segments(weights, rows, cols)
        rgb = vs.check_rgb(color)
        parts = {"units": vs.point_cloud(units, vs.check_colors(rgb, len(units), rgb), size)}
        if len(segments):
            parts["edges"] = vs.line_segments(segments, rgb)
        self._draw(name, parts)

    def target(
        self, p: object, *, name: str = "target", radius: float = 0.015,
        color: object = vs.TARGET_COLOR,
    ) -> None:
        """The object to point at: a sphere at ``p`` (array-like, shape (3,), m)."""
        p = vs.check_points(p, "p")
        if p.shape != (1, 3):
            raise InputError(f"p must be one point of shape (3,), got {np.shape(p)}")
        self._draw(name, {"sphere": vs.sphere(radius, color)})
        with self._talk():
            self._group(name).set_transform(vs.translation(p[0]))

    def ray(self, a: object, b: object, *, name: str = "ray", color: object = vs.RAY_COLOR) -> None:
        """A line from ``a`` to ``b`` (array-like, shape (3,), m): the pointing direction."""
        T, length = vs.segment_frame(a, b)
        unit = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]], np.float32)
        self._draw(name, {"line": vs.line_segments(unit, color)})
        with self._talk():
            self._group(name).set_transform(T @ np.diag([length, 1.0, 1.0, 1.0]))

    def frustum(
        self, depth_m: float = 0.25, camera: PinholeCamera | None = None,
        *, color: object = vs.FRUSTUM_COLOR,
    ) -> None:
        """The head camera's view frustum, to ``depth_m``; it moves with the head.

        Parameters
        ----------
        depth_m : float > 0
            Distance of the far rectangle, m.
        camera : PinholeCamera, optional
            ``PinholeCamera.nao_bottom()`` by default.
        """
        camera = PinholeCamera.nao_bottom() if camera is None else camera
        if not isinstance(camera, PinholeCamera):
            raise InputError(f"camera must be a PinholeCamera, got {type(camera).__name__}")
        lines = vs.line_segments(vs.frustum_segments(camera, depth_m), color)
        self._draw("frustum", {"lines": lines})
        with self._talk():
            self._group("frustum").set_transform(self.nao.camera_pose(self.q_head))

    def remove(self, name: str) -> None:
        """Delete an overlay (``points``, ``lattice``, ``target``, ``ray``, ``frustum``, ...)."""
        with self._talk():
            self._group(vs.check_name(name)).delete()

    def camera(
        self, position: object = CAMERA_POSITION, target: object = CAMERA_TARGET
    ) -> None:
        """Look from ``position`` at ``target`` (array-like, shape (3,), m, torso frame).

        Set through the scene tree: the orbit target is the origin of
        ``/Cameras/default``, the camera object sits below it (meshcat 0.3.2
        lacks the call Pinocchio's ``setCameraPosition`` uses).
        """
        offset = vs.meshcat_camera_offset(position, target)
        with self._talk():
            self._vis["/Cameras/default"].set_transform(vs.translation(target))
            self._vis["/Cameras/default/rotated/<object>"].set_property("position", offset)

    # ----------------------------------------------------------------- export
    def static_html(self) -> str:
        """The scene as meshcat's self-contained HTML (scripts inline; opens offline)."""
        with self._talk():
            return self._vis.static_html()

    def save_static(self, path: str | os.PathLike) -> Path:
        """Write :meth:`static_html` to ``path`` atomically (temporary file, then rename).

        Raises
        ------
        ViewerError
            If the folder does not exist or cannot be written.
        """
        return save_html(path, self.static_html())

    # ---------------------------------------------------------------- closing
    def close(self) -> None:
        """Disconnect and stop the embedded server (reaped: no process is left). Idempotent."""
        self._closed = True
        if self._window is not None:
            self._window.zmq_socket.close(linger=0)
        if self._server is not None:
            self._server.stop()

    def __enter__(self) -> ArmViewer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __repr__(self) -> str:
        state = "closed" if self._closed else self.url
        return f"ArmViewer({state})"

    # -------------------------------------------------------------- internals
    def _set_up_scene(self) -> None:
        self._viz.setBackgroundColor("gray")
        self._vis["/Axes"].set_property("visible", False)
        self._vis["/Grid"].set_property("position", [0.0, 0.0, GRID_HEIGHT_M])
        self.camera()
        self.frustum()
        self.show(self.q_arm, self.q_head)

    def _path(self, name: str) -> str:
        return f"{OVERLAY_NODE}/{name}"

    def _group(self, name: str):
        return self._vis[self._path(name)]

    def _draw(self, name: str, parts: dict) -> None:
        """Replace overlay ``name`` by ``parts`` (child: object, or (geometry, material))."""
        group = self._group(vs.check_name(name))
        with self._talk():
            group.delete()
            for child, obj in parts.items():
                node = group[child]
                if isinstance(obj, tuple):
                    node.set_object(*obj)
                else:
                    node.set_object(obj)

    @contextlib.contextmanager
    def _talk(self):
        """Turn a closed viewer and the server's silence into ViewerError."""
        if self._closed:
            raise ViewerError("this viewer is closed; make a new ArmViewer")
        import zmq

        try:
            yield
        except zmq.ZMQError as exc:
            raise ViewerError(
                f"the meshcat server at {self._zmq_url} did not answer ({exc}); "
                "it may have stopped: make a new ArmViewer"
            ) from None

    @staticmethod
    def _one(q: np.ndarray, name: str) -> np.ndarray:
        if q.ndim != 1:
            raise InputError(f"{name} must be one posture, got shape {q.shape}; use animate()")
        return q.copy()

