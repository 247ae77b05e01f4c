"""A sweep's grid: the axes, their validation, the TOML file, and the cells with their keys.

A :class:`SweepGrid` lists the values of each axis; its cells
(:meth:`SweepGrid.cells`) are every combination. A :class:`Cell` is one
experiment, fully described by plain values; its :attr:`Cell.key` is the
SHA-256 of its canonical JSON (sorted keys, no spaces, numbers in canonical
type), so the same experiment has the same key however the grid was spelled,
in any process, on any machine. The body is an axis too (``robots``, names
of :func:`nao_kin.bodies.available_bodies`); a Nao cell's canonical JSON
leaves its robot out, so the Nao's cells keep the keys they had before the
axis existed and stores written then stay valid.
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import itertools
import json
import math
import numbers
import sys
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path

from eval.errors import EvalInputError
from eval.experiments.robots import NAO, robot_name
from eval.experiments.training import comma_list, map_size
from eval.sweep import defaults
from eval.sweep.bounds import check_plan
from som import MapSize

#: Bumped when the meaning of a cell changes (what it babbles, trains or measures),
#: so that old rows are not mistaken for new ones: it is part of every key.
SWEEP_VERSION = 1


def _number(value: object, name: str, low: float, high: float, low_open: bool = True) -> float:
    if isinstance(value, str):
        try:
            value = float(value)
        except ValueError:
            raise EvalInputError(f"{name}: {value!r} is not a number") from None
    bad_low = value <= low if low_open else value < low
    if (isinstance(value, bool) or not isinstance(value, numbers.Real)
            or not math.isfinite(value) or bad_low or value > high):
        interval = f"{'(' if low_open else '['}{low:g}, {high:g}]"
        raise EvalInputError(f"{name}: {value!r} must be a number in {interval}")
    return float(value)


def _integer(value: object, name: str, low: int) -> int:
    if isinstance(value, str):
        try:
            value = int(value)
        except ValueError:
            raise EvalInputError(f"{name}: {value!r} is not an integer") from None
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < low:
        raise EvalInputError(f"{name}: {value!r} must be an integer >= {low}")
    return int(value)


def _option(value: object, name: str, valid: list[str]) -> str:
    if not isinstance(value, str) or value not in valid:
        raise EvalInputError(f"{name}: {value!r} is not one of {valid}")
    return value


def _strategy_names() -> list[str]:
    from babbling import strategy_names

    return strategy_names()


def _readout_names() -> list[str]:
    from som.readouts import MODEL_READOUTS as READOUTS

    return sorted(READOUTS)


def _map(value: object, name: str) -> str:
    return map_size(value, name).label


def _seeds(value: object, name: str) -> range:
    """One seed, or an inclusive range ``"A-B"``, as a ``range`` (nothing materialized)."""
    if isinstance(value, str) and "-" in value.strip()[1:]:
        a, _, b = value.strip().partition("-")
        lo, hi = _integer(a, name, 0), _integer(b, name, 0)
        if hi < lo:
            raise EvalInputError(f"{name}: range {value!r} is empty; write LOW-HIGH")
        return range(lo, hi + 1)
    seed = _integer(value, name, 0)
    return range(seed, seed + 1)


def check_test_minutes(value: object, shown: str = "test_minutes") -> float:
    """A test session length in (0, 1440] minutes; ``shown`` names it in the message."""
    return _number(value, shown, 0.0, 1440.0)


def check_strategy(value: object, shown: str = "test_strategy") -> str:
    """A babbling strategy name; ``shown`` names it in the message."""
    return _option(value, shown, _strategy_names())


#: Each axis: (the Cell field it fills, the parser of one item).
AXES: dict[str, tuple[str, Callable[[object, str], object]]] = {
    "robots": ("robot", robot_name),
    "maps": ("map", _map),
    "minutes": ("minutes", lambda v, n: _number(v, n, 0.0, 1440.0)),
    "fractions": ("fraction", lambda v, n: _number(v, n, 0.0, 1.0)),
    "strategies": ("strategy", lambda v, n: _option(v, n, _strategy_names())),
    "readouts": ("readout", lambda v, n: _option(v, n, _readout_names())),
    "noise_px": ("noise_px", lambda v, n: _number(v, n, 0.0, 100.0, low_open=False)),
    "seeds": ("seed", _seeds),
    "iterations": ("iterations", lambda v, n: _integer(v, n, 1)),
}


def _items(name: str, value: object, shown: str) -> list:
    """The parsed items of an axis (seed ranges left as ``range``); checks the name."""
    if name not in AXES:
        raise EvalInputError(f"unknown sweep axis {name!r}; valid: {sorted(AXES)}")
    parse = AXES[name][1]
    return [parse(item, shown) for item in comma_list(value, shown)]


def parse_axis(name: str, value: object, shown: str | None = None) -> tuple:
    """The canonical values of axis ``name`` from a comma list, a sequence or one value.

    Duplicates (after canonicalization: ``1`` and ``1.0`` minutes are one
    value) are dropped, first occurrence kept.

    Parameters
    ----------
    name : str
        The axis (a :class:`SweepGrid` field).
    value : str, sequence or scalar
    shown : str, optional
        What the messages call the axis (e.g. the flag ``"--noise"``); default ``name``.

    Raises
    ------
    EvalInputError
        On an unknown axis, an empty list or an invalid value (the message
        names the axis and the valid range or choices).
    """
    out: dict = {}
    for parsed in _items(name, value, shown or name):
        out.update(dict.fromkeys(parsed if isinstance(parsed, range) else [parsed]))
    return tuple(out)


def axis_length(name: str, value: object, shown: str | None = None) -> int:
    """How many values axis ``name`` takes, at most, without materializing seed ranges.

    Validates ``value`` as :func:`parse_axis` does; repeated values are
    counted each time (an upper bound, exact when there are none).
    """
    return sum(len(p) if isinstance(p, range) else 1 for p in _items(name, value, shown or name))


@dataclass(frozen=True)
class Cell:
    """One experiment of a sweep: babble, train, evaluate on the seed's test session.

    Attributes
    ----------
    map : str
        Map size (both maps), its :attr:`som.MapSize.label` ``"ROWSxCOLS"``.
    minutes : float
        Length of the training babbling session.
    fraction : float
        Share of the session's detections trained on (the first ones, in time order).
    strategy : str
        Babbling strategy of the training session.
    readout : str
        Hebbian readout run by the model (:data:`som.readouts.MODEL_READOUTS`).
    noise_px : float
        Marker-corner pixel noise of the camera
        (:attr:`babbling.ObservationConfig.corner_noise_px`), training and test.
    seed : int
        The cell's seed: the training session, the test session and the
        models' seeds derive from it.
    iterations : int
        Online training iterations per map.
    test_minutes : float
        Length of the test session.
    test_strategy : str
        Babbling strategy of the test session.
    robot : str
        The body babbling, trained and measured (a registry name; default the Nao).
    """

    map: str
    minutes: float
    fraction: float
    strategy: str
    readout: str
    noise_px: float
    seed: int
    iterations: int
    test_minutes: float
    test_strategy: str
    robot: str = NAO

    def to_dict(self) -> dict:
        """The plain values, with :data:`SWEEP_VERSION` (the store's config columns)."""
        return {"sweep_version": SWEEP_VERSION, **dataclasses.asdict(self)}

    def canonical_json(self) -> str:
        """Sorted keys, no spaces, ASCII: the same text for the same cell everywhere.

        What the key hashes: :meth:`to_dict`, without ``robot`` when it is
        the Nao (the keys from before the robot axis).
        """
        d = self.to_dict()
        if d["robot"] == NAO:
            del d["robot"]
        return json.dumps(d, sort_keys=True, separators=(",", ":"), ensure_ascii=True,
                          allow_nan=False)

    @functools.cached_property
    def key(self) -> str:
        """SHA-256 (64 hex digits) of :meth:`canonical_json` (computed once per cell)."""
        return hashlib.sha256(self.canonical_json().encode("ascii")).hexdigest()

    @property
    def size(self) -> MapSize:
        """The maps' size."""
        return MapSize.parse(self.map)

    def label(self) -> str:
        """A short description for messages."""
        return (f"robot={self.robot} map={self.map} minutes={self.minutes:g} "
                f"fraction={self.fraction:g} strategy={self.strategy} readout={self.readout} "
                f"noise_px={self.noise_px:g} seed={self.seed} iterations={self.iterations}")


def read_toml(path: str | Path) -> dict:
    """The top-level table of a TOML grid file, unchecked (:meth:`SweepGrid.from_mapping` checks).

    Raises
    ------
    EvalInputError
        If the file is missing, unreadable or not valid TOML.
    """
    path = Path(path)
    if sys.version_info >= (3, 11):
        import tomllib
    else:  # pragma: no cover
        import tomli as tomllib
    try:
        return tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise EvalInputError(f"grid file {str(path)!r} does not exist") from None
    except IsADirectoryError:
        raise EvalInputError(f"grid file {str(path)!r} is a folder; give a TOML file") from None
    except UnicodeDecodeError:
        raise EvalInputError(f"grid file {str(path)!r} is not UTF-8 text; give a TOML "
                             "file") from None
    except OSError as exc:
        raise EvalInputError(f"cannot read the grid file {str(path)!r}: "
                             f"{exc.strerror or exc}") from None
    except tomllib.TOMLDecodeError as exc:
        raise EvalInputError(f"grid file {str(path)!r} is not valid TOML: {exc}") from None


@dataclass(frozen=True)
class SweepGrid:
    """The values of each axis; validated and canonicalized on construction.

    Every axis accepts a comma-separated string, a sequence or one value;
    ``seeds`` also takes inclusive ranges (``"0-9"``). Defaults are the
    paper's model where it has one.

    Attributes
    ----------
    robots : tuple of str
        Bodies, names of :func:`nao_kin.bodies.available_bodies` (default the
        Nao, the paper's robot).
    maps : tuple of str
        Map sizes, any spelling of :meth:`som.MapSize.parse`, kept as their
        labels ``"ROWSxCOLS"`` (default the paper's, 5x5 and 15x15).
    minutes : tuple of float
        Training session lengths, in (0, 1440] (default the paper's, 40).
    fractions : tuple of float
        Shares of each training session's detections, in (0, 1] (default 1).
    strategies : tuple of str
        Babbling strategies (:func:`babbling.strategy_names`; default the paper's).
    readouts : tuple of str
        Hebbian readouts (default ``"winner"``, the paper's).
    noise_px : tuple of float
        Marker-corner pixel noise levels, in [0, 100] (default the camera's,
        :attr:`babbling.ObservationConfig.corner_noise_px`).
    seeds : tuple of int
        Seeds (default 0).
    iterations : tuple of int
        Online training iterations (default the paper's,
        ``som.PAPER_TRAINING.n_iterations``).
    test_minutes : float
        Length of each test session (default
        :data:`eval.experiments.paper.SHORT_TEST_MINUTES`, 10 min, about 17,000
        targets).
    test_strategy : str or None
        Strategy of the test sessions; None (default) tests each cell on a
        session of its own strategy. Give a name to test all strategies on
        the same targets.
    """

    robots: tuple = defaults.AXES["robots"]
    maps: tuple = defaults.AXES["maps"]
    minutes: tuple = defaults.AXES["minutes"]
    fractions: tuple = defaults.AXES["fractions"]
    strategies: tuple = defaults.AXES["strategies"]
    readouts: tuple = defaults.AXES["readouts"]
    noise_px: tuple = defaults.AXES["noise_px"]
    seeds: tuple = defaults.AXES["seeds"]
    iterations: tuple = defaults.AXES["iterations"]
    test_minutes: float = defaults.TEST_MINUTES
    test_strategy: str | None = None

    def __post_init__(self) -> None:
        n_cells = math.prod(axis_length(name, getattr(self, name)) for name in AXES)
        # the machine's memory only: the command line holds grids to the soft bound first
        check_plan(n_cells, "the grid", force=True)
        for name in AXES:
            object.__setattr__(self, name, parse_axis(name, getattr(self, name)))
        object.__setattr__(self, "test_minutes", check_test_minutes(self.test_minutes))
        if self.test_strategy is not None:
            check_strategy(self.test_strategy)

    @classmethod
    def from_mapping(cls, d: Mapping, source: str = "grid") -> SweepGrid:
        """Build from a mapping of field names (e.g. a parsed TOML file).

        Raises
        ------
        EvalInputError
            On unknown keys (listing the valid ones) or invalid values.
        """
        names = [f.name for f in dataclasses.fields(cls)]
        unknown = sorted(set(d) - set(names))
        if unknown:
            raise EvalInputError(f"{source}: unknown key(s) {unknown}; valid keys: {names}")
        return cls(**dict(d))

    @classmethod
    def from_toml(cls, path: str | Path) -> SweepGrid:
        """Read a grid from a TOML file whose top-level keys are the field names.

        Raises
        ------
        EvalInputError
            If the file is missing, is not valid TOML, or holds invalid keys or values.
        """
        return cls.from_mapping(read_toml(path), source=str(path))

    def replace(self, **changes: object) -> SweepGrid:
        """A copy with some fields changed (validated like a new one)."""
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict:
        """Plain dict (lists for the axes), the form :meth:`from_mapping` reads."""
        return {k: list(v) if isinstance(v, tuple) else v
                for k, v in dataclasses.asdict(self).items()}

    def __len__(self) -> int:
        return math.prod(len(getattr(self, name)) for name in AXES)

    def cells(self) -> list[Cell]:
        """Every combination of the axes.

        Ordered so that neighbours share sessions (robot, seed, strategy and
        noise outermost, then minutes and fraction, then map, readout,
        iterations), which helps the workers' session caches.
        """
        order = ("robots", "seeds", "strategies", "noise_px", "minutes", "fractions",
                 "maps", "readouts", "iterations")
        out = []
        for values in itertools.product(*(getattr(self, name) for name in order)):
            v = {AXES[name][0]: value for name, value in zip(order, values, strict=True)}
            test_strategy = self.test_strategy or v["strategy"]
            out.append(Cell(test_minutes=self.test_minutes, test_strategy=test_strategy, **v))
        return out
