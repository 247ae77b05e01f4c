"""Self-collision on every body of the registry: stand-in geometry, SRDF pairs, coal's reference."""

import numpy as np
import pytest

from nao_kin.bodies import get_body
from nao_kin.selfcollision import MARGIN_M, collision_pairs, min_distance
from nao_kin.selfcollision import reference as ref
from nao_kin.selfcollision.shapes import REST_CLEARANCE_M, srdf_path

BODIES = ("pr2", "romeo", "talos", "tiago")


@pytest.mark.parametrize("name", BODIES)
def test_kernel_is_a_lower_bound_of_coal_on_the_stand_ins(name):
    body = get_body(name)
    rng = np.random.default_rng(11)
    q = rng.uniform(body.arm_lower, body.arm_upper, (200, body.n_arm))
    qh = rng.uniform(body.head_lower, body.head_upper, (200, body.n_head))
    ours, _ = min_distance(body, q, qh, margin_m=np.inf)
    coal = ref.min_distance(body, q, qh)
    clear = coal > 0
    assert (ours[clear] <= coal[clear] + 1e-7).all()
    flag_ours, flag_coal = ours <= MARGIN_M, coal <= MARGIN_M
    assert flag_coal.any() and (~flag_coal).any()  # the sample sees both answers
    assert not (flag_coal & ~flag_ours).any()
    assert (flag_ours & ~flag_coal).mean() < 0.01


@pytest.mark.parametrize("name", BODIES)
def test_pairs_leave_out_srdf_and_rest_contacts(name):
    body = get_body(name)
    pairs = collision_pairs(body)
    srdf = srdf_path(body)
    assert (srdf is not None) == (name != "tiago")  # example-robot-data ships no TIAGo SRDF
    assert (pairs.n_srdf_disabled > 0) == (srdf is not None)
    arm = set(pairs.names[i] for i in pairs.pair_a)
    assert arm and not arm & set(pairs.names[i] for i in pairs.pair_b)
    assert not set(pairs.disabled_at_rest) & set(pairs.pairs)
    middle = np.array([0.5 * (lo + hi) for lo, hi in body.babbling_ranges_rad])
    d, _ = min_distance(body, middle, margin_m=np.inf)
    assert d > REST_CLEARANCE_M  # the babbling start is clear


def test_the_nao_needs_no_srdf_and_loses_no_pair_at_rest():
    pairs = collision_pairs(get_body("nao"))
    assert pairs.srdf_path is None and pairs.n_srdf_disabled == 0
    assert pairs.disabled_at_rest == ()
