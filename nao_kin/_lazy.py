"""Lazy package exports (PEP 562): a public name is imported from its module on first use.

A package's ``__init__`` lists its exports as ``{module: names}`` and hands
the two hooks :func:`exports` returns to Python as its ``__getattr__`` and
``__dir__``; ``from package import Name``, ``package.Name`` and ``dir(package)``
work as with eager imports, and importing the package itself imports none of
its modules (the command line's ``--help`` stays free of numpy, numba and
Pinocchio). Used by ``nao_kin``, ``babbling`` and ``eval``; ``som``, which
imports none of them, has its own :mod:`som._lazy`.
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Callable, Mapping, Sequence


def exports(package: str, where: Mapping[str, Sequence[str]]
            ) -> tuple[Callable[[str], object], Callable[[], list[str]]]:
    """The ``__getattr__`` and ``__dir__`` of ``package`` exporting ``where``'s names.

    Parameters
    ----------
    package : str
        The package's ``__name__``.
    where : mapping
        Module (absolute name) -> the public names it defines.

    Returns
    -------
    tuple of callable
        ``__getattr__(name)`` imports ``name``'s module, caches the object in
        the package and returns it (an unknown name raises ``AttributeError``);
        ``__dir__()`` lists the package's globals and every export.
    """
    module_of = {name: module for module, names in where.items() for name in names}

    def __getattr__(name: str) -> object:
        if name not in module_of:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(module_of[name]), name)
        setattr(sys.modules[package], name, value)
        return value

    def __dir__() -> list[str]:
        return sorted({*vars(sys.modules[package]), *module_of})

    return __getattr__, __dir__


__all__ = ["exports"]
