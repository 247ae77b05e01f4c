"""The readouts against each body's own IK, on every body of the registry."""

from __future__ import annotations

import numpy as np
import pytest

from babbling import babble
from eval.errors import EvalInputError
from eval.experiments.bodies import BODY_READOUTS, body_comparison
from eval.experiments.readouts import readout_errors
from eval.experiments.robots import (
    ANALYTIC_IK,
    NUMERICAL_IK,
    ik_label,
    rest_posture,
    robot_name,
    robot_names,
)
from eval.experiments.training import train_pair
from nao_kin import NaoKinError
from nao_kin.bodies import available_bodies, get_body
from som import TrainingConfig

TINY = dict(train_minutes=1.0, test_minutes=0.3, size="4x4",
            training=TrainingConfig(n_iterations=1500), n_test=300, n_ik=20)


@pytest.fixture(scope="module", params=available_bodies())
def comparison(request):
    body = get_body(request.param)
    return body, body_comparison(body, seed=3, **TINY)


def test_every_readout_and_the_bodys_own_ik(comparison):
    body, res = comparison
    assert res.body == body.name and res.map_size == "4x4"
    assert res.baseline == ik_label(body)
    assert list(res.reach_mm) == [*BODY_READOUTS, res.baseline]
    assert res.reach_mm[res.baseline].shape == (20,)
    assert all(v.shape == (res.n_test,) for k, v in res.reach_mm.items() if k != res.baseline)
    s = res.summaries()
    # the body-aware readout picks, among the winner's linked units, the one landing nearest
    assert s["body"].mean <= s["winner"].mean
    # the IK places the marker on the observed targets within reach (most of them)
    assert np.median(res.reach_mm[res.baseline]) < 1e-3
    assert 0 < res.n_voxels <= res.n_train


def test_same_seed_same_numbers():
    romeo = get_body("romeo")
    a, b = (body_comparison(romeo, seed=5, **TINY) for _ in range(2))
    for name in a.reach_mm:
        np.testing.assert_array_equal(a.reach_mm[name], b.reach_mm[name])
    c = body_comparison(romeo, seed=6, **TINY)
    assert not np.array_equal(a.reach_mm["winner"], c.reach_mm["winner"])


def test_readout_errors_judge_the_bodys_marker():
    """On a body other than the Nao, the reach error is measured at that body's marker."""
    tiago = get_body("tiago")
    data = babble(0.5, 2, body=tiago)
    model = train_pair(data.X, data.Y, "3x3", seed=0, training=TrainingConfig(n_iterations=500))
    X = data.X[:100]
    errors = readout_errors(tiago, model, X, data.X, data.Y, readouts=("winner",))
    q = tiago.check_arm(model.predict(X), clip=True)
    want = 1000.0 * np.linalg.norm(tiago.marker_position(q) - X, axis=1)
    np.testing.assert_allclose(errors["winner"].reach_mm, want, rtol=0, atol=1e-9)


def test_ik_labels_and_rest_postures():
    for name in available_bodies():
        body = get_body(name)
        assert ik_label(body) == (ANALYTIC_IK if name == "nao" else NUMERICAL_IK)
        q = rest_posture(body)
        assert q.shape == (body.n_arm,)
        body.check_arm(q)  # within the limits: raises otherwise


def test_robot_names_are_checked_against_the_registry():
    assert robot_names("romeo, nao,romeo") == ("romeo", "nao")
    assert robot_name("tiago") == "tiago"
    with pytest.raises(EvalInputError, match="unknown body 'asimo'.*romeo"):
        robot_name("asimo")
    with pytest.raises(EvalInputError, match="bodies: unknown body"):
        robot_names(["nao", "asimo"], "bodies")


def test_comparison_takes_a_body():
    with pytest.raises(NaoKinError, match="nao_kin Body"):
        body_comparison("romeo", **TINY)
