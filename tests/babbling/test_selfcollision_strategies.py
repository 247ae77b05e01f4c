"""The arm-collision protection per strategy: goal babbling stops short; the refusals say why."""

import numpy as np
import pytest

from babbling import babble
from babbling.config import BabblingConfig, SelfCollisionConfig
from babbling.errors import ConfigError
from babbling.strategies import get_strategy
from nao_kin.bodies import get_body
from nao_kin.selfcollision import reference as ref

ON = BabblingConfig(self_collision=SelfCollisionConfig(enabled=True))


@pytest.fixture(scope="module")
def pr2_goal():
    body = get_body("pr2")
    return body, babble(1.0, 5, "goal", body=body, config=ON), babble(1.0, 5, "goal", body=body)


def test_goal_babbling_never_collides_and_holds_frames(pr2_goal):
    body, on, off = pr2_goal
    sc = ON.self_collision
    assert (ref.min_distance(body, off.frames.arm_cmd_rad[::3], include_head=False) < 0).any()
    assert (ref.min_distance(body, on.frames.arm_cmd_rad[::3], include_head=False)
            > sc.margin_m - sc.tolerance_m).all()
    assert on.self_collision_skipped > 0 and off.self_collision_skipped is None
    held = np.all(np.diff(on.frames.arm_cmd_rad, axis=0) == 0.0, axis=1)
    assert held.sum() >= on.self_collision_skipped  # a held frame repeats the posture


def test_goal_babbling_is_deterministic_by_seed(pr2_goal):
    body, on, _ = pr2_goal
    assert babble(1.0, 5, "goal", body=body, config=ON).fingerprint() == on.fingerprint()
    assert babble(1.0, 6, "goal", body=body, config=ON).fingerprint() != on.fingerprint()


def test_goal_protection_that_never_blocks_changes_nothing():
    """On the Nao (goal box in front), seed 5 never comes near: the same commands as off."""
    on, off = babble(1.0, 5, "goal", config=ON), babble(1.0, 5, "goal")
    assert on.self_collision_skipped == 0
    np.testing.assert_array_equal(on.frames.arm_cmd_rad, off.frames.arm_cmd_rad)
    assert off.fingerprint() == babble(1.0, 5, "goal", config=BabblingConfig()).fingerprint()


@pytest.mark.parametrize(("strategy", "why"), [
    (get_strategy("random_walk"), "no targets to skip"),
    (get_strategy("random_targets", synchronized=False), "not one straight segment"),
])
def test_refused_strategies_say_why(strategy, why):
    with pytest.raises(ConfigError, match=why):
        babble(0.1, 0, strategy, config=ON)
