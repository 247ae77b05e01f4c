"""Babbling with the arm-collision protection: no frame within the margin, limits, determinism."""

import numpy as np
import pytest

from babbling import babble
from babbling.config import BabblingConfig, SelfCollisionConfig
from babbling.errors import ConfigError
from nao_kin.bodies import get_body
from nao_kin.selfcollision import reference as ref

ON = BabblingConfig(self_collision=SelfCollisionConfig(enabled=True))


@pytest.fixture(scope="module")
def sessions():
    return {s: babble(3.0, 5, s, config=ON) for s in ("random_targets", "uniform")}


@pytest.mark.parametrize("strategy", ["random_targets", "uniform"])
def test_no_frame_collides(sessions, strategy):
    nao = get_body("nao")
    d = sessions[strategy]
    q = d.frames.arm_cmd_rad[::7]
    sc = ON.self_collision
    coal = ref.min_distance(nao, q, include_head=False)
    assert (coal > sc.margin_m - sc.tolerance_m).all()
    assert d.summary().self_collision_skipped == d.self_collision_skipped >= 0


def test_uniform_redraws_postures(sessions):
    assert sessions["uniform"].self_collision_skipped > 0


def test_speed_and_accel_limits_hold(sessions):
    q = sessions["random_targets"].frames.arm_cmd_rad
    dt = 1.0 / ON.frame_rate_hz
    v = np.diff(q, axis=0) / dt
    a = np.diff(v, axis=0) / dt
    assert np.abs(v).max() <= 0.5 + 1e-9
    assert np.abs(a).max() <= 2.0 * 2 + 1e-6  # finite differences of a trapezoid: <= 2 A


def test_deterministic_by_seed(sessions):
    again = babble(3.0, 5, "random_targets", config=ON)
    assert again.fingerprint() == sessions["random_targets"].fingerprint()


def test_default_off_keeps_the_fingerprint():
    plain = babble(0.5, 1, "random_targets")
    assert plain.self_collision_skipped is None
    assert plain.fingerprint() == babble(0.5, 1, "random_targets",
                                         config=BabblingConfig()).fingerprint()
    assert "self_collision" not in BabblingConfig().fingerprint_dict()


def test_unsupported_strategy_is_refused():
    with pytest.raises(ConfigError, match="self_collision"):
        babble(0.1, 0, "random_walk", config=ON)


def test_skipped_count_round_trips_through_the_file(sessions, tmp_path):
    """The count is saved as optional metadata; a file without it reads as None."""
    from babbling import BabblingDataset

    d = sessions["random_targets"]
    back = BabblingDataset.load(d.save(tmp_path / "on.parquet"))
    assert back.self_collision_skipped == d.self_collision_skipped is not None
    assert back.fingerprint() == d.fingerprint()
    off = babble(0.2, 5, "random_targets")
    assert off.self_collision_skipped is None
    assert BabblingDataset.load(off.save(tmp_path / "off.parquet")).self_collision_skipped is None
