"""The body: the Nao V5 head, bottom camera and left arm on Pinocchio.

Batched forward kinematics, the pinhole camera, head gaze, the meshcat viewer
(meshcat imported only when a viewer is made); everything in the
torso frame (x forward, y left, z up), SI units.
"""

from nao_kin.bodies import UrdfBody, available_bodies, get_body
from nao_kin.body import Body
from nao_kin.camera import PinholeCamera
from nao_kin.chain import SerialChain
from nao_kin.errors import InputError, JointLimitError, NaoKinError, URDFError, ViewerError
from nao_kin.ik import IKResult, solve_ik
from nao_kin.model import ARM_JOINTS, HEAD_JOINTS, NaoModel
from nao_kin.paths import default_urdf_path
from nao_kin.pointing import pointing_angle_deg
from nao_kin.transforms import invert_pose, transform_points
from nao_kin.viewer import ArmViewer

__all__ = [
    "ARM_JOINTS",
    "ArmViewer",
    "Body",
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
    "solve_ik",
    "transform_points",
]
