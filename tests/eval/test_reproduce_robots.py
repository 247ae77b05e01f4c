"""``reproduce --robot NAME``: the paper's protocol on every body of the registry."""

import contextlib
import csv
import io
import json

import numpy as np
import pytest

from babbling import ObservationConfig
from babbling.person import PersonConfig, person_trajectory
from eval.cli import main
from eval.errors import EvalInputError
from eval.experiments.pointing import arm_reach_m, person_for, person_scale, pointing_observation
from eval.experiments.reproduce import ReproduceConfig
from nao_kin.bodies import available_bodies, get_body

SMALL = ["--seeds", "0", "--train-minutes", "1", "--test-minutes", "0.5", "--map", "3x3,4x4",
         "--iterations", "1000", "--pointing-frames", "200", "--quiet"]


@pytest.fixture(scope="module", params=available_bodies())
def run(request, tmp_path_factory):
    """A small ``reproduce --robot NAME`` run: (name, output folder, stdout)."""
    name = request.param
    out = tmp_path_factory.mktemp(f"reproduce-{name}")
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        assert main(["reproduce", "--robot", name, "--out", str(out), *SMALL]) == 0
    return name, out, buf.getvalue()


def _summary(out):
    return json.loads((out / "summary.json").read_text())


def test_the_run_is_about_its_body(run):
    name, out, printed = run
    s = _summary(out)
    body = get_body(name)
    assert s["config"]["robot"] == name and s["body"]["robot"] == name
    assert s["pointing"]["robot"] == name
    assert s["body"]["baseline"] == ("analytic IK" if name == "nao" else "numerical IK")
    assert s["pointing"]["baseline_label"] == s["body"]["baseline"]
    assert s["body"]["arm_reach_m"] == pytest.approx(arm_reach_m(body))
    assert s["body"]["object"]["marker_side_m"] == pytest.approx(
        pointing_observation(body).marker_side_m)
    # the scaled scene keeps the object in view about as often as on the Nao
    assert s["pointing"]["n_detected"] > 0.6 * s["pointing"]["n_frames"]
    assert f"robot {name}" in printed
    readme = (out / "README.md").read_text()
    assert f"--robot {name}" in readme or name == "nao"
    assert f"| {s['body']['baseline']} | none |" in (out / "table1.md").read_text()
    for fig in s["figures"].values():
        assert (out / fig).stat().st_size > 0, fig
    with open(out / "pointing.csv") as f:
        header = next(csv.reader(f))
    assert [c for c in header if c.startswith("ik_q")] == [f"ik_q{k}" for k in range(body.n_arm)]


def test_paper_figures_only_for_the_nao(run):
    name, out, _ = run
    with open(out / "table1.csv") as f:
        records = list(csv.DictReader(f))
    readme = (out / "README.md").read_text()
    maps = [r for r in records if r["map"] != "ik"]
    assert all(r["paper_mm_mean"] == "" for r in maps)  # 3x3 and 4x4: not in the paper
    if name == "nao":
        assert "no paper figures" not in readme
        assert readme.startswith("# nao-pointing: the paper, reproduced")
    else:
        assert readme.startswith(f"# nao-pointing: the paper's protocol on {name}")
        assert f"the paper's robot was a nao; no paper figures for {name}" in readme.lower()
        assert "not in the paper" not in readme and "the Nao's shoulder" not in readme
        assert "analytic IK" not in readme


def test_the_ik_reaches_what_it_says_is_reachable(run):
    name, out, _ = run
    with open(out / "pointing.csv") as f:
        frames = list(csv.DictReader(f))
    reachable = np.array([r["reachable"] == "1" for r in frames])
    detected = np.array([r["detected"] == "1" for r in frames])
    err = np.array([float(r["ik_error_mm"]) if r["ik_error_mm"] else np.nan for r in frames])
    both = reachable & detected
    assert both.any() and (~reachable).any()  # the object goes within and beyond reach
    assert np.nanmax(err[both]) < 1e-3
    body = get_body(name)
    q = np.array([[float(r[f"ik_q{k}"]) for k in range(body.n_arm)] for r in frames])
    tol = 1e-8  # the CSV's 9 significant digits
    assert (q >= body.arm_lower - tol).all() and (q <= body.arm_upper + tol).all()


def test_the_person_moves_around_the_bodys_shoulder_at_its_scale():
    nao = get_body("nao")
    default = PersonConfig()
    assert person_for(nao, default) is default and person_scale(nao) == 1.0
    a = person_trajectory(default, 4)
    b = person_trajectory(person_for(nao, default), 4, body=nao)
    np.testing.assert_array_equal(a.p_torso_m, b.p_torso_m)  # the Nao: the same trajectory
    for name in available_bodies():
        body = get_body(name)
        cfg = person_for(body, default)
        scale = arm_reach_m(body) / arm_reach_m(nao)
        np.testing.assert_allclose(cfg.radius_m, np.multiply(default.radius_m, scale))
        assert (cfg.azimuth_deg, cfg.elevation_deg) == (default.azimuth_deg,
                                                         default.elevation_deg)
        r = np.linalg.norm(person_trajectory(cfg, 4, body=body).p_torso_m
                           - body.shoulder_position, axis=1)
        assert r.max() <= cfg.radius_m[1] + 1e-9  # inside the ball of the farthest waypoint
        assert (r < arm_reach_m(body)).any() and (r > arm_reach_m(body)).any()
        camera = pointing_observation(body)  # the tag and the detector's range scale too
        assert camera.marker_side_m == pytest.approx(scale * ObservationConfig().marker_side_m)
        assert camera.depth_max_m == pytest.approx(scale * ObservationConfig().depth_max_m)
        assert camera.depth_min_m == ObservationConfig().depth_min_m
    same = ObservationConfig(corner_noise_px=0.5)
    assert pointing_observation(nao, same) is same


def test_command_line_of_the_config():
    cfg = ReproduceConfig(robot="talos", person=PersonConfig(n_frames=300))
    assert cfg.command() == ("nao-pointing reproduce --seeds 0-9 --robot talos "
                             "--pointing-frames 300")
    assert ReproduceConfig().command() == "nao-pointing reproduce --seeds 0-9"
    assert ReproduceConfig(seeds=0).command() == "nao-pointing reproduce --seeds 0"
    assert ReproduceConfig(robot="pr2").to_dict()["robot"] == "pr2"
    with pytest.raises(EvalInputError, match="robot: unknown body 'asimo'"):
        ReproduceConfig(robot="asimo")


def test_bad_robot_on_the_command_line(tmp_path, capsys):
    with pytest.raises(SystemExit):
        main(["reproduce", "--robot", "asimo", "--out", str(tmp_path)])
    assert "invalid choice: 'asimo'" in capsys.readouterr().err
