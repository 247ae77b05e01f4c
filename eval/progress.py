"""A small progress bar with an ETA, written to stderr (never stdout)."""

from __future__ import annotations

import sys
import time
from typing import TextIO


class Progress:
    """Progress bar for a known number of steps.

    Parameters
    ----------
    total : int
        Number of steps expected.
    label : str
        Text shown before the bar.
    stream : file-like, optional
        Where to write; ``sys.stderr`` by default. Nothing is drawn when
        ``enabled`` is False.
    enabled : bool
        Set False to silence the bar (tests, ``--quiet``).
    min_interval_s : float
        Minimum time between two redraws.
    """

    def __init__(
        self,
        total: int,
        label: str = "",
        *,
        stream: TextIO | None = None,
        enabled: bool = True,
        min_interval_s: float = 0.1,
    ) -> None:
        self.total = max(int(total), 1)
        self.label = label
        self.stream = sys.stderr if stream is None else stream
        self.enabled = enabled
        self.min_interval_s = min_interval_s
        self.done = 0
        self._t0 = time.perf_counter()
        self._last_draw = -1.0

    def update(self, n: int = 1) -> None:
        """Advance by ``n`` steps and redraw if enough time has passed."""
        self.done = min(self.done + n, self.total)
        now = time.perf_counter()
        if self.done == self.total or now - self._last_draw >= self.min_interval_s:
            self._draw(now)

    def _draw(self, now: float) -> None:
        if not self.enabled:
            return
        self._last_draw = now
        frac = self.done / self.total
        elapsed = now - self._t0
        eta = elapsed * (1.0 - frac) / frac if frac > 0 else float("nan")
        width = 30
        bar = "#" * int(round(frac * width))
        self.stream.write(
            f"\r{self.label} [{bar:<{width}}] {self.done}/{self.total}"
            f" {100 * frac:5.1f}% elapsed {elapsed:6.1f}s eta {eta:6.1f}s"
        )
        if self.done == self.total:
            self.stream.write("\n")
        self.stream.flush()

    def close(self) -> None:
        """Finish the line (call once at the end, also on early exit)."""
        if self.enabled and self.done < self.total:
            self.stream.write("\n")
            self.stream.flush()

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def status(message: str, *, enabled: bool = True) -> None:
    """Write one progress line to stderr."""
    if enabled:
        print(message, file=sys.stderr, flush=True)
