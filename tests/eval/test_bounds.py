"""The memory bounds: formatting, the soft bound lifted by --force, the hard one not."""

from __future__ import annotations

import pytest

from eval import bounds
from eval.bounds import SOFT_BOUND_BYTES, check_memory, format_bytes
from eval.errors import EvalInputError


@pytest.mark.parametrize(("n_bytes", "text"), [(0, "0 B"), (1023, "1023 B"), (1024, "1.0 KiB"),
                                               (8e12, "7.3 TiB"), (150 * 2**20, "150 MiB")])
def test_format_bytes(n_bytes, text):
    assert format_bytes(n_bytes) == text


def test_under_the_soft_bound_passes():
    check_memory("--map 5x5: a map pair", SOFT_BOUND_BYTES)


def test_the_soft_bound_names_the_estimate_and_the_force_flag():
    with pytest.raises(EvalInputError, match=r"--map 100x100.* needs 1\.5 GiB.*--force"):
        check_memory("--map 100x100: a map pair", 1.5 * 2**30)
    check_memory("--map 100x100: a map pair", 1.5 * 2**30, force=True)


def test_without_a_force_flag_the_soft_bound_is_hard():
    with pytest.raises(EvalInputError) as info:
        check_memory("x", 2 * SOFT_BOUND_BYTES, force_flag=None)
    assert "--force" not in str(info.value)


def test_the_hard_bound_is_the_machine(monkeypatch):
    monkeypatch.setattr(bounds, "physical_memory_bytes", lambda: 4 * SOFT_BOUND_BYTES)
    with pytest.raises(EvalInputError, match="more than this machine's 4.0 GiB"):
        check_memory("--map 1000x1000: a map pair", 8e12, force=True)
