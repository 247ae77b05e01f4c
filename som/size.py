"""The size of a map, parsed once: ``"15x15"``, ``"15"``, ``15``, ``(15, 15)`` all give 15x15.

Every spelling of a map size in the project (command-line flags, configs,
file and column names, report labels) goes through :meth:`MapSize.parse` and
comes out of :attr:`MapSize.label` (``"15x15"``) or :attr:`MapSize.compact`
(``"15"`` for a square map, ``"5x7"`` otherwise), so one size has one name.

>>> from som import MapSize
>>> size = MapSize.parse("15")
>>> size, size.label, str(size), size.n_units
(MapSize(rows=15, cols=15), '15x15', '15x15', 225)
>>> MapSize.parse([5, 7]).compact
'5x7'
"""

from __future__ import annotations

import numbers
import re
from collections.abc import Sequence
from dataclasses import dataclass

from som.errors import SomParameterError

#: Largest number of rows or columns a map may have (a 200x200 pair already
#: holds 40,000 units per map and 1.6e9 Hebbian links).
MAX_SIDE = 200

_FORMS = "a side such as 15, or ROWSxCOLS such as '15x15' or (5, 7)"
_TEXT = re.compile(r"^\s*(\d+)\s*(?:[xX]\s*(\d+)\s*)?$")


def _side(value: object, given: object) -> int:
    """One side as an int in ``[1, MAX_SIDE]``; ``given`` is what the caller passed."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise SomParameterError(
            f"map size {given!r}: sides must be integers; write {_FORMS}"
        )
    if not 1 <= value <= MAX_SIDE:
        raise SomParameterError(
            f"map size {given!r}: each side must be in 1..{MAX_SIDE} (MAX_SIDE); write {_FORMS}"
        )
    return int(value)


@dataclass(frozen=True, order=True)
class MapSize:
    """Rows and columns of a map; hashable and ordered (by rows, then cols).

    Parameters
    ----------
    rows, cols : int
        Each in ``1..MAX_SIDE``.

    Raises
    ------
    SomParameterError
        If a side is not an integer in range (``bool`` is refused).
    """

    rows: int
    cols: int

    def __post_init__(self) -> None:
        given = (self.rows, self.cols)
        object.__setattr__(self, "rows", _side(self.rows, given))
        object.__setattr__(self, "cols", _side(self.cols, given))

    @classmethod
    def parse(cls, value: object) -> MapSize:
        """A :class:`MapSize` from any accepted spelling.

        Parameters
        ----------
        value : MapSize, int, str or sequence of two ints
            ``15`` or ``"15"`` (a square map), ``"15x15"`` / ``"5X7"``
            (whitespace around the parts is allowed), ``(15, 15)`` or
            ``[5, 7]``, or a :class:`MapSize` (returned as is).

        Returns
        -------
        MapSize

        Raises
        ------
        SomParameterError
            For anything else (``"15x"``, ``"-3x5"``, ``"axb"``, ``0``, ``2.5``,
            ``True``, a side above :data:`MAX_SIDE`); the message shows the
            accepted forms.
        """
        if isinstance(value, MapSize):
            return value
        if isinstance(value, str):
            match = _TEXT.match(value)
            if match is None:
                raise SomParameterError(f"map size {value!r} is not understood; write {_FORMS}")
            rows, cols = match.group(1), match.group(2) or match.group(1)
            return cls._checked(int(rows), int(cols), value)
        if isinstance(value, numbers.Integral) and not isinstance(value, bool):
            return cls._checked(value, value, value)
        if isinstance(value, Sequence) and not isinstance(value, bytes) and len(value) == 2:
            return cls._checked(value[0], value[1], value)
        raise SomParameterError(
            f"map size {value!r} ({type(value).__name__}) is not understood; write {_FORMS}"
        )

    @classmethod
    def _checked(cls, rows: object, cols: object, given: object) -> MapSize:
        return cls(_side(rows, given), _side(cols, given))

    @property
    def label(self) -> str:
        """``"ROWSxCOLS"``, e.g. ``"15x15"``: the one name of this size."""
        return f"{self.rows}x{self.cols}"

    @property
    def compact(self) -> str:
        """``"15"`` for a square map, else :attr:`label` (for tags such as ``"som15"``)."""
        return str(self.rows) if self.is_square else self.label

    @property
    def is_square(self) -> bool:
        """Whether ``rows == cols``."""
        return self.rows == self.cols

    @property
    def n_units(self) -> int:
        """Units of one map of this size, ``rows * cols``."""
        return self.rows * self.cols

    def __str__(self) -> str:
        return self.label


__all__ = ["MAX_SIDE", "MapSize"]
