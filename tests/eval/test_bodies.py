"""Romeo's left arm: chain FK against Pinocchio, babbling under its camera, numerical IK."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from babbling.bodies import babble_body

from eval.experiments.bodies import BODY_READOUTS, NUMERICAL_IK, body_comparison
from nao_kin import URDFError
from nao_kin.bodies import load_body, romeo_left_arm
from som import TrainingConfig


@pytest.fixture(scope="module")
def romeo():
    return romeo_left_arm()


def test_chain_fk_agrees_with_pinocchio(romeo):
    rng = np.random.default_rng(0)
    q = rng.uniform(romeo.lower, romeo.upper, (20, romeo.n_joints))
    ours = romeo.positions(q)
    data = romeo.model.createData()
    fid, bid = romeo.model.getFrameId(romeo.end_frame), romeo.model.getFrameId(romeo.base_frame)
    for k in range(q.shape[0]):
        pin.framesForwardKinematics(romeo.model, data, romeo.configuration(q[k]))
        want = data.oMf[bid].actInv(data.oMf[fid]).translation
        np.testing.assert_allclose(ours[k], want, atol=1e-12)


def test_numerical_ik_reaches_reachable_targets(romeo):
    rng = np.random.default_rng(1)
    lo, hi = romeo.ranges_rad.T
    p = romeo.positions(rng.uniform(lo, hi, (10, romeo.n_joints)))
    q, reached = romeo.solve_ik(p)
    assert reached.all()
    np.testing.assert_allclose(romeo.positions(q), p, atol=1e-5)
    assert (q >= romeo.lower).all() and (q <= romeo.upper).all()


def test_babbling_is_seeded_and_mostly_seen(romeo):
    a, b = babble_body(romeo, 0.5, 3), babble_body(romeo, 0.5, 3)
    np.testing.assert_array_equal(a.X, b.X)
    assert a.detection_rate > 0.8
    assert a.n_voxels() > 100
    err = np.linalg.norm(a.X - a.p_true_m[a.detected], axis=1)
    assert np.median(err) < 0.01  # the camera's noise, millimetres


def test_comparison_runs_every_readout_and_the_ik(romeo):
    res = body_comparison(romeo, train_minutes=2, test_minutes=0.5, size="6x6",
                          training=TrainingConfig(n_iterations=2000), n_test=300, n_ik=5)
    assert set(res.reach_mm) == set(BODY_READOUTS) | {NUMERICAL_IK}
    s = res.summaries()
    assert s["body"].mean <= s["winner"].mean
    assert s[NUMERICAL_IK].mean < 1.0
    assert res.reach_mm[NUMERICAL_IK].shape == (5,)


def test_unknown_robot():
    with pytest.raises(URDFError, match="romeo"):
        load_body("asimo")


def test_babble_command_on_romeo(capsys):
    from eval.cli import main

    assert main(["babble", "--robot", "romeo", "--minutes", "0.2", "--quiet"]) == 0
    assert "robot romeo" in capsys.readouterr().out
