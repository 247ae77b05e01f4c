"""The person's object moves around the shoulder of the body it is shown to."""

import numpy as np
import pytest

from babbling.errors import ConfigError
from babbling.person import PersonConfig, person_trajectory
from nao_kin.bodies import get_body


def test_the_object_moves_around_the_body_s_shoulder(nao):
    romeo = get_body("romeo")
    cfg = PersonConfig(n_frames=600)
    at_nao = person_trajectory(cfg, 3, body=nao)
    at_romeo = person_trajectory(cfg, 3, body=romeo)
    assert np.array_equal(person_trajectory(cfg, 3).p_torso_m, at_nao.p_torso_m)  # None: Nao
    # the same draws about another shoulder: the path moves with it
    np.testing.assert_allclose(at_romeo.p_torso_m - romeo.shoulder_position,
                               at_nao.p_torso_m - nao.shoulder_position, atol=1e-12)
    np.testing.assert_allclose(at_romeo.speed_m_s, at_nao.speed_m_s, atol=1e-12)
    r = np.linalg.norm(at_romeo.p_torso_m - romeo.shoulder_position, axis=1)
    assert r.max() <= cfg.radius_m[1] + 1e-9


def test_person_config_checks_its_ranges():
    with pytest.raises(ConfigError, match="radius_m is empty"):
        PersonConfig(radius_m=(0.4, 0.1))
    with pytest.raises(ConfigError, match="azimuth_deg"):
        PersonConfig(azimuth_deg=(-200.0, 0.0))
