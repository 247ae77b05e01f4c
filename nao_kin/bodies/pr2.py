"""Willow Garage's PR2 (example-robot-data): its left arm, pan/tilt head and wide stereo camera."""

from nao_kin.bodies.spec import BodySpec

PR2 = BodySpec(
    name="pr2",
    urdf="pr2_description/urdf/pr2.urdf",
    base_frame="torso_lift_link",
    arm_joints=("l_shoulder_pan_joint", "l_shoulder_lift_joint", "l_upper_arm_roll_joint",
                "l_elbow_flex_joint"),
    babbling_ranges_rad=((-0.71, 2.28), (-0.52, 1.20), (-0.80, 3.90), (-2.32, 0.00)),
    hand_frame="l_gripper_tool_frame",
    marker="l_gripper_led_frame",
    head_joints=("head_pan_joint", "head_tilt_joint"),
    camera="wide_stereo_optical_frame",
    sources=(
        "Arm: l_shoulder_pan, l_shoulder_lift, l_upper_arm_roll, l_elbow_flex; the forearm "
        "and wrist rolls, the wrist flex, the gripper and torso_lift_joint held at 0 (the "
        "lift at its lowest). Hand: l_gripper_tool_frame, between the fingertips. Marker: "
        "the URDF's l_gripper_led_frame, the LED on top of the gripper (used by the PR2's "
        "camera calibration), modelled as seen from every side (no normal). Head: "
        "head_pan_joint then head_tilt_joint. Camera: the URDF's wide_stereo_optical_frame "
        "(the left camera of the wide stereo pair); intrinsics: the Nao's field of view at "
        "640x480 (the wide stereo's published figures not confirmed here). Base: "
        "torso_lift_link. Ranges: the limits, the shoulder lift capped at 69 deg down; a "
        "greedy shrink of the limits for the visibility fraction (docs/bodies.md)."
    ),
)
