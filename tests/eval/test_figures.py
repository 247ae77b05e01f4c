"""The report's figures: lattices as one collection per map, PNGs written once at their size."""

from types import SimpleNamespace

import numpy as np
import pytest

from eval.report import figures
from nao_kin.viewer import lattice_edges


def _model(rows: int, cols: int, seed: int = 0):
    """Just what the lattice figure reads of a model: its input map's weights and shape."""
    rng = np.random.default_rng(seed)
    weights = rng.uniform(-0.1, 0.2, size=(rows * cols, 3))
    return SimpleNamespace(input_map=SimpleNamespace(weights_=weights, rows=rows, cols=cols))


def _png_size(path) -> tuple[int, int]:
    """(width, height) in pixels, from the PNG's IHDR chunk."""
    head = path.read_bytes()[:24]
    assert head[:8] == b"\x89PNG\r\n\x1a\n" and head[12:16] == b"IHDR"
    return int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")


@pytest.fixture
def drawn(monkeypatch):
    """Record every figure handed to save_figure (and how often) before it is written."""
    seen = []
    save = figures.save_figure

    def spy(fig, path, tight=True):
        seen.append((fig, path))
        return save(fig, path, tight)

    monkeypatch.setattr(figures, "save_figure", spy)
    return seen


@pytest.mark.parametrize(("rows", "cols"), [(5, 5), (3, 7)])
def test_lattice_is_one_collection_with_a_segment_per_edge(tmp_path, drawn, rows, cols):
    from mpl_toolkits.mplot3d.art3d import Line3DCollection

    model = _model(rows, cols)
    X = np.random.default_rng(1).uniform(-0.1, 0.2, size=(500, 3))
    path = figures.lattice_figure(model, X, tmp_path / "lattice.png", "a title")
    assert len(drawn) == 1 and drawn[0][1] == path
    ax = drawn[0][0].axes[0]
    lattices = [c for c in ax.collections if isinstance(c, Line3DCollection)]
    assert len(lattices) == 1
    edges = lattice_edges(rows, cols)
    assert len(edges) == rows * (cols - 1) + (rows - 1) * cols
    segments = np.asarray(lattices[0]._segments3d)
    assert segments.shape == (len(edges), 2, 3)
    W_mm = 1000.0 * model.input_map.weights_
    np.testing.assert_allclose(segments, W_mm[edges])
    assert not ax.lines  # no line per edge or per unit
    w_in, h_in = figures.LATTICE_SIZE_IN
    assert _png_size(path) == (round(w_in * figures.DPI), round(h_in * figures.DPI))


def test_lattice_segments_mm_are_the_grid_edges():
    model = _model(4, 6)
    seg = figures.lattice_segments_mm(model)
    W = 1000.0 * model.input_map.weights_
    assert seg.shape == (4 * 5 + 3 * 6, 2, 3)
    # every edge joins right or lower neighbours: unit j and j + 1 (same row) or j + cols
    for (a, b), s in zip(lattice_edges(4, 6), seg, strict=True):
        assert b - a in (1, 6) and (b - a == 6 or a // 6 == b // 6)
        np.testing.assert_array_equal(s, W[[a, b]])


def test_png_opens_and_is_the_figure_drawn(tmp_path):
    import matplotlib.image

    model = _model(5, 5)
    X = np.random.default_rng(2).uniform(-0.1, 0.2, size=(100, 3))
    path = figures.lattice_figure(model, X, tmp_path / "l.png", "t")
    image = matplotlib.image.imread(path)
    w, h = _png_size(path)
    assert image.shape[:2] == (h, w)
    assert image[..., :3].std() > 0.05  # something is drawn, not a blank canvas


def _count_draws(monkeypatch) -> list:
    """Every ``Figure.draw`` call (the figure drawn), in order."""
    from matplotlib.figure import Figure

    drawn = []
    draw = Figure.draw

    def counted(self, renderer):
        drawn.append(self)
        return draw(self, renderer)

    monkeypatch.setattr(Figure, "draw", counted)
    return drawn


def test_tight_figure_is_drawn_once_and_cropped_to_its_ink(tmp_path, monkeypatch):
    from eval.report.canvas import PAD_IN, ink_box

    draws = _count_draws(monkeypatch)
    fig = figures.new_figure((6.0, 4.0))
    ax = fig.subplots()
    ax.plot([0, 1], [0, 1])
    ax.set_title("a title")
    path = figures.save_figure(fig, tmp_path / "f.png")
    assert draws == [fig]
    w, h = _png_size(path)
    assert w < 6.0 * figures.DPI and h < 4.0 * figures.DPI  # the blank border is cropped
    import matplotlib.image

    image = (matplotlib.image.imread(path) * 255).round().astype(np.uint8)
    rgba = np.dstack([image, np.full(image.shape[:2], 255, np.uint8)])
    r0, r1, c0, c1 = ink_box(rgba)
    pad = round(PAD_IN * figures.DPI)
    assert (r0, c0) == (pad, pad) and (h - 1 - r1, w - 1 - c1) == (pad, pad)


def test_an_overflowing_figure_is_redrawn_with_nothing_lost(tmp_path, monkeypatch):
    draws = _count_draws(monkeypatch)
    fig = figures.new_figure((3.0, 2.0))
    ax = fig.subplots()
    ax.set_title("a title much longer than the figure is wide, " * 3)
    path = figures.save_figure(fig, tmp_path / "f.png")
    assert len(draws) == 3  # ours (overflowing), then matplotlib's measuring and tight draws
    assert _png_size(path)[0] > 3.0 * figures.DPI  # wider than the figure: the title is whole
