"""Timing helpers and the result row shared by every benchmark."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field


@dataclass(frozen=True)
class BenchRow:
    """One comparison: our path against its obvious alternative on the same data.

    Attributes
    ----------
    name : str
        What is timed, e.g. ``"hand FK"``.
    unit : str
        What a rate counts, e.g. ``"samples"``.
    ours : str
        Our implementation, e.g. ``"batched closed form (numba)"``.
    ours_per_s : float
        Our throughput, ``unit`` per second.
    baseline : str
        The alternative, e.g. ``"per-sample Pinocchio loop"``.
    baseline_per_s : float
        Its throughput on the same data.
    goal : str
        The goal from the issue, in words (e.g. ``">= 30x, >= 1e7/s"``).
    goal_met : bool
        Whether the figures above meet the goal.
    extra : dict
        Any other figures (accuracy, sizes), JSON-serializable.
    notes : str
        Plain text printed under the table (e.g. a stage-by-stage breakdown);
        not in :meth:`to_dict` (its figures go in ``extra``).
    """

    name: str
    unit: str
    ours: str
    ours_per_s: float
    baseline: str
    baseline_per_s: float
    goal: str
    goal_met: bool
    extra: dict = field(default_factory=dict)
    notes: str = ""

    @classmethod
    def with_rate_goal(
        cls,
        *,
        min_rate: float,
        min_ratio: float,
        extra: dict | None = None,
        **fields: object,
    ) -> BenchRow:
        """A row whose goal is ``ours_per_s >= min_rate`` and ``ratio >= min_ratio``.

        ``fields`` are the other attributes (``name``, ``unit``, ``ours``,
        ``ours_per_s``, ``baseline``, ``baseline_per_s``).
        """
        ours, base = float(fields["ours_per_s"]), float(fields["baseline_per_s"])
        return cls(
            goal=f">= {min_rate:.0e}/s and >= {min_ratio:.0f}x",
            goal_met=bool(ours >= min_rate and ours / base >= min_ratio),
            extra=dict(extra or {}),
            **fields,
        )

    @property
    def ratio(self) -> float:
        """How many times faster our path is than the baseline."""
        return self.ours_per_s / self.baseline_per_s

    def to_dict(self) -> dict:
        """Plain dict (for ``--json``), with the ratio added."""
        d = asdict(self)
        del d["notes"]
        d["ratio"] = self.ratio
        return d


def best_time_s(fn: Callable[[], object], repeat: int = 3, min_time_s: float = 0.0) -> float:
    """Best wall-clock time of ``fn()`` over ``repeat`` runs (seconds).

    The minimum is the least noisy estimate of what the code costs; runs go on
    past ``repeat`` until ``min_time_s`` has been spent in total.
    """
    best = float("inf")
    spent = 0.0
    runs = 0
    while runs < repeat or spent < min_time_s:
        t0 = time.perf_counter()
        fn()
        dt = time.perf_counter() - t0
        best = min(best, dt)
        spent += dt
        runs += 1
    return best


def _rate(x: float) -> str:
    return f"{x:,.0f}/s" if x >= 100 else f"{x:.3g}/s"


def format_table(rows: list[BenchRow]) -> str:
    """A plain-text table of the rows, one comparison per line; the rows' notes beneath."""
    header = ("benchmark", "ours", "baseline", "ratio", "goal", "met")
    lines = [header]
    for r in rows:
        lines.append(
            (
                r.name,
                f"{_rate(r.ours_per_s)} {r.unit} ({r.ours})",
                f"{_rate(r.baseline_per_s)} ({r.baseline})",
                f"{r.ratio:,.1f}x",
                r.goal,
                "yes" if r.goal_met else "NO",
            )
        )
    widths = [max(len(line[i]) for line in lines) for i in range(len(header))]
    out = []
    for k, line in enumerate(lines):
        out.append("  ".join(cell.ljust(w) for cell, w in zip(line, widths, strict=True)).rstrip())
        if k == 0:
            out.append("  ".join("-" * w for w in widths))
    out += [f"\n{r.name}: {r.notes}" for r in rows if r.notes]
    return "\n".join(out)
