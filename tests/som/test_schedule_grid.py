"""The schedule and the grid: properties of the pieces the kernels rely on."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from som import Grid, SomParameterError, annealed


@settings(max_examples=60, deadline=None)
@given(
    start=st.floats(0.05, 5.0),
    ratio=st.floats(0.001, 1.0),
    n=st.integers(1, 500),
    hold=st.floats(0.0, 1.0),
)
def test_schedule_holds_then_decays_to_the_end_value(start, ratio, n, hold):
    end = start * ratio
    steps = np.arange(n + 5)  # past the end too (partial_fit)
    v = annealed(start, end, n, steps, hold)
    t0 = int(np.floor(hold * n))
    assert np.all(v[: min(t0, n)] == start)
    assert np.all(np.diff(v) <= 1e-12 * start)
    assert np.all((v >= end * (1 - 1e-12)) & (v <= start))
    if t0 < n - 1:
        assert v[n - 1] == pytest.approx(end, rel=1e-12)
        assert np.all(v[n:] == v[n - 1])


def test_schedule_is_exponential_in_the_second_half():
    v = annealed(0.9, 0.01, 1001, np.arange(1001), 0.5)
    log = np.log(v[500:])
    assert np.allclose(np.diff(log), np.diff(log)[0])
    assert v[499] == 0.9 and v[1000] == pytest.approx(0.01)


def test_paper_neighbourhood_values_from_the_facts_sheet():
    # exp(-d^2 / (2 pi sigma^2)) at sigma 0.7: 0.72 at grid distance 1, 0.27 at 2.
    d2 = Grid(1, 3).sq_distances()[0]
    h = np.exp(-d2 / (2 * np.pi * 0.7**2))
    assert h == pytest.approx([1.0, 0.72, 0.27], abs=0.005)


@pytest.mark.parametrize("topology, n_neigh", [("rectangular", 8), ("hexagonal", 6)])
def test_interior_unit_has_the_right_number_of_neighbours(topology, n_neigh):
    g = Grid(5, 6, topology)
    centre = 2 * 6 + 2
    others = np.arange(g.n_units)
    count = g.are_neighbours(np.full(g.n_units, centre), others).sum()
    assert count == n_neigh
    assert not g.are_neighbours(np.array([centre]), np.array([centre]))[0]


def test_hexagonal_neighbours_are_all_at_distance_one():
    g = Grid(4, 4, "hexagonal")
    d = np.sqrt(g.sq_distances())
    a, b = np.nonzero(g.are_neighbours(*np.meshgrid(np.arange(16), np.arange(16))))
    assert np.allclose(d[a, b], 1.0)


def test_grid_is_row_major():
    p = Grid(3, 4).coordinates()
    assert p.shape == (12, 2)
    assert tuple(p[5]) == (1.0, 1.0) and tuple(p[11]) == (2.0, 3.0)


@pytest.mark.parametrize("kwargs", [dict(rows=0, cols=3), dict(rows=2, cols=2.5),
                                    dict(rows=2, cols=2, topology="square")])
def test_bad_grids_raise(kwargs):
    with pytest.raises(SomParameterError):
        Grid(**kwargs)
