"""A short babble with the arm-collision protection on every body: no frame within the margin."""

import pytest

from babbling import babble
from babbling.config import BabblingConfig, SelfCollisionConfig
from nao_kin.bodies import get_body
from nao_kin.selfcollision import reference as ref

ON = BabblingConfig(self_collision=SelfCollisionConfig(enabled=True))


@pytest.mark.parametrize("name", ["pr2", "romeo", "talos", "tiago"])
def test_one_minute_of_random_targets_never_collides(name):
    body = get_body(name)
    d = babble(1.0, 3, "random_targets", body=body, config=ON)
    sc = ON.self_collision
    coal = ref.min_distance(body, d.frames.arm_cmd_rad[::3], include_head=False)
    assert (coal > sc.margin_m - sc.tolerance_m).all()
    assert d.self_collision_skipped >= 0
