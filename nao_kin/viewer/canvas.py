"""A meshcat scene of named overlays, with a framed camera and a legend, live and as HTML.

:class:`Canvas` is what :class:`~nao_kin.viewer.ArmViewer` draws on: the
connection to a meshcat server (:mod:`nao_kin.viewer.connection`), overlays
under ``overlays/<name>`` (each a group node holding its parts, replaced as
a whole when drawn again), the scene's :class:`~nao_kin.viewer.overview.Overview`
(extents and legend entries, hence the default camera and the legend), the
static export, and closing.
"""

from __future__ import annotations

import os
from pathlib import Path

from nao_kin.viewer import legend as lg
from nao_kin.viewer import scene as vs
from nao_kin.viewer.connection import Connection
from nao_kin.viewer.overview import Overview
from nao_kin.viewer.static_html import save_html

#: Scene-tree root of the overlays (below meshcat's ``/meshcat``).
OVERLAY_NODE = "overlays"


class Canvas:
    """Named overlays in a meshcat scene, its camera and legend kept up to date.

    Parameters
    ----------
    overview : Overview
        The scene's extents and legend entries (the body's already in).
    zmq_url : str or None
        A running server's address; None starts an embedded one.
    timeout_s : float
    serve : bool
        False: no server; the scene is kept in memory for :meth:`static_html`.

    Raises
    ------
    ViewerError
        If meshcat is not installed, the server does not start, or no server
        answers at ``zmq_url``.
    """

    def __init__(self, overview: Overview, zmq_url: str | None, timeout_s: float,
                 serve: bool = True) -> None:
        self._overview = overview
        self._ready = False  # the camera and legend go out once the scene is set up
        self._link = Connection(zmq_url, timeout_s, serve)
        try:
            with self._link.talk() as vis:
                overview.set_stage(vis)
        except BaseException:
            self.close()
            raise

    # ----------------------------------------------------------------- access
    @property
    def url(self) -> str | None:
        """The page to open in a browser (None without a server)."""
        return self._link.web_url

    @property
    def zmq_url(self) -> str | None:
        """Where scene commands go (another client can draw into the same scene; None
        without a server)."""
        return self._link.zmq_url

    @property
    def server_pid(self) -> int | None:
        """Process id of the embedded server (None when connected to another one)."""
        return None if self._link.server is None else self._link.server.pid

    @property
    def closed(self) -> bool:
        """True after :meth:`close`."""
        return self._link.closed

    # ------------------------------------------------------------ the view
    def remove(self, name: str) -> None:
        """Delete an overlay (``points``, ``lattice``, ``target``, ``ray``, ``frustum``, ...)."""
        with self._link.talk():
            self._group(vs.check_name(name)).delete()
        self._overview.drop(name)
        self._update_view()

    def camera(self, position: object | None = None, target: object | None = None) -> None:
        """Look from ``position`` at ``target`` (array-like, shape (3,), m, base frame).

        With neither, the view frames the scene (:mod:`nao_kin.viewer.framing`)
        and follows what is drawn next: that is the default. A missing one
        is taken from that framing (the framed direction and distance from
        ``target``; the framed centre for ``position``). Set through the
        scene tree: the orbit target is the origin of ``/Cameras/default``,
        the camera object sits below it (meshcat 0.3.2 lacks the call
        Pinocchio's ``setCameraPosition`` uses).

        Raises
        ------
        InputError
            If a point is not of shape (3,), or the two coincide.
        """
        self._overview.set_camera(position, target)
        self._update_view()

    # ----------------------------------------------------------------- export
    def static_html(self) -> str:
        """The scene as meshcat's self-contained HTML (scripts inline; opens offline)."""
        with self._link.talk() as vis:
            return lg.with_legend(vis.static_html())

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
        self._link.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -------------------------------------------------------------- internals
    def _update_view(self) -> None:
        """Send the camera (framed, unless set) and the legend (when it changed)."""
        if self._ready:
            with self._link.talk() as vis:
                self._overview.send(vis)

    def _path(self, name: str) -> str:
        return f"{OVERLAY_NODE}/{name}"

    def _group(self, name: str):
        return self._link.vis[self._path(name)]

    def _draw(self, name: str, parts: dict, extent, entry: dict) -> None:
        """Replace overlay ``name`` by ``parts`` (child: object, or (geometry, material)).

        ``extent`` (points, shape (n, 3), m, or None) joins the framed bounds;
        ``entry`` is the overlay's line in the legend.
        """
        group = self._group(vs.check_name(name))
        with self._link.talk():
            group.delete()
            for child, obj in parts.items():
                node = group[child]
                if isinstance(obj, tuple):
                    node.set_object(*obj)
                else:
                    node.set_object(obj)
        self._overview.add(name, extent, entry)
        self._update_view()
