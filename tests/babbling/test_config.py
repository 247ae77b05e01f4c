"""Configurations validate on construction and round-trip through plain dicts."""

import dataclasses
import json
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from babbling.config import BabblingConfig, ObservationConfig, TrackingConfig
from babbling.errors import ConfigError
from babbling.goal import GoalBabbling
from babbling.strategies import (
    RandomTargets,
    RandomWalk,
    Uniform,
    get_strategy,
    strategy_from_dict,
    strategy_names,
    strategy_to_dict,
)
from nao_kin.model import BABBLING_RANGES_RAD as DEFAULT_RANGES_RAD

ALL_CONFIGS = [BabblingConfig, ObservationConfig, TrackingConfig, RandomTargets, Uniform,
               RandomWalk, GoalBabbling]


@pytest.mark.parametrize("cls", ALL_CONFIGS)
def test_defaults_round_trip_through_json(cls, nao):
    for cfg in (cls(), cls().bind(nao)):
        d = json.loads(json.dumps(cfg.to_dict()))
        assert cls.from_dict(d) == cfg


@pytest.mark.parametrize("cls", ALL_CONFIGS)
def test_binding_is_idempotent_and_leaves_the_body_free_config_alone(cls, nao):
    free = cls()
    bound = free.bind(nao)
    assert bound.bind(nao) == bound
    assert cls() == free  # bind returns a new configuration


def test_nested_config_round_trip():
    cfg = BabblingConfig(
        frame_rate_hz=15.0,
        observation=ObservationConfig(resolution_px=(320, 240), dropout_base=0.1),
        tracking=TrackingConfig(on_lost="hold", initial_posture_rad=(0.1, 0.2)),
    )
    again = BabblingConfig.from_dict(json.loads(json.dumps(cfg.to_dict())))
    assert again == cfg
    assert again.observation.resolution_px == (320, 240)
    assert isinstance(again.tracking, TrackingConfig)


@pytest.mark.parametrize("name", ["random_targets", "uniform", "random_walk"])
def test_strategy_round_trip_by_name(name):
    s = get_strategy(name)
    assert s.name == name
    assert strategy_from_dict(json.loads(json.dumps(strategy_to_dict(s)))) == s


def test_registry_lists_the_builtins():
    assert {"random_targets", "uniform", "random_walk"} <= set(strategy_names())


def test_configs_are_frozen():
    with pytest.raises(dataclasses.FrozenInstanceError):
        BabblingConfig().frame_rate_hz = 10.0


def test_scalars_are_canonicalized(nao):
    s = RandomTargets(max_speed_rad_s=0.4, ranges_rad=[[-0.5, 0.5], [0, 0.5], [0.5, 1.0],
                                                       [-1.0, -0.5]])
    assert s.max_speed_rad_s == 0.4
    assert s.bind(nao).max_speed_rad_s == (0.4, 0.4, 0.4, 0.4)
    assert s.ranges_rad[1] == (0.0, 0.5)
    assert isinstance(s.ranges_rad, tuple) and isinstance(s.ranges_rad[0], tuple)


def test_binding_resolves_the_body_defaults(nao):
    s = RandomTargets().bind(nao)
    assert s.ranges_rad == DEFAULT_RANGES_RAD
    assert s.max_speed_rad_s == (0.5,) * 4 and s.max_accel_rad_s2 == (2.0,) * 4
    tracking = TrackingConfig().bind(nao)
    assert tracking.search_posture_rad == (0.51, -0.23)  # the Nao's, as before
    assert TrackingConfig(search_posture_rad=(0.1, 0.2)).bind(nao).search_posture_rad == (
        0.1, 0.2)


@settings(max_examples=40, deadline=None)
@given(
    speed=st.floats(0.01, 5.0),
    accel=st.one_of(st.none(), st.floats(0.01, 50.0)),
    frac=st.tuples(st.floats(0.0, 0.45), st.floats(0.55, 1.0)),
    sync=st.booleans(),
)
def test_random_targets_round_trip_property(speed, accel, frac, sync):
    lo, hi = DEFAULT_RANGES_RAD[0]
    ranges = ((lo + frac[0] * (hi - lo), lo + frac[1] * (hi - lo)),) + DEFAULT_RANGES_RAD[1:]
    s = RandomTargets(ranges_rad=ranges, max_speed_rad_s=speed, max_accel_rad_s2=accel,
                      synchronized=sync)
    assert RandomTargets.from_dict(json.loads(json.dumps(s.to_dict()))) == s


@pytest.mark.parametrize(
    ("make", "words"),
    [
        (lambda: BabblingConfig(frame_rate_hz=-30), "frame_rate_hz"),
        (lambda: BabblingConfig(frame_rate_hz=math.nan), "frame_rate_hz"),
        (lambda: BabblingConfig(arm_encoder_noise_rad=-0.1), "arm_encoder_noise_rad"),
        (lambda: BabblingConfig(arm_lag_frames=-1), "arm_lag_frames"),
        (lambda: BabblingConfig(arm_lag_frames=1.5), "arm_lag_frames"),
        (lambda: BabblingConfig(observation={"dropout_base": 0.1}), "ObservationConfig"),
        (lambda: ObservationConfig(dropout_base=-0.01), "dropout_base"),
        (lambda: ObservationConfig(dropout_base=1.0), "dropout_base"),
        (lambda: ObservationConfig(exposure_s=-0.01), "exposure_s"),
        (lambda: ObservationConfig(depth_min_m=0.5, depth_max_m=0.2), "empty"),
        (lambda: ObservationConfig(resolution_px=(0, 400)), "resolution_px"),
        (lambda: ObservationConfig(max_view_angle_rad=2.0), "max_view_angle_rad"),
        (lambda: ObservationConfig(corner_noise_px=True), "corner_noise_px"),
        (lambda: TrackingConfig(on_lost="look around"), "choose one of"),
        (lambda: TrackingConfig(search_delay_s=-1.0), "search_delay_s"),
        (lambda: TrackingConfig(max_speed_rad_s=(1.0, -1.0)), "max_speed_rad_s"),
        (lambda: TrackingConfig(search_posture_rad=(0.0, "up")), "search_posture_rad"),
        (lambda: RandomTargets(max_speed_rad_s=-0.5), "max_speed_rad_s"),
        (lambda: RandomTargets(max_accel_rad_s2=0.0), "max_accel_rad_s2"),
        (lambda: RandomTargets(dwell_s=-0.1), "dwell_s"),
        (lambda: RandomTargets(ranges_rad=((0.2, 0.1),) + DEFAULT_RANGES_RAD[1:]), "empty"),
        (lambda: RandomTargets(ranges_rad=((0.1, 0.1),) + DEFAULT_RANGES_RAD[1:]), "empty"),
        (lambda: RandomTargets(ranges_rad=()), "one \\(low, high\\) pair per joint"),
        (lambda: RandomTargets(start_rad=(2.0, None)), "start_rad"),
        (lambda: RandomWalk(correlation_time_s=0.0), "correlation_time_s"),
        (lambda: RandomWalk(speed_sd_rad_s=(0.1, -0.2)), "speed_sd_rad_s"),
        (lambda: GoalBabbling(goal_low_m=(0.0, 0.0, 0.0)), "both goal_low_m and goal_high_m"),
        (lambda: get_strategy("goal_babbling_v9"), "unknown strategy"),
        (lambda: get_strategy("uniform", speed=1.0), "no field"),
        (lambda: BabblingConfig.from_dict({"framerate": 30}), "valid:"),
        (lambda: BabblingConfig.from_dict([1, 2]), "mapping"),
    ],
)
def test_invalid_configs_raise_on_construction(make, words):
    with pytest.raises(ConfigError, match=words):
        make()


@pytest.mark.parametrize(
    ("config", "words"),
    [
        (ObservationConfig(resolution_px=(600, 400)), "aspect ratio"),
        (TrackingConfig(search_posture_rad=(0.0, 1.0)), "body 'nao': HeadPitch"),
        (TrackingConfig(initial_posture_rad=(0.0, 0.0, 0.0)), "3 angles.*2 joints"),
        (BabblingConfig(tracking=TrackingConfig(search_posture_rad=(3.0, 0.0))), "HeadYaw"),
        (RandomTargets(ranges_rad=DEFAULT_RANGES_RAD[:3]), r"4 \(low, high\) pairs.*'nao'"),
        (RandomTargets(ranges_rad=DEFAULT_RANGES_RAD[:3] + ((-1.5, 0.2),)),
         "LElbowRoll of body 'nao'.*outside the joint limits"),
        (RandomTargets(ranges_rad=((-3.0, 0.0),) + DEFAULT_RANGES_RAD[1:]), "LShoulderPitch"),
        (RandomTargets(start_rad=(2.0, 0.0, 1.0, -1.0)), "LShoulderPitch.*ranges_rad"),
        (RandomTargets(max_speed_rad_s=(0.5, 0.5)), "2 values.*4 joints"),
        (RandomWalk(speed_sd_rad_s=(0.1, 0.2)), "speed_sd_rad_s"),
        (GoalBabbling(noise_rad=(0.1,) * 5), "noise_rad"),
    ],
)
def test_configs_are_checked_against_the_body(nao, config, words):
    with pytest.raises(ConfigError, match=words):
        config.check_body(nao)
    with pytest.raises(ConfigError, match=words):
        config.bind(nao)


def test_config_errors_are_value_errors():
    with pytest.raises(ValueError):
        BabblingConfig(frame_rate_hz=0)


def test_replace_validates():
    cfg = ObservationConfig()
    assert cfg.replace(dropout_base=0.2).dropout_base == 0.2
    with pytest.raises(ConfigError):
        cfg.replace(dropout_base=2.0)
