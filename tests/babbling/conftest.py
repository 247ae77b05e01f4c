"""Shared sessions for the babbling tests (small, seeded; the bench times the big ones).

Tests import from the modules (``babbling.session``, ...) rather than the
package: an editable install made before ``babbling/__init__.py`` existed
maps ``babbling`` as a namespace package (see docs/babbling.md).
"""

import pytest

from babbling.session import babble


@pytest.fixture(scope="session")
def session10():
    """Ten minutes of the paper's random-target babbling (18,000 frames), seed 1."""
    return babble(10.0, seed=1)


@pytest.fixture(scope="session")
def uniform10():
    """Ten minutes of uniform (time-uncorrelated) postures, seed 1."""
    return babble(10.0, seed=1, strategy="uniform")
