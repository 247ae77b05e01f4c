"""MapSize: every accepted spelling parses to the same value, and the label parses back."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from som import MAX_SIDE, MapSize, SomParameterError

sides = st.integers(min_value=1, max_value=MAX_SIDE)


@given(sides, sides)
def test_label_and_every_spelling_round_trip(rows: int, cols: int) -> None:
    size = MapSize(rows, cols)
    assert (size.rows, size.cols) == (rows, cols)
    for spelling in (size, size.label, str(size), (rows, cols), [rows, cols],
                     f" {rows} X {cols} ", size.compact):
        assert MapSize.parse(spelling) == size
    assert size.n_units == rows * cols
    assert size.label == f"{rows}x{cols}"


@given(sides)
def test_one_side_means_a_square_map(side: int) -> None:
    size = MapSize.parse(side)
    assert size == MapSize.parse(str(side)) == MapSize(side, side)
    assert size.is_square and size.compact == str(side)


def test_compact_of_a_rectangle_is_its_label() -> None:
    assert MapSize.parse("5x7").compact == "5x7"
    assert not MapSize.parse("5x7").is_square


def test_sizes_are_ordered_hashable_dict_keys() -> None:
    table = {MapSize.parse("15x15"): "large", MapSize.parse(5): "small"}
    assert table[MapSize(15, 15)] == "large" and table[MapSize.parse((5, 5))] == "small"
    assert sorted([MapSize(15, 15), MapSize(5, 7), MapSize(5, 5)]) == [
        MapSize(5, 5), MapSize(5, 7), MapSize(15, 15)]


def test_sizes_are_frozen() -> None:
    size = MapSize(3, 4)
    with pytest.raises(AttributeError):
        size.rows = 5  # type: ignore[misc]


@pytest.mark.parametrize("bad", [
    0, -3, True, False, 2.5, 15.0, "15x", "x15", "-3x5", "axb", "", "15x15x15", "1 5",
    None, (0, 3), (3,), (3, 4, 5), ("3", "4"), (3.0, 4), b"15x15", MAX_SIDE + 1,
    f"{MAX_SIDE + 1}x3", (3, MAX_SIDE + 1),
])
def test_bad_sizes_raise_and_say_what_to_write(bad: object) -> None:
    with pytest.raises(SomParameterError, match="15x15"):
        MapSize.parse(bad)


@pytest.mark.parametrize("rows, cols", [(0, 3), (3, -1), (True, 3), (2.0, 3), (3, MAX_SIDE + 1)])
def test_the_constructor_checks_too(rows: object, cols: object) -> None:
    with pytest.raises(SomParameterError):
        MapSize(rows, cols)  # type: ignore[arg-type]
