"""The meshcat server: an embedded child process that cannot outlive this one, or a running one.

:class:`MeshcatServer` runs meshcat's own ZMQ/websocket server
(``meshcat.servers.zmqserver``) in a child Python process, with one addition:
a watchdog thread in the child reads its stdin, a pipe whose other end only
this process holds, and exits the server as soon as that pipe closes. So the
server goes away with :meth:`MeshcatServer.stop`, at interpreter exit, and
also when this process is killed outright (SIGKILL), which no handler sees.

The child's stdout and stderr go to a temporary log file (never an unread
pipe, which would block a long-lived server once full); the two address
lines meshcat prints at start-up are read from it.

Given ``index_html``, the server answers the page address (``/static/``)
with that page instead of meshcat's own ``index.html`` (the viewer serves
meshcat's page with its legend script, :func:`meshcat_page`); every other
file is meshcat's.
"""

from __future__ import annotations

import re
import subprocess
import sys
import tempfile
import time
import weakref
from pathlib import Path

from nao_kin.errors import InputError, ViewerError

#: Run in the child: the stdin watchdog, (the page,) then meshcat's server main loop.
_WATCHDOG = """\
import os, sys, threading
def _watch():
    sys.stdin.buffer.read()
    os._exit(0)
threading.Thread(target=_watch, daemon=True).start()
import tornado.web
from meshcat.servers import zmqserver
"""
_PAGE = """\
PAGE = %r
class _Page(tornado.web.RequestHandler):
    def get(self):
        self.set_header("Cache-Control", "no-store, no-cache, must-revalidate, max-age=0")
        self.set_header("Content-Type", "text/html; charset=UTF-8")
        self.finish(PAGE)
def _make_app(self):
    return tornado.web.Application([
        (r"/static/(?:index\\.html)?", _Page),
        (r"/static/(.*)", zmqserver.StaticFileHandlerNoCache,
         {"path": zmqserver.VIEWER_ROOT, "default_filename": zmqserver.VIEWER_HTML}),
        (r"/", zmqserver.WebSocketHandler, {"bridge": self}),
    ])
zmqserver.ZMQWebSocketBridge.make_app = _make_app
"""
_MAIN = "zmqserver.main()\n"
_ZMQ_LINE = re.compile(r"^zmq_url=(\S+)$", re.MULTILINE)
_WEB_LINE = re.compile(r"^web_url=(\S+)$", re.MULTILINE)


class MeshcatServer:
    """A meshcat server in a child process, owned by this process.

    Parameters
    ----------
    timeout_s : float
        How long to wait for the server to report its addresses.
    index_html : str, optional
        The page to serve at :attr:`web_url` (meshcat's ``index.html`` by default).

    Attributes
    ----------
    zmq_url : str
        Where clients send scene commands, e.g. ``tcp://127.0.0.1:6000``.
    web_url : str
        The page to open in a browser, e.g. ``http://127.0.0.1:7000/static/``.
    pid : int
        Process id of the server.

    Raises
    ------
    ViewerError
        If the server exits during start-up or does not report in time; the
        message carries the end of its log.
    """

    def __init__(self, timeout_s: float = 30.0, index_html: str | None = None) -> None:
        if index_html is not None and not isinstance(index_html, str):
            raise InputError(f"index_html must be a str (a page), got {type(index_html).__name__}")
        launcher = _WATCHDOG + ("" if index_html is None else _PAGE % index_html) + _MAIN
        self._log = tempfile.TemporaryFile(prefix="meshcat-server-", suffix=".log")
        self._proc = subprocess.Popen(
            [sys.executable, "-u", "-c", launcher],
            stdin=subprocess.PIPE,
            stdout=self._log,
            stderr=subprocess.STDOUT,
            start_new_session=True,  # a terminal's Ctrl-C reaches us, and we stop it
        )
        self.pid = self._proc.pid
        self._finalizer = weakref.finalize(self, _stop_process, self._proc, self._log, 5.0)
        try:
            self.zmq_url, self.web_url = self._read_addresses(timeout_s)
        except BaseException:
            self.stop()
            raise

    def _read_addresses(self, timeout_s: float) -> tuple[str, str]:
        deadline = time.monotonic() + timeout_s
        while True:
            text = self.log_text()
            zmq_url, web_url = _ZMQ_LINE.search(text), _WEB_LINE.search(text)
            if zmq_url and web_url:
                return zmq_url.group(1), web_url.group(1)
            if self._proc.poll() is not None:
                raise ViewerError(
                    f"the meshcat server exited during start-up (status "
                    f"{self._proc.returncode}); its log ends:\n{text[-2000:]}"
                )
            if time.monotonic() > deadline:
                raise ViewerError(
                    f"the meshcat server did not report its address within {timeout_s:g} s; "
                    f"its log ends:\n{text[-2000:]}"
                )
            time.sleep(0.02)

    def log_text(self) -> str:
        """Everything the server has printed so far (stdout and stderr)."""
        if self._log.closed:
            return ""
        self._log.seek(0)
        return self._log.read().decode("utf-8", errors="replace")

    @property
    def alive(self) -> bool:
        """True while the server process runs."""
        return self._proc.poll() is None

    def stop(self, timeout_s: float = 5.0) -> None:
        """Stop the server and reap it (SIGTERM, then SIGKILL after ``timeout_s``).

        Safe to call more than once.
        """
        self._finalizer.detach()
        _stop_process(self._proc, self._log, timeout_s)


def _stop_process(proc: subprocess.Popen, log, timeout_s: float) -> None:
    """Terminate ``proc``, wait for it (killing it if it lingers), close its pipes and log."""
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
    if proc.stdin is not None and not proc.stdin.closed:
        proc.stdin.close()
    if not log.closed:
        log.close()


def meshcat_page() -> str:
    """meshcat's own ``index.html``, the page its server shows at ``/static/``."""
    from meshcat.servers import zmqserver

    return (Path(zmqserver.VIEWER_ROOT) / zmqserver.VIEWER_HTML).read_text(encoding="utf-8")


def probe(zmq_url: object, timeout_s: float) -> None:
    """Check that a meshcat server answers at ``zmq_url`` (meshcat itself would wait forever).

    Raises
    ------
    InputError
        If ``zmq_url`` is not a string.
    ViewerError
        If nothing answers within ``timeout_s`` or the address is not valid.
    """
    import zmq

    if not isinstance(zmq_url, str):
        raise InputError(f"zmq_url must be a string like 'tcp://127.0.0.1:6000', got {zmq_url!r}")
    sock = zmq.Context.instance().socket(zmq.REQ)
    sock.setsockopt(zmq.LINGER, 0)
    try:
        sock.connect(zmq_url)
        sock.send(b"url")
        if not sock.poll(int(timeout_s * 1000)):
            raise ViewerError(
                f"no meshcat server answers at {zmq_url} within {timeout_s:g} s; start one "
                "with `meshcat-server`, or pass zmq_url=None for an embedded server"
            )
        sock.recv()
    except zmq.ZMQError as exc:
        raise ViewerError(f"cannot reach a meshcat server at {zmq_url!r}: {exc}") from None
    finally:
        sock.close()


def set_timeouts(sock, timeout_s: float) -> None:
    """Make a client's zmq socket give up after ``timeout_s`` (zmq.Again) and close at once."""
    import zmq

    ms = int(timeout_s * 1000)
    sock.setsockopt(zmq.RCVTIMEO, ms)
    sock.setsockopt(zmq.SNDTIMEO, ms)
    sock.setsockopt(zmq.LINGER, 0)
