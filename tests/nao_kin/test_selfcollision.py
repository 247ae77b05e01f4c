"""Self-collision: constructed postures, and the compiled kernel against coal on random ones."""

import numpy as np
import pytest

from nao_kin.bodies import get_body
from nao_kin.selfcollision import (
    MARGIN_M,
    collision_pairs,
    in_collision,
    lever_arms_m,
    min_distance,
    segment_samples,
)
from nao_kin.selfcollision import reference as ref


@pytest.fixture(scope="module")
def nao():
    return get_body("nao")


def test_pairs_leave_out_the_chain_neighbour(nao):
    pairs = collision_pairs(nao).pairs
    assert ("LBicep_0", "torso_0") not in pairs  # the upper arm hangs from the torso
    assert ("l_wrist_0", "torso_0") in pairs and ("LForeArm_0", "RThigh_0") in pairs
    assert all(a in ("LBicep_0", "LForeArm_0", "l_wrist_0") for a, _ in pairs)


def test_hand_into_the_torso_collides_arm_forward_does_not(nao):
    forward = np.array([0.0, 0.0, 0.0, -0.0349])  # arm stretched forward
    hugging = np.array([1.2, -0.3142, 0.0, -1.5446])  # arm down, hand bent into the belly
    d_coal = ref.min_distance(nao, np.array([forward, hugging]))
    assert d_coal[0] > 3 * MARGIN_M and d_coal[1] < 0.0
    assert not in_collision(nao, forward) and in_collision(nao, hugging)


def test_kernel_is_a_lower_bound_and_agrees_with_coal(nao):
    rng = np.random.default_rng(16)
    n = 2000
    q = rng.uniform(nao.arm_lower, nao.arm_upper, (n, nao.n_arm))
    qh = rng.uniform(nao.head_lower, nao.head_upper, (n, nao.n_head))
    ours, _ = min_distance(nao, q, qh, margin_m=1.0)
    coal = ref.min_distance(nao, q, qh)
    clear = coal > 0
    assert (ours[clear] <= coal[clear] + 1e-7).all()  # never above the true distance
    flag_ours, flag_coal = ours <= MARGIN_M, coal <= MARGIN_M
    assert not (flag_coal & ~flag_ours).any()  # conservative: nothing missed
    extra = flag_ours & ~flag_coal
    # the extra flags lie within 3 mm beyond the margin (cylinder rims, box edges)
    assert (coal[extra] < MARGIN_M + 0.003).all() and extra.mean() < 0.01


def test_guard_kernel_decides_as_the_distance_kernel(nao):
    """The fused guard (FK inside, early exits) flags exactly the postures min_distance does."""
    from babbling._selfcollision import PathGuard

    guard = PathGuard(nao, MARGIN_M, 0.005)
    rng = np.random.default_rng(7)
    q = rng.uniform(nao.arm_lower, nao.arm_upper, (20000, nao.n_arm))
    d, _ = min_distance(nao, q, margin_m=MARGIN_M, include_head=False)
    free = guard.postures_free(q)
    assert 0.02 < free.mean() < 0.98
    np.testing.assert_array_equal(free, d > MARGIN_M)
    w = q[:201]
    seg, n_checked, at = guard.check_segments(w)
    dq = np.diff(w, axis=0)
    # never more samples than the fixed sampling that guarantees the same tolerance
    assert (n_checked <= segment_samples(lever_arms_m(nao, include_head=False), dq)).all()
    assert 0.1 < seg.mean() < 0.9
    for k in np.flatnonzero(~seg)[:20]:  # refused only at a sample within the margin
        dk, _ = min_distance(nao, w[k] + at[k] * dq[k], margin_m=MARGIN_M, include_head=False)
        assert dk <= MARGIN_M


def test_clear_segments_stay_clear_between_samples(nao):
    """Conservative advancement: a clear segment keeps coal's distance above margin - tolerance
    at every posture along it (checked every ~1 mm of the hand's travel), even where the
    segment grazes the body, with far fewer samples than the fixed sampling."""
    from babbling._selfcollision import PathGuard

    tol = 0.005
    guard = PathGuard(nao, MARGIN_M, tol)
    rng = np.random.default_rng(11)
    q = rng.uniform(nao.arm_lower, nao.arm_upper, (4000, nao.n_arm))
    w = q[guard.postures_free(q)][:601]
    seg, n_checked, at = guard.check_segments(w)
    assert (at[seg] == 1.0).all() and (at[~seg] < 1.0).all()
    dq = np.diff(w, axis=0)
    d_end = min_distance(nao, w[1:], margin_m=1.0, include_head=False)[0]
    # the clear segments that come closest to the body (their ends near it)
    closest = np.flatnonzero(seg)[np.argsort(d_end[seg])[:10]]
    sweep = np.abs(dq) @ lever_arms_m(nao, include_head=False)
    for k in closest:
        f = np.linspace(0.0, 1.0, int(sweep[k] / 0.001) + 2)
        coal = ref.min_distance(nao, w[k] + f[:, None] * dq[k], include_head=False)
        assert coal.min() > MARGIN_M - tol
    fixed = segment_samples(lever_arms_m(nao, include_head=False), dq, tol)
    assert n_checked.sum() < fixed.sum() / 4
