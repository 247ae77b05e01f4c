"""PAL Robotics' TIAGo (example-robot-data): its arm, pan/tilt head and Xtion camera."""

from nao_kin.bodies.spec import AddedFrame, BodySpec

#: The ASUS Xtion PRO LIVE's published field of view (ASUS: 58 deg H, 45 deg V).
XTION_FOV_DEG = (58.0, 45.0)

TIAGO = BodySpec(
    name="tiago",
    urdf="tiago_description/robots/tiago.urdf",
    base_frame="torso_lift_link",
    arm_joints=("arm_1_joint", "arm_2_joint", "arm_3_joint", "arm_4_joint"),
    babbling_ranges_rad=((0.41, 2.61), (-0.64, 1.09), (-3.53, 1.57), (-0.39, 1.26)),
    hand_frame="hand_palm_link",
    marker=AddedFrame("hand_marker", "hand_palm_link"),
    head_joints=("head_1_joint", "head_2_joint"),
    camera="xtion_rgb_optical_frame",
    fov_deg=XTION_FOV_DEG,
    sources=(
        "Arm: arm_1..4_joint (shoulder swing about the vertical, shoulder lift, upper-arm "
        "twist, elbow); arm_5..7, the hand and torso_lift_joint held at 0 (the lift at its "
        "lowest). Hand: hand_palm_link. Marker: a frame hand_marker added there, modelled "
        "as seen from every side (no normal). Head: head_1_joint pans (about z), "
        "head_2_joint tilts. Camera: the URDF's xtion_rgb_optical_frame; intrinsics: the "
        "ASUS Xtion PRO LIVE's published 58 x 45 deg field of view at 640x480. Base: "
        "torso_lift_link. Ranges: the arm (straight out to the right at 0) swung 23-150 deg "
        "round to the front and left, the shoulder lifted -37..62 deg, the upper arm "
        "twisted over its whole range, the elbow -22..72 deg; a greedy shrink of the limits "
        "for the visibility fraction (docs/bodies.md)."
    ),
)
