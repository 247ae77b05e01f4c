"""The bodies: robots with an arm and a head camera on Pinocchio, and their kinematics.

- :class:`Body` (:mod:`nao_kin.body`): what babbling, training, evaluation and
  viewing need of a robot; :class:`NaoModel` (the Nao V5, closed-form gaze and
  IK) and :class:`UrdfBody` (any URDF from a :class:`BodySpec`, numerical gaze
  and IK) are bodies; :func:`get_body` / :func:`available_bodies`
  (:mod:`nao_kin.bodies`) give them by name.
- batched forward kinematics (:class:`SerialChain`), the pinhole camera
  (:class:`PinholeCamera`), head gaze (:mod:`nao_kin.gaze`), inverse
  kinematics and pointing (:mod:`nao_kin.ik`: :func:`solve_ik`,
  :func:`reachable`, :func:`pointing_angle_deg`), the meshcat viewer (meshcat
  imported only when a viewer is made).

Everything is in the body's base frame, the torso (x forward, y left, z up), SI units.
"""

from nao_kin import _lazy

__getattr__, __dir__ = _lazy.exports(__name__, {
    "nao_kin.bodies": ("BodySpec", "UrdfBody", "available_bodies", "get_body"),
    "nao_kin.body": ("Body",),
    "nao_kin.camera": ("PinholeCamera",),
    "nao_kin.chain": ("SerialChain",),
    "nao_kin.errors": ("InputError", "JointLimitError", "NaoKinError", "URDFError", "ViewerError"),
    "nao_kin.ik": ("IKResult", "pointing_angle_deg", "reachable", "solve_ik"),
    "nao_kin.model": ("ARM_JOINTS", "HEAD_JOINTS", "NaoModel"),
    "nao_kin.paths": ("default_urdf_path",),
    "nao_kin.transforms": ("invert_pose", "transform_points"),
    "nao_kin.viewer": ("ArmViewer",),
})

__all__ = [
    "ARM_JOINTS",
    "ArmViewer",
    "Body",
    "BodySpec",
    "HEAD_JOINTS",
    "IKResult",
    "InputError",
    "JointLimitError",
    "NaoKinError",
    "NaoModel",
    "PinholeCamera",
    "SerialChain",
    "URDFError",
    "UrdfBody",
    "ViewerError",
    "available_bodies",
    "default_urdf_path",
    "get_body",
    "invert_pose",
    "pointing_angle_deg",
    "reachable",
    "solve_ik",
    "transform_points",
]
