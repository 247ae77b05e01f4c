"""eval.progress: a tqdm bar naming its stage with an ETA, drawn on a terminal only."""

import importlib
import io

import pytest

from babbling.person import PersonConfig
from eval.progress import Progress, is_terminal

rep = importlib.import_module("eval.experiments.reproduce")  # the package's name is the function


class FakeTerminal(io.StringIO):
    """A stream that says it is a terminal."""

    def isatty(self) -> bool:
        return True


def test_a_terminal_gets_the_count_from_zero_each_stage_and_an_eta():
    tty = FakeTerminal()
    with Progress(3, "babbling seed 3", stream=tty) as bar:
        first = tty.getvalue()
        bar.stage("training 15x15 on 10%", 1)
        bar.stage("writing the report", 1)
        bar.update(1)
    text = tty.getvalue()
    assert "babbling seed 3: 0/3" in first
    for shown in ("training 15x15 on 10%: 1/3", "writing the report: 2/3", "3/3"):
        assert shown in text
    assert "<" in first and "?" in first  # elapsed<remaining, unknown at the start
    assert bar.done == 3


@pytest.mark.parametrize("stream, enabled", [(io.StringIO(), True), (FakeTerminal(), False)])
def test_nothing_on_a_stream_that_is_no_terminal_or_when_disabled(stream, enabled):
    with Progress(4, "study", stream=stream, enabled=enabled) as bar:
        bar.label = "study: 5x5 babbling"
        bar.update(2)
        bar.update(5)
    assert stream.getvalue() == ""
    assert bar.done == 4 and not bar.enabled


def test_a_closed_stream_is_no_terminal():
    class Closed(io.StringIO):
        def isatty(self) -> bool:
            raise ValueError("I/O operation on closed file")

    assert not is_terminal(Closed()) and is_terminal(FakeTerminal())


def test_reproduce_counts_from_zero_to_the_real_total_naming_each_stage(tmp_path, monkeypatch):
    tty = FakeTerminal()
    monkeypatch.setattr("sys.stderr", tty)
    cfg = rep.ReproduceConfig(seeds=0, train_minutes=1.0, test_minutes=0.5, n_iterations=100,
                              person=PersonConfig(duration_s=5.0, n_frames=20))
    rep.reproduce(cfg, tmp_path / "report", progress=True, jobs=1)
    text = tty.getvalue()
    total = 2 + 2 * 3 + 2 + 3 + 2  # sessions, models, IK, pointing; claims, writes, manifest
    assert f"0/{total}" in text.split("\r")[1] and f"{total}/{total}" in text
    for stage in ("seed 0: babbling the training session (1 min)", "seed 0: training 15x15 on 10%",
                  "seed 0: pointing experiment", "testing the claims", "drawing the figures",
                  "writing the report page", "moving the folder into place"):
        assert stage in text, stage
    counts = [int(part.split(f"/{total} ")[0].rsplit(" ", 1)[1]) for part in text.split("\r")
              if f"/{total} " in part]
    assert counts == sorted(counts)


def test_a_requested_stop_is_raised_at_the_next_step():
    from eval import interrupts

    bar = Progress(3, "x", enabled=False)
    bar.update()
    interrupts.request()
    try:
        with pytest.raises(KeyboardInterrupt):
            bar.update()
    finally:
        interrupts.reset()
    assert bar.done == 1
    bar.update()
    assert bar.done == 2
