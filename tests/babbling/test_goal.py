"""Goal babbling: deterministic by seed, follows its goals, explores the task space."""

from __future__ import annotations

import numpy as np
import pytest

from babbling import ConfigError, GoalBabbling, babble, get_strategy, occupied_voxels

RATE_HZ = 30.0
N = 3600  # two minutes


@pytest.fixture(scope="module")
def rollout():
    return GoalBabbling().rollout(N, RATE_HZ, np.random.default_rng(0))


def test_registered_and_round_trips():
    cfg = get_strategy("goal", goal_speed_m_s=0.2)
    assert isinstance(cfg, GoalBabbling)
    assert GoalBabbling.from_dict(cfg.to_dict()) == cfg


def test_deterministic_by_seed(rollout):
    again = GoalBabbling().rollout(N, RATE_HZ, np.random.default_rng(0))
    other = GoalBabbling().rollout(N, RATE_HZ, np.random.default_rng(1))
    np.testing.assert_array_equal(again.q_rad, rollout.q_rad)
    assert not np.array_equal(other.q_rad, rollout.q_rad)


def test_commands_stay_in_ranges_and_under_speed_limit(rollout):
    cfg = GoalBabbling()
    assert (rollout.q_rad >= cfg.low).all() and (rollout.q_rad <= cfg.high).all()
    step = np.abs(np.diff(rollout.q_rad, axis=0)).max(axis=0)
    assert (step <= np.array(cfg.max_speed_rad_s) / RATE_HZ + 1e-12).all()


def test_outcomes_follow_the_goals(rollout):
    # The inverse estimate steers the marker towards the current goal: much nearer
    # than to the goal of another moment.
    shuffled = np.roll(rollout.goals_m, N // 2, axis=0)
    off = np.linalg.norm(rollout.outcomes_m - shuffled, axis=1).mean()
    assert rollout.goal_error_m.mean() < 0.6 * off


def test_explores_the_task_space(rollout):
    # Without exploratory noise the arm only reaches what it already knows.
    frozen = GoalBabbling(noise_rad=1e-9).rollout(N, RATE_HZ, np.random.default_rng(0))
    assert occupied_voxels(rollout.outcomes_m) > 3 * occupied_voxels(frozen.outcomes_m)
    box = np.ptp(rollout.outcomes_m, axis=0)
    assert (box > 0.08).all()


def test_runs_through_the_observation_pipeline():
    d = babble(1.0, 3, "goal")
    assert d.strategy.name == "goal" and d.n_detections > 0.5 * d.n_frames


def test_rejects_an_empty_goal_box():
    with pytest.raises(ConfigError, match="goal box"):
        GoalBabbling(goal_low_m=(0.2, 0.0, 0.0), goal_high_m=(0.1, 0.1, 0.1))
