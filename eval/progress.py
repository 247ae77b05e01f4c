"""Progress on stderr (never stdout): a tqdm bar naming its stage, with an ETA.

:class:`Progress` draws a `tqdm <https://tqdm.github.io>`_ bar for a known
number of steps; its :attr:`Progress.label` names the stage running now
(``"babbling seed 3"``, ``"training 15x15 on 10%"``, ``"writing the
report"``) and tqdm shows the count, the elapsed time and the time left. It
draws ``0/total`` as soon as it is made. Nothing is drawn when the caller
passes ``enabled=False`` (``--quiet``) or when the stream is not a terminal
(a log file, a pipe, a test's capture): :func:`is_terminal` decides.
"""

from __future__ import annotations

import sys
from typing import TextIO

from eval import interrupts

#: tqdm's line: the stage, the count, the percentage, the bar, elapsed<left.
BAR_FORMAT = "{desc}: {n_fmt}/{total_fmt} {percentage:3.0f}%|{bar}| [{elapsed}<{remaining}]"


def is_terminal(stream: TextIO) -> bool:
    """Whether ``stream`` is a terminal (progress is drawn only there)."""
    isatty = getattr(stream, "isatty", None)
    try:
        return bool(isatty()) if callable(isatty) else False
    except (OSError, ValueError):  # a closed or detached stream
        return False


class Progress:
    """Progress bar for a known number of steps, naming the stage that runs.

    Parameters
    ----------
    total : int
        Number of steps expected.
    label : str
        The stage (or the task) shown before the count; change it through
        :attr:`label` or :meth:`stage` as the work goes on.
    stream : file-like, optional
        Where to write; ``sys.stderr`` by default.
    enabled : bool
        Set False to silence the bar (tests, ``--quiet``). The bar is also
        silent when ``stream`` is not a terminal (:func:`is_terminal`).
    min_interval_s : float
        Minimum time between two redraws on :meth:`update`, s.

    Attributes
    ----------
    total : int
    done : int
        Steps done so far (at most :attr:`total`).
    enabled : bool
        Whether anything is drawn.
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
        self.stream = sys.stderr if stream is None else stream
        self.enabled = bool(enabled) and is_terminal(self.stream)
        self.done = 0
        self._label = str(label).rstrip()
        self._bar = None
        if self.enabled:
            from tqdm import tqdm  # here: importing this module stays light (--help)

            self._bar = tqdm(total=self.total, desc=self._label, file=self.stream,
                             mininterval=min_interval_s, bar_format=BAR_FORMAT,
                             dynamic_ncols=True, leave=True)

    @property
    def label(self) -> str:
        """The stage shown before the count; setting it redraws the bar."""
        return self._label

    @label.setter
    def label(self, value: str) -> None:
        self._label = str(value).rstrip()
        if self._bar is not None:
            self._bar.set_description_str(self._label, refresh=True)

    def stage(self, name: str, done: int = 0) -> None:
        """Advance by ``done`` steps (the stages just finished) and name the stage that starts."""
        self._label = str(name).rstrip()
        if self._bar is not None:
            self._bar.set_description_str(self._label, refresh=False)
        self.update(done)
        if self._bar is not None:
            self._bar.refresh()

    def update(self, n: int = 1) -> None:
        """Advance by ``n`` steps (never past :attr:`total`); a safe point to stop at.

        A Ctrl-C that a library swallowed since the last step is raised here
        (:func:`eval.interrupts.check`).
        """
        interrupts.check()
        step = max(0, min(int(n), self.total - self.done))
        self.done += step
        if self._bar is not None and step:
            self._bar.update(step)

    def close(self) -> None:
        """Finish the line (call once at the end, also on early exit)."""
        if self._bar is not None:
            self._bar.close()
            self._bar = None

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def status(message: str, *, enabled: bool = True) -> None:
    """Write one progress line to stderr."""
    if enabled:
        print(message, file=sys.stderr, flush=True)


__all__ = ["BAR_FORMAT", "Progress", "is_terminal", "status"]
