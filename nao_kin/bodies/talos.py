"""PAL Robotics' Talos (example-robot-data's talos_reduced): left arm, neck and RGB-D camera."""

from nao_kin.bodies.spec import AddedFrame, BodySpec

TALOS = BodySpec(
    name="talos",
    urdf="talos_data/robots/talos_reduced.urdf",
    base_frame="torso_2_link",
    arm_joints=("arm_left_1_joint", "arm_left_2_joint", "arm_left_3_joint", "arm_left_4_joint"),
    babbling_ranges_rad=((-1.57, -0.52), (1.15, 1.87), (-0.49, 1.95), (-1.41, 0.00)),
    hand_frame="gripper_left_base_link",
    marker=AddedFrame("gripper_left_marker", "gripper_left_base_link"),
    head_joints=("head_1_joint", "head_2_joint"),
    camera="rgbd_rgb_optical_frame",
    sources=(
        "URDF: talos_reduced.urdf, example-robot-data's default Talos model. Arm: "
        "arm_left_1..4_joint (shoulder yaw about z, shoulder roll about x, upper-arm twist "
        "about z, elbow about y); wrist and gripper held at 0. Hand: gripper_left_base_link. "
        "Marker: a frame gripper_left_marker added there, modelled as seen from every side "
        "(no normal). Head: head_1_joint tilts (about y) and carries head_2_joint, which "
        "pans (about z): the URDF's order, so q_head is [tilt, pan]. Camera: the URDF's "
        "rgbd_rgb_optical_frame (already z forward, x right, y down); intrinsics: the Nao's "
        "field of view at 640x480 (the head RGB-D camera's figures not known here). Base: "
        "torso_2_link (torso_1 and torso_2 held at 0). Ranges: the arm raised 66-107 deg "
        "sideways and swung 30-90 deg forward (in front at shoulder height), the upper arm "
        "twisted -28..112 deg, the elbow bent up to 81 deg; a greedy shrink of the limits "
        "for the visibility fraction (docs/bodies.md)."
    ),
)
