"""The bodies: the Nao and the humanoids of example-robot-data, by name.

- :func:`get_body` / :func:`available_bodies`: the registry (``"nao"``,
  ``"pr2"``, ``"romeo"``, ``"talos"``, ``"tiago"``), one module per robot
  holding its :class:`BodySpec` and where each choice came from;
- :class:`UrdfBody`: a :class:`~nao_kin.body.Body` built from any URDF and
  a spec, with the numerical gaze and IK;
- :func:`visibility_fraction`: the measure behind each body's babbling ranges.
"""

from nao_kin import _lazy

__getattr__, __dir__ = _lazy.exports(__name__, {
    "nao_kin.bodies.registry": ("available_bodies", "get_body"),
    "nao_kin.bodies.resources": ("example_robot_data_path",),
    "nao_kin.bodies.spec": ("AddedFrame", "BodySpec"),
    "nao_kin.bodies.urdf_body": ("UrdfBody",),
    "nao_kin.bodies.visibility": ("visibility_fraction",),
})

__all__ = [
    "AddedFrame",
    "BodySpec",
    "UrdfBody",
    "available_bodies",
    "example_robot_data_path",
    "get_body",
    "visibility_fraction",
]
