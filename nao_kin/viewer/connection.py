"""The link to a meshcat server (embedded or running) or to none, and its failures as ViewerError.

:class:`Connection` starts an embedded :class:`~nao_kin.viewer.server.MeshcatServer`
(serving meshcat's page with the legend script) or checks that a server
answers at a given address, then holds the ``meshcat.Visualizer`` that sends
scene commands there, with timeouts on its socket. With ``serve=False`` the
visualizer records the scene in memory instead
(:class:`~nao_kin.viewer.recorder.SceneRecorder`: no server, no port, no
socket), for a static page only. :meth:`Connection.talk`
turns a closed link and a server that stopped answering into
:class:`~nao_kin.errors.ViewerError`.
"""

from __future__ import annotations

import contextlib
import sys

from nao_kin.errors import InputError, ViewerError
from nao_kin.viewer.legend import with_legend
from nao_kin.viewer.recorder import SceneRecorder
from nao_kin.viewer.server import MeshcatServer, meshcat_page, probe, set_timeouts

#: What to install when meshcat is missing.
INSTALL_HINT = "pip install 'meshcat>=0.3.2' (it comes with pip install nao-pointing)"


class Connection:
    """A meshcat visualizer connected to an embedded server, or to the one at ``zmq_url``.

    Parameters
    ----------
    zmq_url : str or None
        None starts an embedded server (stopped by :meth:`close`).
    timeout_s : float
        How long to wait for the server to start and to answer each command.
    serve : bool
        False: no server at all; the scene is recorded for a static page
        (``zmq_url`` must then be None; :attr:`web_url` is None).

    Attributes
    ----------
    vis : meshcat.Visualizer
        The scene's root (``/meshcat``).
    zmq_url, web_url : str or None
        None without a server.
    server : MeshcatServer or None
        The embedded server.

    Raises
    ------
    ViewerError
        If meshcat is not installed, the server does not start, or no server
        answers at ``zmq_url``.
    """

    def __init__(self, zmq_url: str | None, timeout_s: float, serve: bool = True) -> None:
        try:
            import meshcat
            from meshcat.visualizer import ViewerWindow
        except ImportError as exc:
            raise ViewerError(f"the viewer needs meshcat ({exc}); {INSTALL_HINT}") from None
        self.server: MeshcatServer | None = None
        self._window = None
        self.closed = False
        if not serve:
            if zmq_url is not None:
                raise InputError("a viewer without a server (serve=False) takes no zmq_url")
            self._window = SceneRecorder()
            self.zmq_url = self.web_url = None
            self.vis = meshcat.Visualizer(window=self._window)
            return
        try:
            if zmq_url is None:
                self.server = MeshcatServer(timeout_s, index_html=with_legend(meshcat_page()))
                zmq_url = self.server.zmq_url
            else:
                probe(zmq_url, timeout_s)
            with contextlib.redirect_stdout(sys.stderr):  # meshcat prints the URL
                self._window = ViewerWindow(zmq_url, start_server=False, server_args=[])
            set_timeouts(self._window.zmq_socket, timeout_s)
            self.zmq_url = zmq_url
            self.web_url = self._window.web_url
            self.vis = meshcat.Visualizer(window=self._window)
        except BaseException:
            self.close()
            raise

    @contextlib.contextmanager
    def talk(self):
        """A block of scene commands: a closed link and the server's silence raise ViewerError."""
        if self.closed:
            raise ViewerError("this viewer is closed; make a new ArmViewer")
        import zmq

        try:
            yield self.vis
        except zmq.ZMQError as exc:
            raise ViewerError(
                f"the meshcat server at {self.zmq_url} did not answer ({exc}); "
                "it may have stopped: make a new ArmViewer"
            ) from None

    def open_browser(self) -> None:
        """Open :attr:`web_url` in the default web browser."""
        self.vis.open()

    def close(self) -> None:
        """Disconnect and stop the embedded server (reaped). Idempotent."""
        self.closed = True
        if self._window is not None and not isinstance(self._window, SceneRecorder):
            self._window.zmq_socket.close(linger=0)
        if self.server is not None:
            self.server.stop()
