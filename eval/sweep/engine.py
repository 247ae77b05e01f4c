"""Where the cells run: joblib on this machine, or a Dask distributed cluster.

An engine is a context manager (``with engine:`` starts and stops its
workers) with ``map_unordered(fn, items)``, a generator of ``fn(item)`` in
the order the results come back. The caller (:func:`eval.sweep.run_sweep`)
writes each result as it arrives, so the workers need no access to the store:
a remote cluster only needs nao-pointing installed, in the same version.

Results do not depend on the engine: a cell's numbers come from its config
alone (see :mod:`eval.sweep.cell`).
"""

from __future__ import annotations

import functools
import os
import re
import warnings
from collections.abc import Callable, Iterable, Iterator

from eval.errors import EvalError, EvalInputError
from eval.sweep.cell import warm_up
from eval.workers import watch_parent, watched
from nao_kin.files import package_version

#: The schemes a sweep can reach a Dask scheduler by (TLS would need certificates, and UCX
#: its own library, which ``sweep`` has no flags for).
SCHEMES = ("tcp", "ws")
_HOST = re.compile(r"^(\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9](?:[A-Za-z0-9.-]*[A-Za-z0-9])?)$")


def scheduler_address(text: str, flag: str = "--scheduler") -> str:
    """Check a Dask scheduler address, ``[tcp://]HOST:PORT`` or ``ws://HOST:PORT``.

    HOST is a name, an IPv4 address or a bracketed IPv6 address
    (``tcp://[::1]:8786``); PORT is 1-65535, always given (Dask has no default
    for a client). Nothing is contacted.

    Returns
    -------
    str
        The address with its scheme (``tcp://`` when none was given).

    Raises
    ------
    EvalInputError
        Naming ``flag`` and the form expected.
    """
    form = f"give {flag} as tcp://HOST:PORT (or HOST:PORT, ws://HOST:PORT), e.g. tcp://10.0.0.5:8786"
    address = str(text).strip()
    scheme, sep, rest = address.partition("://")
    if not sep:
        scheme, rest = "tcp", address
    if scheme not in SCHEMES:
        raise EvalInputError(f"{flag} {text!r}: the scheme {scheme + '://'!r} is not supported; "
                             f"{form}")
    host, colon, port = rest.rpartition(":")
    if not colon or not _HOST.match(host) or (":" in host and not host.startswith("[")):
        raise EvalInputError(f"{flag} {text!r} is not a scheduler address; {form}")
    if not port.isdigit() or not 1 <= int(port) <= 65535:
        raise EvalInputError(f"{flag} {text!r}: the port must be a number in 1..65535; {form}")
    return f"{scheme}://{host}:{int(port)}"


class JoblibEngine:
    """joblib's process pool (loky) on this machine; ``n_jobs=1`` runs in this process.

    Parameters
    ----------
    n_jobs : int
        Number of worker processes (``-1``: one per core).
    """

    def __init__(self, n_jobs: int = 1) -> None:
        if isinstance(n_jobs, bool) or not isinstance(n_jobs, int) or n_jobs == 0 or n_jobs < -1:
            raise EvalInputError(f"jobs must be an integer >= 1 (or -1: all cores), got {n_jobs!r}")
        self.n_jobs = n_jobs

    def describe(self) -> str:
        """One line for the progress output."""
        return "in this process" if self.n_jobs == 1 else f"joblib, {self.n_jobs} processes"

    @property
    def concurrency(self) -> int:
        """How many tasks run at once."""
        return (os.cpu_count() or 1) if self.n_jobs == -1 else self.n_jobs

    def __enter__(self) -> JoblibEngine:
        return self

    def __exit__(self, *exc: object) -> None:
        return None

    def map_unordered(self, fn: Callable, items: Iterable) -> Iterator:
        """``fn(item)`` for each item, as they finish."""
        items = list(items)
        if self.n_jobs == 1:
            yield from map(fn, items)
            return
        from joblib import Parallel, delayed

        me = os.getpid()  # the workers end with this process (eval.workers)
        results = Parallel(n_jobs=self.n_jobs, return_as="generator_unordered")(
            delayed(watched)(fn, me, item) for item in items)
        try:
            for result in results:  # noqa: UP028 (`yield from` would close joblib first)
                yield result
        finally:  # stopped early: the tasks not taken are dropped on purpose, quietly
            with warnings.catch_warnings():
                warnings.filterwarnings("ignore", r"(?s).*tasks .*(executed|cancelled)",
                                        UserWarning)
                results.close()


class DaskEngine:
    """A Dask distributed cluster: an existing one (``scheduler``) or a local one (``n_workers``).

    Parameters
    ----------
    scheduler : str, optional
        Address of a running scheduler, e.g. ``"tcp://10.0.0.5:8786"``.
    n_workers : int, optional
        Start a :class:`distributed.LocalCluster` of this many worker
        processes, one thread each (when no ``scheduler`` is given).
    warm : bool
        Warm every worker up (model built, compiled kernels loaded) on entry
        and check that all run the same nao-pointing version as this process.
    timeout_s : float
        How long to try to reach the ``scheduler``.

    Notes
    -----
    Nested ``with`` blocks share one connection: enter the engine once to run
    several sweeps on the same warm cluster (``run_sweep`` enters it again).

    Raises
    ------
    EvalInputError
        Unless exactly one of ``scheduler`` and ``n_workers`` is given.
    """

    def __init__(self, scheduler: str | None = None, n_workers: int | None = None, *,
                 warm: bool = True, timeout_s: float = 10.0) -> None:
        if (scheduler is None) == (n_workers is None):
            raise EvalInputError("give a Dask scheduler address or a number of local workers")
        if n_workers is not None and (isinstance(n_workers, bool)
                                      or not isinstance(n_workers, int) or n_workers < 1):
            raise EvalInputError(f"dask-local needs a number of workers >= 1, got {n_workers!r}")
        if scheduler is not None:
            scheduler = scheduler_address(scheduler, "scheduler")
        self.scheduler, self.n_workers, self.warm = scheduler, n_workers, warm
        self.timeout_s = timeout_s
        self.client = None
        self._cluster = None
        self._depth = 0

    def describe(self) -> str:
        """One line for the progress output."""
        if self.scheduler is not None:
            return f"Dask cluster at {self.scheduler}"
        return f"Dask LocalCluster, {self.n_workers} worker processes"

    def __enter__(self) -> DaskEngine:
        """Connect (or start the local cluster) and warm up; nested ``with`` blocks reuse it."""
        self._depth += 1
        if self.client is None:
            try:
                self._connect()
            except BaseException:
                self.__exit__()
                raise
        return self

    def _connect(self) -> None:
        from distributed import Client, LocalCluster

        try:
            if self.scheduler is None:
                self._cluster = LocalCluster(n_workers=self.n_workers, threads_per_worker=1,
                                             processes=True, dashboard_address=":0")
                self.client = Client(self._cluster)
                # the local workers end with this process (eval.workers)
                self.client.run(watch_parent, os.getpid())
            else:
                self.client = Client(self.scheduler, timeout=self.timeout_s)
        except OSError as exc:
            raise EvalInputError(
                f"cannot reach the Dask scheduler at {self.scheduler!r} ({exc}); start one with "
                "`dask scheduler` and workers with `dask worker ADDRESS`") from None
        if self.warm:
            self.warm_up()

    @property
    def concurrency(self) -> int:
        """How many tasks run at once: the cluster's worker threads (inside ``with`` only)."""
        if self.client is None:
            raise EvalError("use the DaskEngine inside a `with` block")
        return max(1, sum(self.client.nthreads().values()))

    def warm_up(self) -> dict:
        """Warm every worker up; returns ``{worker address: {"pid", "version"}}``.

        Raises
        ------
        EvalError
            If a worker runs another nao-pointing version than this process.
        """
        info = self.client.run(warm_up)
        mine = package_version()
        other = {addr: w["version"] for addr, w in info.items() if w["version"] != mine}
        if other:
            raise EvalError(f"Dask workers run other nao-pointing versions {other} than this "
                            f"process ({mine}); install the same version on every worker")
        return info

    def __exit__(self, *exc: object) -> None:
        """Disconnect (and stop the local cluster) when the outermost ``with`` block ends."""
        self._depth = max(self._depth - 1, 0)
        if self._depth:
            return
        if self.client is not None:
            self.client.close()
            self.client = None
        if self._cluster is not None:
            self._cluster.close()
            self._cluster = None

    def map_unordered(self, fn: Callable, items: Iterable) -> Iterator:
        """``fn(item)`` for each item, as they finish (pending ones cancelled on early exit)."""
        from distributed import as_completed

        if self.client is None:
            raise EvalError("use the DaskEngine inside a `with` block")
        if self._cluster is not None:  # a local worker restarted by its nanny is watched too
            fn = functools.partial(watched, fn, os.getpid())
        futures = self.client.map(fn, list(items), pure=False)
        try:
            for future in as_completed(futures):
                yield future.result()
        finally:
            self.client.cancel(futures)


def make_engine(jobs: int | None = None, scheduler: str | None = None,
                dask_local: int | None = None) -> JoblibEngine | DaskEngine:
    """The engine of the command-line options: at most one of them (joblib, 1 job by default).

    Raises
    ------
    EvalInputError
        If more than one is given, or a value is invalid.
    """
    given = [name for name, v in (("--jobs", jobs), ("--scheduler", scheduler),
                                  ("--dask-local", dask_local)) if v is not None]
    if len(given) > 1:
        raise EvalInputError(f"choose one engine; got {' and '.join(given)}")
    if scheduler is not None or dask_local is not None:
        return DaskEngine(scheduler=scheduler, n_workers=dask_local)
    return JoblibEngine(1 if jobs is None else jobs)
