"""The Nao's names: its babbling and head joints, its frames, its default babbling ranges.

Read by :class:`nao_kin.model.NaoModel` (which re-exports them) and by the
Nao's analytic IK, which must not import the model.
"""

#: The four babbling joints of the paper, shoulder to elbow.
ARM_JOINTS = ("LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll")
#: The head joints, in the order of ``q_head``.
HEAD_JOINTS = ("HeadYaw", "HeadPitch")
#: Frames the model must have.
HAND_FRAME = "LHand"
MARKER_FRAME = "LMarker"
CAMERA_FRAME = "CameraBottom_optical_frame"
#: The default babbling ranges (rad), [LShoulderPitch, LShoulderRoll, LElbowYaw, LElbowRoll]:
#: the sub-ranges of the limits in which the back-of-hand marker stays visible to a
#: tracking head for about 95% of uniformly drawn postures (see docs/babbling.md).
BABBLING_RANGES_RAD = ((-0.75, 0.50), (-0.30, 0.70), (0.55, 1.30), (-1.50, -0.10))
#: Frames drawn by :meth:`NaoModel.arm_points`: shoulder, elbow, wrist, hand.
ARM_POINT_FRAMES = ("LShoulderPitch", "LElbowYaw", "LWristYaw", HAND_FRAME)


__all__ = [
    "ARM_JOINTS",
    "ARM_POINT_FRAMES",
    "BABBLING_RANGES_RAD",
    "CAMERA_FRAME",
    "HAND_FRAME",
    "HEAD_JOINTS",
    "MARKER_FRAME",
]
