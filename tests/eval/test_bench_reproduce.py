"""The reproduce benchmark: every stage timed on the real path (no timed assertions)."""

import json

import numba
import pytest

from eval.bench import format_table, run_all
from eval.bench import reproduce as bench
from eval.bench._reproduce_run import STAGES, StageClock, compile_events


@pytest.fixture(scope="module")
def quick_rows():
    return run_all(["reproduce"], quick=True)


def test_quick_run_times_every_stage(quick_rows):
    (row,) = quick_rows
    (run,) = row.extra["runs"].values()
    stages = run["stages_s"]
    assert list(stages) == list(STAGES)
    for stage in ("imports", "babbling", "training", "evaluation", "pointing experiment",
                  "figures", "writing"):
        assert stages[stage] > 0, stage
    assert stages["seeds in workers"] == 0.0  # one job: the seeds ran in this process
    assert all(v >= 0 for v in stages.values())
    assert run["process_wall_s"] >= sum(stages.values()) > 0
    assert run["n_seeds"] == 1


def test_table_and_json_carry_the_stages(quick_rows):
    text = format_table(quick_rows)
    for stage in STAGES:
        assert stage in text
    assert "slowest kernels to compile" in text
    d = quick_rows[0].to_dict()
    assert "notes" not in d
    json.dumps(d)  # serializable
    assert d["ratio"] == pytest.approx(d["ours_per_s"] / d["baseline_per_s"])


def test_compile_events_name_each_kernel_and_signature():
    from numba.core.event import install_recorder

    @numba.njit(cache=False)
    def inner(x):
        return x + 1

    @numba.njit(cache=False)
    def outer(x):
        return inner(x) * 2

    with install_recorder("numba:compile") as rec:
        outer(1)
        outer(1.5)
    events = compile_events(rec.buffer)
    # outer compiled twice (int, float); inner inside each: counted in outer's time
    assert [e["kernel"].rsplit(".", 1)[-1] for e in events] == ["outer", "outer"]
    assert all(e["seconds"] > 0 and e["t1"] > e["t0"] for e in events)
    kernels = bench.kernel_times({"compiled": events})
    assert len(kernels) == 1 and kernels[0]["signatures"] == 2


def test_stage_clock_counts_outermost_calls_and_restores():
    import eval.experiments.seed_run as seed_run

    clock = StageClock()
    original = seed_run.babble
    with clock.installed():
        assert seed_run.babble is not original
    assert seed_run.babble is original
    f = clock.wrap("x", lambda n: n if n == 0 else g(n - 1))
    g = f
    assert f(3) == 0
    assert len(clock.intervals["x"]) == 1  # the recursion counts once


def test_compilation_is_taken_out_of_the_stage_it_falls_in():
    from numba.core.event import install_recorder

    from eval.bench._reproduce_run import _overlap_s

    @numba.njit(cache=False)
    def kernel(x):
        return x * 3

    clock = StageClock()
    with install_recorder("numba:compile") as rec:
        clock.wrap("stage", kernel)(2)
    (event,) = compile_events(rec.buffer)
    spans = [(event["t0"], event["t1"])]
    inside = _overlap_s(clock.intervals["stage"], spans)
    assert inside == pytest.approx(event["seconds"])  # the same clock: all of it inside
    assert 0 <= clock.seconds("stage") - inside < clock.seconds("stage")
