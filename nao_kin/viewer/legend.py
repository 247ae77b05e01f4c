"""The legend: what each colour of the scene is, as an HTML box over the 3-D view.

The entries travel in the scene itself, as the ``entries`` property of the
node ``/Legend``, so that they reach the static page and every browser that
connects, late or not, like any other scene command. A short script, put
into the page right after meshcat makes its viewer (:func:`with_legend`),
catches that command before meshcat's scene tree sees it and draws the box
at the top left (meshcat's controls sit at the top right). The static export
and the embedded server's live page carry the script; a page served by
another ``meshcat-server`` does not, and shows no legend.

An entry is a dict: ``label`` (str), ``colors`` (``"#rrggbb"`` strings) and
``ramp`` (bool): a ramp is drawn as a gradient from its first colour
(``start``) to its last (``end``), other entries as one swatch per colour.
"""

from __future__ import annotations

import numpy as np

from nao_kin.errors import InputError, ViewerError
from nao_kin.viewer import scene as vs

#: The scene node and property that hold the entries.
LEGEND_PATH = "/Legend"
PROPERTY = "entries"
#: The line of meshcat's pages after which the script goes (the viewer exists there).
VIEWER_LINE = 'var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));'
#: At most this many swatches for an overlay of many colours.
MAX_SWATCHES = 5

SCRIPT = """
(function () {
  var box = null;
  function span(row, css, text) {
    var s = document.createElement("span");
    s.style.cssText = css;
    if (text) { s.textContent = text; }
    row.appendChild(s);
  }
  function draw(entries) {
    if (box === null) {
      box = document.createElement("div");
      box.id = "nao-legend";
      box.style.cssText = "position:absolute;left:10px;top:10px;z-index:10;" +
        "padding:6px 10px;background:rgba(255,255,255,0.9);border:1px solid #888;" +
        "border-radius:4px;font:13px/1.6 sans-serif;color:#222;pointer-events:none";
      document.body.appendChild(box);
    }
    box.textContent = "";
    box.style.display = entries.length ? "block" : "none";
    var chip = "display:inline-block;vertical-align:middle;height:11px;" +
      "border:1px solid #555;margin-right:3px;";
    entries.forEach(function (e) {
      var row = document.createElement("div");
      row.className = "nao-legend-entry";
      if (e.ramp) {
        span(row, "font-size:11px;margin-right:3px", "start");
        span(row, chip + "width:56px;background:linear-gradient(to right," +
             e.colors.join(",") + ")");
        span(row, "font-size:11px;margin-right:8px", "end");
      } else {
        e.colors.forEach(function (c) { span(row, chip + "width:11px;background:" + c); });
        span(row, "margin-right:5px");
      }
      span(row, "", e.label);
      box.appendChild(row);
    });
  }
  var handle = viewer.handle_command.bind(viewer);
  viewer.handle_command = function (cmd) {
    if (cmd.type === "set_property" && cmd.path === "LEGEND_PATH") { draw(cmd.value); return; }
    handle(cmd);
  };
})();
""".replace("LEGEND_PATH", LEGEND_PATH)


def label(text: object, name: str) -> str:
    """An overlay's legend text: ``text``, or ``name`` with spaces for underscores when None.

    Raises
    ------
    InputError
        If ``text`` is not a non-empty str (or ``name`` not an overlay name).
    """
    if text is None:
        return vs.check_name(name).replace("_", " ")
    if not isinstance(text, str) or not text:
        raise InputError(f"label must be a non-empty str, got {text!r}")
    return text


def hex_color(rgb: object) -> str:
    """An RGB triple in [0, 1] as ``"#rrggbb"``."""
    r, g, b = (int(round(255 * float(v))) for v in np.clip(np.asarray(rgb, dtype=float), 0, 1))
    return f"#{r:02x}{g:02x}{b:02x}"


def swatch_entry(label: str, colors: object) -> dict:
    """An entry of one swatch per colour (``colors``: shape (3,) or (k, 3), RGB in [0, 1])."""
    rgb = np.asarray(colors, dtype=float).reshape(-1, 3)
    return {"label": str(label), "colors": [hex_color(c) for c in rgb], "ramp": False}


def ramp_entry(label: str, start: object, end: object) -> dict:
    """An entry drawn as a gradient from ``start`` to ``end`` (RGB in [0, 1])."""
    return {"label": str(label), "colors": [hex_color(start), hex_color(end)], "ramp": True}


def colors_entry(label: str, colors: np.ndarray) -> dict:
    """The entry for per-point colours ``colors`` (shape (n, 3), RGB in [0, 1]).

    One colour: a swatch. Colours that run linearly along the points from
    the first to the last (:func:`nao_kin.viewer.time_colors`; checked at up
    to 1,000 points): a ramp. Otherwise up to :data:`MAX_SWATCHES` swatches
    of the commonest colours (among up to 10,000 points).
    """
    c = np.asarray(colors, dtype=float).reshape(-1, 3)
    n = len(c)
    if n > 2:  # checked at up to 1,000 points spread along the cloud
        k = np.unique(np.linspace(0, n - 1, min(n, 1000)).round().astype(np.int64))
        line = c[0] + (k / (n - 1))[:, None] * (c[-1] - c[0])
        if np.abs(c[k] - line).max() < 2e-3 and np.abs(c[-1] - c[0]).max() > 1e-3:
            return ramp_entry(label, c[0], c[-1])
    sample = c[:: -(-n // 10_000)]  # the commonest colours of up to 10,000 points
    unique, counts = np.unique(np.round(sample, 3), axis=0, return_counts=True)
    return swatch_entry(label, unique[np.argsort(-counts, kind="stable")][:MAX_SWATCHES])


def with_legend(html: str) -> str:
    """``html`` (a meshcat page) with the legend script after the viewer is made.

    Raises
    ------
    ViewerError
        If the page lacks meshcat's viewer line (another meshcat version).
    """
    if VIEWER_LINE not in html:
        raise ViewerError("the meshcat page has no line making its viewer, where the legend "
                          "goes; the viewer is written for meshcat 0.3.2: "
                          "pip install 'meshcat==0.3.2'")
    return html.replace(VIEWER_LINE, VIEWER_LINE + SCRIPT, 1)
