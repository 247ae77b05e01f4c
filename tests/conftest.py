"""Shared fixtures: one loaded Nao model per test session."""

import pytest

from nao_kin import NaoModel


@pytest.fixture(scope="session")
def nao() -> NaoModel:
    return NaoModel.load()
