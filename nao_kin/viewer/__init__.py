"""The 3-D viewer: the body, babbling clouds, map lattices and pointing, in meshcat.

What it offers:

- :class:`ArmViewer`, a meshcat scene of a body and of arrays in its base
  frame, served live and exported as one self-contained HTML page;
- the scene helpers that go with it: :func:`time_colors` (a colour per sample
  along time), :func:`lattice_edges` (a map's grid edges),
  :func:`scene_commands` (the decoded commands of a static page) and
  :func:`save_html`;
- :class:`MeshcatServer`, the embedded meshcat server on its own.

meshcat is imported when a viewer (or a server) is made, not with this
package.
"""

from nao_kin.viewer.arm_viewer import ArmViewer
from nao_kin.viewer.scene import TIME_RAMP, lattice_edges, time_colors
from nao_kin.viewer.server import MeshcatServer
from nao_kin.viewer.static_html import save_html, scene_commands

__all__ = [
    "TIME_RAMP",
    "ArmViewer",
    "MeshcatServer",
    "lattice_edges",
    "save_html",
    "scene_commands",
    "time_colors",
]
