"""Babbling strategies: ranges, speed and acceleration limits, time correlation, the registry."""

from dataclasses import dataclass
from typing import ClassVar

import numpy as np
import pytest

from babbling.errors import ConfigError
from babbling.session import babble
from babbling.strategies import (
    RandomTargets,
    RandomWalk,
    StrategyConfig,
    Uniform,
    get_strategy,
    register_strategy,
)
from babbling.workspace import occupied_voxels
from nao_kin import NaoModel

FPS = 30.0
DT = 1.0 / FPS
NAO = NaoModel.load()


def run(strategy, n=6000, seed=0, body=NAO):
    return strategy.trajectory(n, FPS, np.random.default_rng(seed), body)


@pytest.mark.parametrize("strategy", [RandomTargets(), Uniform(), RandomWalk(),
                                      RandomTargets(synchronized=False, dwell_s=0.3)])
def test_postures_stay_in_the_ranges(strategy):
    q = run(strategy)
    assert q.shape == (6000, 4)
    assert np.isfinite(q).all()
    bound = strategy.bind(NAO)
    assert (q >= bound.low - 1e-12).all() and (q <= bound.high + 1e-12).all()
    np.testing.assert_array_equal(bound.low, NAO.babbling_ranges_rad[:, 0])
    assert np.array_equal(q, run(bound))  # binding first changes nothing


def test_an_unbound_strategy_has_no_ranges_yet():
    with pytest.raises(ConfigError, match="bind it to a body"):
        _ = Uniform().low


@pytest.mark.parametrize("synchronized", [True, False])
@pytest.mark.parametrize("accel", [(2.0, 1.0, 3.0, 0.5), None])
def test_random_targets_respects_speed_and_acceleration(synchronized, accel):
    s = RandomTargets(max_speed_rad_s=(0.5, 0.3, 0.8, 0.6), max_accel_rad_s2=accel,
                      synchronized=synchronized)
    q = run(s, 9000, seed=3)
    v = np.abs(np.diff(q, axis=0))
    assert (v <= np.array(s.max_speed_rad_s) * DT * (1 + 1e-9) + 1e-12).all()
    # the joints do use their speed: the limit is approached
    assert (v.max(axis=0) > 0.9 * np.array(s.max_speed_rad_s) * DT).all()
    if accel is not None:
        a = np.abs(np.diff(q, n=2, axis=0))
        assert (a <= np.array(accel) * DT**2 * (1 + 1e-6) + 1e-12).all()


def test_synchronized_joints_move_on_straight_lines():
    """One posture target for all joints: the direction in joint space changes only at targets."""

    def turns(q):
        d = np.diff(q, axis=0)
        d /= np.linalg.norm(d, axis=1, keepdims=True) + 1e-300
        cos = np.sum(d[1:] * d[:-1], axis=1)
        return np.mean(cos < 1 - 1e-9)

    assert turns(run(RandomTargets(synchronized=True))) < 0.05
    assert turns(run(RandomTargets(synchronized=False))) > 0.2


def test_random_targets_reach_their_targets_and_pause():
    s = RandomTargets(dwell_s=1.0)
    q = run(s, 3000, seed=1)
    still = np.all(np.diff(q, axis=0) == 0, axis=1)
    assert 0.2 < still.mean() < 0.8  # one second at rest at each target


def test_random_walk_speed_and_spread():
    s = RandomWalk(max_speed_rad_s=0.4, speed_sd_rad_s=0.3).bind(NAO)
    q = run(s, 20000, seed=2)
    assert (np.abs(np.diff(q, axis=0)) <= 0.4 * DT * (1 + 1e-9)).all()
    width = s.high - s.low
    assert (q.max(axis=0) - q.min(axis=0) > 0.9 * width).all()


def test_time_correlation():
    lag1 = [np.corrcoef(q[:-1, 0], q[1:, 0])[0, 1] for q in
            (run(RandomTargets()), run(RandomWalk()), run(Uniform()))]
    assert lag1[0] > 0.99 and lag1[1] > 0.99
    assert abs(lag1[2]) < 0.05


def test_first_percent_covers_a_small_part_of_the_workspace():
    """The paper's point: the first 1% of correlated babbling explores a small region.

    Compared with as many detections drawn at random from the whole session,
    the first 1% of random_targets occupies far fewer 1 cm voxels; for
    uniform (no time correlation) the first 1% is as good as a random subset.
    """
    rng = np.random.default_rng(0)
    ratios = {}
    for name in ("random_targets", "uniform"):
        ds = babble(40.0, seed=0, strategy=name)
        first = ds.first_fraction(0.01)
        n = first.n_detections
        assert abs(n - 0.01 * ds.n_detections) <= 1
        subset = ds.X[rng.choice(ds.n_detections, n, replace=False)]
        ratios[name] = occupied_voxels(first.X) / occupied_voxels(subset)
        assert occupied_voxels(first.X) < 0.2 * occupied_voxels(ds.X)
    assert ratios["random_targets"] < 0.6
    assert ratios["uniform"] > 0.85


def test_same_rng_same_trajectory_and_prefix():
    s = RandomTargets()
    a = run(s, 5000, seed=7)
    assert np.array_equal(a, run(s, 5000, seed=7))
    assert np.array_equal(a[:2000], run(s, 2000, seed=7))  # a longer session starts alike
    assert not np.array_equal(a, run(s, 5000, seed=8))


def test_get_strategy_with_parameters():
    s = get_strategy("random_targets", max_speed_rad_s=0.25, synchronized=False)
    assert s == RandomTargets(max_speed_rad_s=0.25, synchronized=False)
    with pytest.raises(ConfigError, match="not with a configuration"):
        get_strategy(s, dwell_s=1.0)


@register_strategy
@dataclass(frozen=True)
class _Sweep(StrategyConfig):
    """A plug-in strategy as issue 9's goal babbling would add one: a slow sweep."""

    name: ClassVar[str] = "test_sweep"
    period_s: float = 20.0

    def trajectory(self, n_frames, frame_rate_hz, rng, body):
        t = np.arange(n_frames) / frame_rate_hz
        phase = 0.5 - 0.5 * np.cos(2 * np.pi * t / self.period_s)
        mid = body.babbling_ranges_rad.mean(axis=1)
        half = 0.3 * np.ptp(body.babbling_ranges_rad, axis=1)  # the middle 60% of each range
        return mid - half + phase[:, None] * (2 * half)


@register_strategy
@dataclass(frozen=True)
class _Broken(StrategyConfig):
    name: ClassVar[str] = "test_broken"

    def trajectory(self, n_frames, frame_rate_hz, rng, body):
        return np.full((n_frames, body.n_arm), 3.0)


def test_plug_in_strategy_by_name_and_round_trip(tmp_path):
    ds = babble(1.0, seed=0, strategy="test_sweep")
    assert ds.strategy == _Sweep()
    assert ds.detection_rate > 0.5
    path = ds.save(tmp_path / "sweep.parquet")
    assert ds.load(path).strategy == _Sweep()


def test_a_strategy_leaving_the_limits_is_an_error():
    with pytest.raises(ConfigError, match="test_broken.*outside"):
        babble(0.1, seed=0, strategy="test_broken")


def test_registry_refuses_bad_or_clashing_classes():
    with pytest.raises(ConfigError, match="StrategyConfig"):
        register_strategy(int)

    @dataclass(frozen=True)
    class Other(StrategyConfig):
        name: ClassVar[str] = "uniform"

    with pytest.raises(ConfigError, match="already registered"):
        register_strategy(Other)


def test_the_packages_own_strategies_are_known_in_a_fresh_process():
    """``import babbling`` defers babbling.goal; its strategy must still resolve by name."""
    import subprocess
    import sys
    from pathlib import Path

    code = ("from babbling.strategies import get_strategy, strategy_names; "
            "assert 'goal' in strategy_names(); print(get_strategy('goal').name)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         cwd=Path(__file__).resolve().parents[2], check=True)
    assert out.stdout.strip() == "goal"
