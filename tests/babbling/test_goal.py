"""Goal babbling: deterministic by seed, follows its goals, explores the task space."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from babbling import ConfigError, GoalBabbling, babble, get_strategy, occupied_voxels
from babbling.goal import TUNED_GOAL_BOXES_M, goal_box

RATE_HZ = 30.0
N = 3600  # two minutes


@pytest.fixture(scope="module")
def rollout(nao):
    return GoalBabbling().rollout(N, RATE_HZ, np.random.default_rng(0), nao)


def test_registered_and_round_trips():
    cfg = get_strategy("goal", goal_speed_m_s=0.2)
    assert isinstance(cfg, GoalBabbling)
    assert GoalBabbling.from_dict(cfg.to_dict()) == cfg


def test_deterministic_by_seed(rollout, nao):
    again = GoalBabbling().rollout(N, RATE_HZ, np.random.default_rng(0), nao)
    other = GoalBabbling().rollout(N, RATE_HZ, np.random.default_rng(1), nao)
    np.testing.assert_array_equal(again.q_rad, rollout.q_rad)
    assert not np.array_equal(other.q_rad, rollout.q_rad)


def test_commands_stay_in_ranges_and_under_speed_limit(rollout, nao):
    cfg = GoalBabbling().bind(nao)
    assert (rollout.q_rad >= cfg.low).all() and (rollout.q_rad <= cfg.high).all()
    step = np.abs(np.diff(rollout.q_rad, axis=0)).max(axis=0)
    assert (step <= np.array(cfg.max_speed_rad_s) / RATE_HZ + 1e-12).all()


def test_outcomes_follow_the_goals(rollout):
    # The inverse estimate steers the marker towards the current goal: much nearer
    # than to the goal of another moment.
    shuffled = np.roll(rollout.goals_m, N // 2, axis=0)
    off = np.linalg.norm(rollout.outcomes_m - shuffled, axis=1).mean()
    assert rollout.goal_error_m.mean() < 0.6 * off


def test_explores_the_task_space(rollout, nao):
    # Without exploratory noise the arm only reaches what it already knows.
    frozen = GoalBabbling(noise_rad=1e-9).rollout(N, RATE_HZ, np.random.default_rng(0), nao)
    assert occupied_voxels(rollout.outcomes_m) > 3 * occupied_voxels(frozen.outcomes_m)
    box = np.ptp(rollout.outcomes_m, axis=0)
    assert (box > 0.08).all()


def test_runs_through_the_observation_pipeline():
    d = babble(1.0, 3, "goal")
    assert d.strategy.name == "goal" and d.n_detections > 0.5 * d.n_frames


def test_the_goal_box_is_the_body_s(nao):
    bound = GoalBabbling().bind(nao)
    assert (bound.goal_low_m, bound.goal_high_m) == goal_box(nao) == TUNED_GOAL_BOXES_M["nao"]
    mine = GoalBabbling(goal_low_m=(0.1, 0.0, 0.0), goal_high_m=(0.2, 0.1, 0.1)).bind(nao)
    assert mine.goal_low_m == (0.1, 0.0, 0.0)


def test_a_derived_goal_box_spans_the_marker_workspace(nao):
    """A body without a tuned box gets the box its marker spans over the babbling ranges."""
    other = dataclasses.replace(nao, name="nao_renamed")
    low, high = goal_box(other)
    grid = np.stack(np.meshgrid(*(np.linspace(lo, hi, 7) for lo, hi in
                                  other.babbling_ranges_rad)), axis=-1).reshape(-1, 4)
    p = other.marker_position(grid)
    assert (p >= np.array(low)).all() and (p <= np.array(high)).all()
    assert (np.array(high) - p.max(axis=0) < 0.02).all()
    assert (p.min(axis=0) - np.array(low) < 0.02).all()


def test_rejects_an_empty_goal_box():
    with pytest.raises(ConfigError, match="goal box"):
        GoalBabbling(goal_low_m=(0.2, 0.0, 0.0), goal_high_m=(0.1, 0.1, 0.1))
