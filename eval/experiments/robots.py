"""The bodies as the experiments name them: registry names checked, the IK baseline labelled.

Configurations store a body by its registry name (``robot``, default
:data:`NAO`); :func:`robot_name` and :func:`robot_names` check names against
:func:`nao_kin.bodies.available_bodies` with the package's own error, and the
experiments resolve them with :func:`nao_kin.bodies.get_body`.

Every body brings its own inverse kinematics (:meth:`nao_kin.body.Body.solve_ik`):
the Nao's is a closed form, fast enough to be called once per frame of the
pointing experiment; the URDF bodies' (:class:`nao_kin.bodies.UrdfBody`) is
numerical and solved in batches. The tables, figures and the report page
name the baseline by :func:`ik_label`; the pointing experiment's arms start
(and wait, before the first detection) at :func:`rest_posture`.
"""

from __future__ import annotations

import numpy as np

from eval.errors import EvalInputError
from eval.experiments.training import comma_list
from nao_kin.bodies import available_bodies
from nao_kin.bodies.registry import NAO
from nao_kin.body import Body

#: The baseline's name for the Nao (a closed form) and for the other bodies.
ANALYTIC_IK = "analytic IK"
NUMERICAL_IK = "numerical IK"


def robot_name(value: object, name: str = "robot") -> str:
    """``value`` if it is a registered body's name.

    Raises
    ------
    EvalInputError
        Otherwise; the message names ``name`` and lists the registered bodies.
    """
    names = available_bodies()
    if not isinstance(value, str) or value not in names:
        raise EvalInputError(f"{name}: unknown body {value!r}; choose one of {list(names)}")
    return value


def robot_names(value: object, name: str = "robots") -> tuple[str, ...]:
    """Registered body names from a comma list (``"nao,romeo"``), a sequence or one name.

    Duplicates are dropped (first occurrence kept), the order is kept.

    Raises
    ------
    EvalInputError
        On an empty list or an unknown name.
    """
    return tuple(dict.fromkeys(robot_name(v, name) for v in comma_list(value, name)))


def has_closed_form_ik(body: Body) -> bool:
    """Whether ``body``'s IK is a closed form (cheap per call): :attr:`Body.ik_closed_form`."""
    return body.ik_closed_form


def ik_label(body: Body) -> str:
    """:data:`ANALYTIC_IK` for a closed-form IK (the Nao's), :data:`NUMERICAL_IK` otherwise."""
    return ANALYTIC_IK if has_closed_form_ik(body) else NUMERICAL_IK


def rest_posture(body: Body) -> np.ndarray:
    """The arm's posture before any target, :attr:`Body.rest_posture_rad`, shape ``(n_arm,)`` rad.

    The Nao: :data:`nao_kin.ik.REST_POSTURE` (the analytic IK's default
    preferred posture); other bodies: the middle of their babbling ranges
    (the numerical IK's default start).
    """
    return body.rest_posture_rad


__all__ = ["ANALYTIC_IK", "NAO", "NUMERICAL_IK", "has_closed_form_ik", "ik_label", "rest_posture",
           "robot_name", "robot_names"]
