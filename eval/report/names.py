"""How the report pages name a body, and what they say of the paper's figures for it.

The pages take the body's registry name (``"nao"``, ``"romeo"``, ...) from
the results they render. The paper's robot was a Nao, so its figures are
compared only with the Nao's results; for any other body the pages say so
(:func:`no_paper_figures`).
"""

from __future__ import annotations

from nao_kin.bodies.registry import NAO as PAPER_ROBOT


def body_title(name: str) -> str:
    """``"the Nao"`` for the paper's robot, else the registry name (``"romeo"``)."""
    return "the Nao" if name == PAPER_ROBOT else name


def possessive(name: str) -> str:
    """``"the Nao's"``, ``"romeo's"``."""
    return f"{body_title(name)}'s"


def is_paper_robot(name: str) -> bool:
    """Whether the paper's figures apply to results of body ``name``."""
    return name == PAPER_ROBOT


def no_paper_figures(name: str) -> str:
    """The sentence a page writes in place of the paper's figures for another body."""
    return f"the paper's robot was a Nao; no paper figures for {name}"


__all__ = ["PAPER_ROBOT", "body_title", "is_paper_robot", "no_paper_figures", "possessive"]
