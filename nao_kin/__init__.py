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

from nao_kin.bodies import BodySpec, UrdfBody, available_bodies, get_body
from nao_kin.body import Body
from nao_kin.camera import PinholeCamera
from nao_kin.chain import SerialChain
from nao_kin.errors import InputError, JointLimitError, NaoKinError, URDFError, ViewerError
from nao_kin.ik import IKResult, pointing_angle_deg, reachable, solve_ik
from nao_kin.model import ARM_JOINTS, HEAD_JOINTS, NaoModel
from nao_kin.paths import default_urdf_path
from nao_kin.transforms import invert_pose, transform_points
from nao_kin.viewer import ArmViewer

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
