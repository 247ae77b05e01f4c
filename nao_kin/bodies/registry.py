"""The bodies by name: what every ``--robot`` flag offers."""

from __future__ import annotations

import functools

from nao_kin.bodies.pr2 import PR2
from nao_kin.bodies.romeo import ROMEO
from nao_kin.bodies.spec import BodySpec
from nao_kin.bodies.talos import TALOS
from nao_kin.bodies.tiago import TIAGO
from nao_kin.bodies.urdf_body import UrdfBody
from nao_kin.body import Body
from nao_kin.errors import InputError
from nao_kin.model import NaoModel

#: The built-in URDF bodies' specs, by name.
SPECS: dict[str, BodySpec] = {spec.name: spec for spec in (ROMEO, TALOS, TIAGO, PR2)}
#: The registry's name of the Nao (built by :meth:`NaoModel.load`).
NAO = "nao"


def available_bodies() -> tuple[str, ...]:
    """The names :func:`get_body` knows: ``("nao", "pr2", "romeo", "talos", "tiago")``."""
    return (NAO, *sorted(SPECS))


@functools.cache
def _build(name: str) -> Body:
    return NaoModel.load() if name == NAO else UrdfBody.from_spec(SPECS[name])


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
        raise InputError(f"unknown body {name!r}; choose one of {list(available_bodies())}")
    return _build(name)


__all__ = ["NAO", "SPECS", "available_bodies", "get_body"]
