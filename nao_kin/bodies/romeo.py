"""Aldebaran's Romeo (example-robot-data): its left arm, its neck and the left head camera."""

from nao_kin.bodies.spec import OPTICAL_RPY, AddedFrame, BodySpec

ROMEO = BodySpec(
    name="romeo",
    urdf="romeo_description/urdf/romeo.urdf",
    base_frame="torso",
    arm_joints=("LShoulderPitch", "LShoulderYaw", "LElbowRoll", "LElbowYaw"),
    babbling_ranges_rad=((-1.20, 0.00), (-0.10, 1.10), (-2.09, 2.09), (-1.00, 0.00)),
    hand_frame="LHand",
    marker=AddedFrame("LMarker", "LHand"),
    head_joints=("NeckYaw", "NeckPitch"),
    camera=AddedFrame("CameraLeft_optical_frame", "CameraLeft_frame", rpy=OPTICAL_RPY),
    sources=(
        "arm: the left arm's four proximal joints, the Nao's four by role (shoulder pitch and "
        "yaw, elbow roll and yaw; LElbowYaw is the flexion); wrists and the hand joint held "
        "at 0. Hand: the URDF's LHand frame. Marker: a frame LMarker added at LHand, "
        "modelled as seen from every side (no normal): the URDF has no fiducial mount. "
        "Head: NeckYaw (pan about z) then NeckPitch (tilt about y); HeadPitch and HeadRoll "
        "held at 0. Camera: the URDF's CameraLeft_frame is x-forward, so an optical frame "
        "CameraLeft_optical_frame is added with the fixed rotation rpy (-pi/2, 0, -pi/2); "
        "intrinsics: the Nao's field of view (60.97 x 47.64 deg) at 640x480, Romeo's camera "
        "figures not being known here. Base: the torso link (TrunkYaw held at 0). Ranges: "
        "the arm from horizontal to raised 69 deg in front, swung up to 63 deg out, the "
        "upper arm twisted +-120 deg, the elbow bent up to 57 deg; a greedy shrink of the "
        "limits for the visibility fraction (docs/bodies.md)."
    ),
)
