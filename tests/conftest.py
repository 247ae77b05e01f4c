"""Shared fixtures: one loaded Nao model per test session; the process table."""

from pathlib import Path
from types import SimpleNamespace

import pytest

from nao_kin import NaoModel


@pytest.fixture(scope="session")
def nao() -> NaoModel:
    return NaoModel.load()


def _children(pid: int) -> set[int]:
    """Processes whose parent is ``pid`` (from /proc)."""
    out = set()
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                stat = (entry / "stat").read_text()
            except OSError:
                continue
            if int(stat.rsplit(")", 1)[1].split()[1]) == pid:
                out.add(int(entry.name))
    return out


def _alive(pid: int) -> bool:
    """Running (a zombie has ended: it waits only to be reaped)."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return False
    return stat.rsplit(")", 1)[1].split()[0] != "Z"


@pytest.fixture
def procs() -> SimpleNamespace:
    """``procs.children(pid)`` and ``procs.alive(pid)``, read from /proc (Linux)."""
    if not Path("/proc/self/stat").exists():
        pytest.skip("needs /proc")
    return SimpleNamespace(children=_children, alive=_alive)
