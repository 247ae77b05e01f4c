"""The person's configuration (validation, prefix-stable paths) and the pointing section."""

import numpy as np
import pytest

from babbling.errors import BabblingError, ConfigError
from babbling.person import MAX_LOG_RATE_HZ, PersonConfig, person_trajectory
from eval.report.pointing_page import FIGURES, pointing_figures, pointing_section


@pytest.mark.parametrize("kwargs, match", [
    (dict(n_detected=1), r"n_detected must be an integer >= 2"),
    (dict(n_detected=1.5), r"n_detected must be an integer"),
    (dict(n_detected=500, max_frames=100), r"max_frames \(100\) must be at least n_detected"),
    (dict(log_rate_hz=0), r"log_rate_hz must be a number in \(0, "),
    (dict(log_rate_hz=MAX_LOG_RATE_HZ * 2), r"log_rate_hz must be a number"),
    (dict(n_frames=1), r"n_frames must be an integer >= 2"),
    (dict(n_frames=10_000, duration_s=10.0), r"faster than the camera"),
    (dict(radius_m=(0.4, 0.2)), r"radius_m is empty"),
    (dict(radius_m=(0.1,)), r"radius_m must be a \(low, high\) pair"),
    (dict(elevation_deg=(-100.0, 0.0)), r"elevation_deg low must be a number in \[-90, 90\]"),
    (dict(segment_s=(0.0, 1.0)), r"segment_s low"),
])
def test_person_config_errors_are_babblings_own_and_say_what_to_fix(kwargs, match):
    with pytest.raises(ConfigError, match=match) as err:
        PersonConfig(**kwargs)
    assert isinstance(err.value, BabblingError)


def test_person_config_round_trips_and_says_its_mode():
    cfg = PersonConfig(n_detected=300, max_frames=900)
    assert PersonConfig.from_dict(cfg.to_dict()) == cfg
    assert not cfg.fixed_length and cfg.frame_budget == 900 and cfg.rate_hz == cfg.log_rate_hz
    fixed = PersonConfig(n_frames=400, duration_s=40.0)
    assert fixed.fixed_length and fixed.frame_budget == 400 and fixed.rate_hz == 10.0


def test_person_paths_are_prefix_stable_and_sampled_where_asked():
    cfg = PersonConfig()
    t = np.arange(3000) / 30.0
    long = person_trajectory(cfg, 5, t_s=t)
    short = person_trajectory(cfg, 5, t_s=t[:700])
    np.testing.assert_array_equal(short.p_torso_m, long.p_torso_m[:700])
    np.testing.assert_array_equal(short.speed_m_s, long.speed_m_s[:700])
    default = person_trajectory(PersonConfig(n_detected=50, max_frames=80), 5)
    assert default.t_s.shape == (80,)
    assert default.t_s[1] == pytest.approx(1.0 / cfg.rate_hz)
    with pytest.raises(ConfigError, match="non-decreasing"):
        person_trajectory(cfg, 5, t_s=np.array([0.0, 2.0, 1.0]))


def _summary(t_winner, t_posture, paper=True, rule="n_detected"):
    """A made-up summary in the shape of PointingResult.summary()."""
    def group(mean):
        return {"error_mm": {"mean": mean, "sd": 3.0, "n": 9},
                "error_true_mm": {"mean": mean, "sd": 3.0, "n": 9},
                "pointing_deg": {"mean": 4.5, "sd": 1.0, "n": 9}}

    def models(values):
        return {tag: {g: {"mean": v, "sd": 2.0, "n": 9} for g in
                      ("all", "within_reach", "beyond_reach")} for tag, v in values.items()}

    def ttest(t, p, diff):
        return {"a": "5x5", "b": "15x15", "t": t, "df": 8, "p": p, "mean_difference": diff}

    posture = ttest(*t_posture)
    return {
        "n_frames": 13, "n_detected": 9, "n_within_reach": 3, "duration_s": 1.3,
        "models": {"15x15": {"all": group(20.0), "within_reach": group(10.0),
                             "beyond_reach": group(30.0)},
                   "5x5": {"all": group(25.0), "within_reach": group(12.0),
                           "beyond_reach": group(33.0)},
                   "ik": {"all": group(5.0), "within_reach": group(0.0),
                          "beyond_reach": group(8.0)}},
        "baseline": "ik", "baseline_label": "analytic IK", "robot": "nao",
        "ttest": posture, "n_lost": 4,
        "lost": {"depth": 1, "out_of_image": 2, "grazing": 0, "dropout": 1, "unknown": 0},
        "stop": {"rule": rule, "n_detected": 9 if rule == "n_detected" else None,
                 "max_frames": 50, "rate_hz": 10.0},
        "within_reach_share": 3 / 9,
        "distance_m": {"arm_reach_m": 0.2, "all": {"mean": 0.25, "sd": 0.05, "n": 13},
                       "detected": {"mean": 0.24, "sd": 0.05, "n": 9},
                       "within_arm_reach_share": 0.375},
        "speed_m_s": {"mean": 0.1, "sd": 0.1, "n": 13},
        "ttest_reading": "posture",
        "readings": {"winner": {"models": models({"15x15": 17.0, "5x5": 23.0}),
                                "ttest": ttest(*t_winner)},
                     "posture": {"models": models({"15x15": 20.0, "5x5": 25.0, "ik": 5.0}),
                                 "ttest": posture}},
        "person": {"radius_m": [0.14, 0.4]},
        "paper": ({"models": {"5x5": [99.93, 32.1], "15x15": [80.32, 33.41]}, "t": 76.47,
                   "df": 1400} if paper else None),
    }


def test_the_section_states_the_frames_and_why_they_were_lost():
    text = pointing_section(_summary((7.0, 1e-4, 6.0), (3.0, 0.02, 5.0)), {})
    assert text.startswith("## The pointing experiment\n")
    assert "until 9 were detected" in text and "df 8" in text
    assert "13 frames" in text and "4 lost" in text
    assert "2 outside the image" in text and "1 outside the detector's depth range" in text
    assert "grazing" not in text  # causes with no frame are left out
    assert "38% of the frames lie within" in text and "(3 of 9)" in text
    assert "0.14 to 0.40 m" in text and "our guess" in text
    fixed = pointing_section(_summary((7.0, 1e-4, 6.0), (3.0, 0.02, 5.0), rule="n_frames"), {})
    assert "A fixed number of frames was logged" in fixed


def test_the_section_reports_both_readings_and_which_the_paper_likely_means():
    text = pointing_section(_summary((70.0, 1e-9, 6.0), (3.0, 0.02, 5.0)),
                            {**FIGURES, "trajectory": "traj.png"})
    assert "| `winner` | 23.0 ± 2.0 | 17.0 ± 2.0 | n/a (no map) | t(8) = 70.00" in text
    assert "| `posture` | 25.0 ± 2.0 | 20.0 ± 2.0 | 5.0 ± 2.0 | t(8) = 3.00, p = 0.02 |" in text
    assert "| the paper | 99.93 ± 32.1 | 80.32 ± 33.41 | | t(1400) = 76.47 |" in text
    assert "The `winner` reading's t is the nearer to the paper's 76.47" in text
    assert "The `winner` reading is the likelier one, though nothing in the paper settles it" \
        in text
    assert "hand positions determined by the SOMs" in text and "motor command" in text
    for name in (*FIGURES.values(), "traj.png"):
        assert f"({name})" in text
    near_posture = pointing_section(_summary((700.0, 1e-9, 6.0), (80.0, 1e-9, 5.0)), {})
    assert "The `posture` reading's t is the nearer" in near_posture


@pytest.mark.parametrize("ttest, verdict", [
    ((3.0, 0.01, 5.0), "a significantly lower error for 15x15"),
    ((-3.0, 0.01, -5.0), "a significantly lower error for 5x5"),
    ((1.0, 0.3, 1.0), "no significant difference between 5x5 and 15x15"),
])
def test_the_verdict_follows_the_test(ttest, verdict):
    text = pointing_section(_summary(ttest, (3.0, 0.01, 5.0)), {})
    assert "under `winner` " in text.lower()
    first = text.split("**Two readings")[1].split("; under `posture`")[0]
    assert verdict in first


def test_another_body_has_no_paper_row():
    s = _summary((7.0, 1e-4, 6.0), (3.0, 0.02, 5.0), paper=False)
    s["robot"] = "romeo"
    text = pointing_section(s, {})
    assert "| the paper |" not in text and "no paper figures for romeo" in text
    s["robot"] = "nao"  # the Nao with sizes the paper did not run
    text = pointing_section(s, {})
    assert "| the paper |" not in text and "The paper ran other map sizes than 5x5 and 15x15" \
        in text


def test_pointing_figures_writes_the_files(tmp_path):
    from eval.experiments.pointing_result import ModelTrack, PointingResult, WinnerTrack

    n = 30
    rng = np.random.default_rng(0)
    p = rng.normal(0.0, 0.1, (n, 3))
    detected = rng.random(n) < 0.8
    track = ModelTrack(np.zeros((n, 4)), p, np.abs(rng.normal(50, 5, n)), np.zeros(n),
                       np.zeros(n))
    result = PointingResult(
        np.arange(n) / 10.0, p, np.where(detected[:, None], p, np.nan), detected,
        rng.random(n) < 0.5, {"15x15": track, "5x5": track, "ik": track}, ("15x15", "5x5"),
        winners={"15x15": WinnerTrack(p, track.error_mm), "5x5": WinnerTrack(p, track.error_mm)},
        distance_m=rng.uniform(0.1, 0.4, n), arm_reach_m=0.2)
    names = pointing_figures(result, tmp_path)
    assert names == FIGURES
    for name in names.values():
        assert (tmp_path / name).stat().st_size > 0
    assert not list(tmp_path.glob(".*.tmp"))
