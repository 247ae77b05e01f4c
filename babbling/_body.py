"""Which body a babbling call is about: the one given, or the Nao when none is.

The public entry points (:func:`babbling.babble`, :class:`babbling.Observer`,
:func:`babbling.person.person_trajectory`) take ``body=None`` to mean the
Nao; :func:`resolve` turns that into the body, once, at the boundary, and
everything inside takes the body as an argument. ``model=`` is the old
spelling of ``body=``, accepted for one release with a ``DeprecationWarning``.
"""

from __future__ import annotations

import functools
import warnings

from babbling.errors import ConfigError
from nao_kin.body import Body


@functools.lru_cache(maxsize=1)
def _nao() -> Body:
    """The registry's Nao (built once per process)."""
    from nao_kin.bodies import get_body

    return get_body("nao")


def resolve(body: object = None, model: object = None, *, stacklevel: int = 3) -> Body:
    """The body to use: ``body``, the deprecated ``model``, or the Nao when both are None.

    Raises
    ------
    ConfigError
        If both are given, or the value is not a :class:`nao_kin.body.Body`.
    """
    if model is not None:
        warnings.warn("model= is deprecated and will be removed in the next release; "
                      "pass body= (a nao_kin Body)", DeprecationWarning, stacklevel=stacklevel)
        if body is not None:
            raise ConfigError("pass body= only (model= is its deprecated spelling)")
        body = model
    if body is None:
        return _nao()
    if not isinstance(body, Body):
        raise ConfigError(
            f"body must be a nao_kin Body (e.g. nao_kin.NaoModel.load()), got "
            f"{type(body).__name__}; pass a configuration as config="
        )
    return body
