"""Configurations validate on construction and round-trip through plain dicts."""

import dataclasses
import json
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from babbling.config import BabblingConfig, ObservationConfig, TrackingConfig
from babbling.errors import ConfigError
from babbling.strategies import (
    DEFAULT_RANGES_RAD,
    RandomTargets,
    RandomWalk,
    Uniform,
    get_strategy,
    strategy_from_dict,
    strategy_names,
    strategy_to_dict,
)

ALL_CONFIGS = [BabblingConfig, ObservationConfig, TrackingConfig, RandomTargets, Uniform,
               RandomWalk]


@pytest.mark.parametrize("cls", ALL_CONFIGS)
def test_defaults_round_trip_through_json(cls):
    cfg = cls()
    d = json.loads(json.dumps(cfg.to_dict()))
    assert cls.from_dict(d) == cfg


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


def test_scalars_are_canonicalized():
    s = RandomTargets(max_speed_rad_s=0.4, ranges_rad=[[-0.5, 0.5], [0, 0.5], [0.5, 1.0],
                                                       [-1.0, -0.5]])
    assert s.max_speed_rad_s == (0.4, 0.4, 0.4, 0.4)
    assert s.ranges_rad[1] == (0.0, 0.5)
    assert isinstance(s.ranges_rad, tuple) and isinstance(s.ranges_rad[0], tuple)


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
        (lambda: ObservationConfig(resolution_px=(600, 400)), "camera mode"),
        (lambda: ObservationConfig(max_view_angle_rad=2.0), "max_view_angle_rad"),
        (lambda: ObservationConfig(corner_noise_px=True), "corner_noise_px"),
        (lambda: TrackingConfig(on_lost="look around"), "choose one of"),
        (lambda: TrackingConfig(search_delay_s=-1.0), "search_delay_s"),
        (lambda: TrackingConfig(max_speed_rad_s=(1.0, -1.0)), "max_speed_rad_s"),
        (lambda: TrackingConfig(search_posture_rad=(0.0, 1.0)), "HeadPitch"),
        (lambda: RandomTargets(max_speed_rad_s=-0.5), "max_speed_rad_s"),
        (lambda: RandomTargets(max_accel_rad_s2=0.0), "max_accel_rad_s2"),
        (lambda: RandomTargets(dwell_s=-0.1), "dwell_s"),
        (lambda: RandomTargets(ranges_rad=((0.2, 0.1),) + DEFAULT_RANGES_RAD[1:]), "empty"),
        (lambda: RandomTargets(ranges_rad=((0.1, 0.1),) + DEFAULT_RANGES_RAD[1:]), "empty"),
        (lambda: RandomTargets(ranges_rad=DEFAULT_RANGES_RAD[:3]), r"4 \(low, high\) pairs"),
        (lambda: RandomTargets(ranges_rad=DEFAULT_RANGES_RAD[:3] + ((-1.5, 0.2),)),
         "outside the joint limits"),
        (lambda: RandomTargets(ranges_rad=((-3.0, 0.0),) + DEFAULT_RANGES_RAD[1:]),
         "LShoulderPitch"),
        (lambda: RandomTargets(start_rad=(2.0, 0.0, 1.0, -1.0)), "ranges_rad"),
        (lambda: RandomWalk(correlation_time_s=0.0), "correlation_time_s"),
        (lambda: RandomWalk(speed_sd_rad_s=(0.1, 0.2)), "speed_sd_rad_s"),
        (lambda: get_strategy("goal_babbling_v9"), "unknown strategy"),
        (lambda: get_strategy("uniform", speed=1.0), "no field"),
        (lambda: BabblingConfig.from_dict({"framerate": 30}), "valid:"),
        (lambda: BabblingConfig.from_dict([1, 2]), "mapping"),
    ],
)
def test_invalid_configs_raise_on_construction(make, words):
    with pytest.raises(ConfigError, match=words):
        make()


def test_config_errors_are_value_errors():
    with pytest.raises(ValueError):
        BabblingConfig(frame_rate_hz=0)


def test_replace_validates():
    cfg = ObservationConfig()
    assert cfg.replace(dropout_base=0.2).dropout_base == 0.2
    with pytest.raises(ConfigError):
        cfg.replace(dropout_base=2.0)
