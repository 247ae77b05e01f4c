"""A scene kept in memory, without a server: meshcat's commands recorded, a static page rendered.

:class:`SceneRecorder` stands in for meshcat's ``ViewerWindow`` behind a
``meshcat.Visualizer``: instead of sending each command to a meshcat server
over ZMQ it keeps the scene tree exactly as the server would (an object
replaces the node's object and clears its properties, a transform or an
animation replaces the node's, a delete drops the node and its children).
:func:`page_html` renders the tree the way meshcat's server answers a
static-scene request: meshcat's JavaScript inline, then one ``fetch`` of a
``data:`` URL per command, in the tree's depth-first order, so the page
opens offline and :func:`nao_kin.viewer.static_html.scene_commands` reads
it back. No process is started, no port opened, no socket made.
"""

from __future__ import annotations

import base64
from pathlib import Path

from nao_kin.errors import ViewerError
from nao_kin.files import package_version

#: The page's ``<meta name="generator">``: marks a file as written by this viewer.
GENERATOR = "nao-pointing viewer"

_PAGE = """<!DOCTYPE html>
<html>
<head>
<meta charset="utf-8">
<meta name="generator" content="{generator}">
<title>{title}</title>
<style>
body {{ margin: 0; }}
#meshcat-pane {{ width: 100vw; height: 100vh; overflow: hidden; }}
</style>
</head>
<body>
<div id="meshcat-pane"></div>
<script>
{script}
</script>
<script>
{viewer_line}
{commands}
</script>
</body>
</html>
"""
_FETCH = ('fetch("data:application/octet-binary;base64,{}")\n'
          "    .then(res => res.arrayBuffer())\n"
          "    .then(buffer => viewer.handle_command_bytearray(new Uint8Array(buffer)));\n")


class SceneRecorder:
    """A meshcat window that keeps the scene instead of sending it (no server, no socket).

    Attributes
    ----------
    web_url, zmq_url : None
        There is no live page.
    """

    web_url = None
    zmq_url = None

    def __init__(self) -> None:
        from meshcat.servers.tree import SceneTree

        self._new_tree = SceneTree
        self.tree = SceneTree()

    def send(self, command) -> None:
        """Apply one meshcat command (``SetObject``, ``SetTransform``, ...) to the tree."""
        import umsgpack  # meshcat's own dependency
        from meshcat.servers.tree import find_node

        data = command.lower()
        kind, packed = data["type"], umsgpack.packb(data)
        path = [part for part in data["path"].split("/") if part]
        if kind == "delete":
            if not path:
                self.tree = self._new_tree()
            else:
                find_node(self.tree, path[:-1]).pop(path[-1], None)
            return
        node = find_node(self.tree, path)
        if kind == "set_object":
            node.object, node.properties = packed, []
        elif kind == "set_transform":
            node.transform = packed
        elif kind == "set_property":
            node.properties.append(packed)
        elif kind == "set_animation":
            node.animation = packed
        else:
            raise ViewerError(f"a static scene cannot record a {kind!r} command")

    def commands(self) -> list[bytes]:
        """Every command the scene holds (msgpack), in the order a page replays them."""
        from meshcat.servers.tree import walk

        out = []
        for node in walk(self.tree):
            out.extend(c for c in (node.object, *node.properties, node.transform,
                                   node.animation) if c is not None)
        return out

    def get_scene(self) -> str:
        """The scene as one self-contained page (what ``Visualizer.static_html`` returns)."""
        return page_html(self.commands())

    def open(self) -> None:
        """There is no live page to open."""
        raise ViewerError("a static scene has no live page to open; serve it instead")


def page_html(commands: list[bytes], title: str = "MeshCat") -> str:
    """A self-contained meshcat page replaying ``commands`` (msgpack), with meshcat's script inline.

    Raises
    ------
    ViewerError
        If meshcat's script cannot be read (meshcat missing or damaged).
    """
    from nao_kin.viewer.legend import VIEWER_LINE

    try:
        from meshcat.servers import zmqserver

        script = (Path(zmqserver.VIEWER_ROOT) / "main.min.js").read_text(encoding="utf-8")
    except (ImportError, OSError) as exc:
        raise ViewerError(f"cannot read meshcat's viewer script ({exc}); "
                          "pip install 'meshcat>=0.3.2'") from None
    fetches = "".join(_FETCH.format(base64.b64encode(c).decode("ascii")) for c in commands)
    return _PAGE.format(generator=f"{GENERATOR} {package_version()}", title=title,
                        script=script, viewer_line=VIEWER_LINE, commands=fetches)


__all__ = ["GENERATOR", "SceneRecorder", "page_html"]
