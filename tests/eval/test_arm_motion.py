"""The pointing experiment's moving arm: the follower's limits, arrival, lag, modes, determinism."""

import dataclasses

import numpy as np
import pytest

from babbling import babble
from babbling.person import PersonConfig
from babbling.strategies import RandomTargets
from eval.errors import EvalInputError
from eval.experiments.arm_motion import ArmMotion, follow
from eval.experiments.metrics import IK_LABEL
from eval.experiments.pointing import CAMERA_RATE_HZ, run_pointing
from eval.experiments.reproduce import ReproduceConfig
from eval.experiments.training import train_pair
from nao_kin import get_body
from som import MapSize, TrainingConfig

DT_S = 1.0 / CAMERA_RATE_HZ
#: Rounding allowed on a limit (relative): the follower's steps are exact but for an ulp.
TOL = 1e-9
PERSON = PersonConfig(n_detected=300)


def _rates(q: np.ndarray, start: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Speed and acceleration by finite differences, from ``start`` at rest, per frame."""
    p = np.vstack([start, start, q])
    v = np.diff(p, axis=0) / DT_S
    return v[1:], np.diff(v, axis=0) / DT_S


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_follower_keeps_every_joints_speed_and_acceleration_limits(seed):
    rng = np.random.default_rng(seed)
    speed, accel = rng.uniform(0.2, 3.0, 4), rng.uniform(0.5, 20.0, 4)
    # targets that jump every few frames, and noisy ones every frame
    cmd = np.vstack([np.repeat(rng.uniform(-2, 2, (60, 4)), rng.integers(1, 40), axis=0),
                     rng.uniform(-2, 2, (500, 4))])
    start = rng.uniform(-1, 1, 4)
    q = follow(cmd, start, speed, accel, DT_S)
    v, a = _rates(q, start)
    assert (np.abs(v) <= speed * (1 + TOL)).all()
    assert (np.abs(a) <= accel * (1 + TOL)).all()
    assert np.abs(v).max(axis=0) == pytest.approx(speed, rel=1e-6)  # the limits are used
    # within the hull of the start and the targets (so within the joint limits)
    lo, hi = np.minimum(cmd.min(0), start), np.maximum(cmd.max(0), start)
    assert ((q >= lo) & (q <= hi)).all()


@pytest.mark.parametrize("seed", range(6))
def test_a_constant_target_is_reached_without_overshoot_and_held(seed):
    rng = np.random.default_rng(seed)
    start, target = rng.uniform(-2, 2, 3), rng.uniform(-2, 2, 3)
    speed, accel = 0.5, 2.0
    q = follow(np.repeat(target[None], 600, axis=0), start, speed, accel, DT_S)
    side = np.sign(start - target)
    assert ((q - target) * side >= 0).all()  # never on the far side
    assert (np.diff(np.abs(q - target), axis=0) <= 0).all()  # closer every frame, no swing
    arrived = np.argmax((q == target).all(axis=1))
    assert (q[arrived:] == target).all()  # exactly on it, and it stays
    # about as soon as the time-optimal rest-to-rest motion (a trapezoid), within 2 frames
    d = np.abs(target - start).max()
    t_opt = d / speed + speed / accel if d >= speed**2 / accel else 2 * np.sqrt(d / accel)
    assert arrived * DT_S <= t_opt + 2 * DT_S


def test_without_limits_the_follower_is_the_command():
    cmd = np.random.default_rng(3).uniform(-2, 2, (50, 5))
    assert np.array_equal(follow(cmd, np.zeros(5), None, None, DT_S), cmd)


def test_a_jumping_target_is_reached_late():
    cmd = np.zeros((120, 2))
    cmd[30:] = [1.0, -0.5]
    q = follow(cmd, np.zeros(2), 0.5, 2.0, DT_S)
    err = np.abs(q - cmd).max(axis=1)
    assert (err[:30] == 0).all()
    assert err[30] > 0.9  # just after the jump the arm is still near where it was
    assert (np.diff(err[30:]) <= 0).all() and err[-1] == 0


def test_the_limits_default_to_the_babbling_strategys():
    defaults = {f.name: f.default for f in dataclasses.fields(RandomTargets)}
    m = ArmMotion()
    assert m.mode == "instant"
    assert m.max_speed_rad_s == defaults["max_speed_rad_s"] == RandomTargets().max_speed_rad_s
    assert m.max_accel_rad_s2 == defaults["max_accel_rad_s2"]


@pytest.mark.parametrize(("bad", "match"), [
    (dict(mode="jump"), "one of instant, follow"), (dict(max_speed_rad_s=0.0), "max_speed"),
    (dict(max_accel_rad_s2=-1.0), "max_accel"), (dict(max_speed_rad_s="fast"), "max_speed")])
def test_bad_motions_are_refused(bad, match):
    with pytest.raises(EvalInputError, match=match):
        ArmMotion(**bad)
    with pytest.raises(EvalInputError, match="arm_motion"):
        ReproduceConfig(arm_motion="jump")


@pytest.fixture(scope="module")
def runs():
    body = get_body("nao")
    ds = babble(1.5, seed=11, body=body)
    tiny = TrainingConfig(n_iterations=400)
    large = train_pair(ds.X, ds.Y, MapSize.parse("4x4"), seed=0, training=tiny)
    small = train_pair(ds.X, ds.Y, MapSize.parse("2x2"), seed=0, training=tiny)

    def run(mode, seed=0):
        return run_pointing(body, large, small, person=PERSON, seed=seed, arm_motion=mode)

    return run, {m: run(m) for m in ("instant", "follow")}


def test_instant_is_the_default_and_ignores_the_limits(runs):
    run, by_mode = runs
    slow = run(ArmMotion("instant", max_speed_rad_s=0.01))
    for other in (run(None), slow):
        for tag, tr in by_mode["instant"].tracks.items():
            assert np.array_equal(tr.q, other.tracks[tag].q)
            assert np.array_equal(tr.error_mm, other.tracks[tag].error_mm, equal_nan=True)


def test_results_record_the_mode(runs):
    _, by_mode = runs
    for mode, r in by_mode.items():
        assert r.summary()["arm_motion"] == ArmMotion(mode).to_dict()
    assert by_mode["follow"].summary()["arm_motion"]["max_speed_rad_s"] == 0.5


def test_the_moving_arm_keeps_the_speed_limit_between_logged_frames(runs):
    _, by_mode = runs
    r = by_mode["follow"]
    dt = np.diff(r.t_s)
    for tr in r.tracks.values():
        step = np.abs(np.diff(tr.q, axis=0))
        assert (step <= 0.5 * dt[:, None] * (1 + TOL) + 1e-12).all()
    # the instant arm jumps much faster than that
    step = np.abs(np.diff(by_mode["instant"].tracks[IK_LABEL].q, axis=0)) / dt[:, None]
    assert step.max() > 2.0


def test_the_moving_arm_lags_the_object_and_every_model_errs_more(runs):
    _, by_mode = runs
    inst, fol = by_mode["instant"], by_mode["follow"]
    seen = inst.detected & inst.reachable
    assert np.array_equal(seen, fol.detected & fol.reachable)  # same frames, same groups
    e_inst, e_fol = inst.tracks[IK_LABEL].error_mm[seen], fol.tracks[IK_LABEL].error_mm[seen]
    assert e_inst.max() < 1e-6  # the IK reaches the observed object at once
    assert e_fol.mean() > 10.0
    assert (e_fol > 1e-3).mean() > 0.9  # behind on almost every frame the object moves
    for tag in fol.maps:  # the maps lag too: errors grow on average
        assert np.nanmean(fol.tracks[tag].error_mm) > np.nanmean(inst.tracks[tag].error_mm)
    # the winner reading is what the map holds, not the arm: unchanged
    for tag in fol.maps:
        assert np.array_equal(fol.winners[tag].error_mm, inst.winners[tag].error_mm,
                              equal_nan=True)


def test_the_moving_arm_is_deterministic_by_seed(runs):
    run, by_mode = runs
    again, other = run("follow"), run("follow", seed=1)
    for tag, tr in by_mode["follow"].tracks.items():
        assert np.array_equal(tr.q, again.tracks[tag].q)
    assert not np.array_equal(by_mode["follow"].tracks[IK_LABEL].q[:50],
                              other.tracks[IK_LABEL].q[:50])


def test_reproduce_names_the_mode_on_its_command_line():
    assert "--arm-motion" not in ReproduceConfig().command()
    cfg = ReproduceConfig(arm_motion="follow")
    assert "--arm-motion follow" in cfg.command()
    assert cfg.to_dict()["arm_motion"] == "follow"
