"""The bodies by name: what every ``--robot`` flag offers.

The names are known without importing any body (``--help`` lists them at no
cost); a body's module is imported, and the body built, on the first
:func:`get_body` of its name.
"""

from __future__ import annotations

import functools
import importlib
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from nao_kin.bodies.spec import BodySpec
    from nao_kin.body import Body

#: The registry's name of the Nao (built by :meth:`NaoModel.load`).
NAO = "nao"
#: Where each built-in URDF body's :class:`~nao_kin.bodies.spec.BodySpec` is: name ->
#: ``"module:attribute"``, imported on first use.
SPEC_PLACES: dict[str, str] = {
    "romeo": "nao_kin.bodies.romeo:ROMEO",
    "talos": "nao_kin.bodies.talos:TALOS",
    "tiago": "nao_kin.bodies.tiago:TIAGO",
    "pr2": "nao_kin.bodies.pr2:PR2",
}


def available_bodies() -> tuple[str, ...]:
    """The names :func:`get_body` knows: ``("nao", "pr2", "romeo", "talos", "tiago")``."""
    return (NAO, *sorted(SPEC_PLACES))


def spec(name: str) -> BodySpec:
    """The :class:`~nao_kin.bodies.spec.BodySpec` of the built-in URDF body ``name``."""
    module, attribute = SPEC_PLACES[name].split(":")
    return getattr(importlib.import_module(module), attribute)


@functools.cache
def _build(name: str) -> Body:
    if name == NAO:
        from nao_kin.model import NaoModel

        return NaoModel.load()
    from nao_kin.bodies.urdf_body import UrdfBody

    return UrdfBody.from_spec(spec(name))


def get_body(name: str) -> Body:
    """The body registered as ``name``, built once per process (later calls share it).

    Raises
    ------
    InputError
        On an unknown name (the message lists the known ones).
    URDFError
        If its URDF is not installed or lacks what the body needs.
    """
    if not isinstance(name, str) or name not in available_bodies():
        from nao_kin.errors import InputError

        raise InputError(f"unknown body {name!r}; choose one of {list(available_bodies())}")
    return _build(name)


def __getattr__(name: str) -> object:
    """:data:`SPECS`, the built-in URDF bodies' specs by name, imported on first use."""
    if name != "SPECS":
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    global SPECS
    SPECS = {body: spec(body) for body in SPEC_PLACES}
    return SPECS


__all__ = ["NAO", "SPECS", "SPEC_PLACES", "available_bodies", "get_body", "spec"]
