<?xml version="1.0"?>
<!--
  nao-pointing: the Nao H25 V5 head, cameras and left arm.

  Written for this project from the published figures collected in
  shared/NAO_FACTS.md (Aldebaran "H25 links", "joints" and "video" pages, V4/V5).
  Units: metres, radians. Frames: torso x forward, y left, z up.

  Kinematics
    torso -> HeadYaw (z) at NeckOffsetZ 0.1265 -> HeadPitch (y), same origin
      Head -> CameraBottom_frame at (0.05071, 0, 0.01774), pitched down 0.6929 rad
           -> CameraBottom_optical_frame (z forward, x right, y down)
      Head -> CameraTop_frame at (0.05871, 0, 0.06364), pitched down 0.0209 rad
           -> CameraTop_optical_frame
    torso -> LShoulderPitch (y) at (0, ShoulderOffsetY 0.098, ShoulderOffsetZ 0.100)
          -> LShoulderRoll (z), same origin
          -> LElbowYaw (x) at (UpperArmLength 0.105, ElbowOffsetY 0.015, 0)
          -> LElbowRoll (z), same origin
          -> LWristYaw (x) at (LowerArmLength 0.05595, 0, 0)
          -> LHand, the hand point, at (HandOffsetX 0.05775, 0, -HandOffsetZ 0.01231)
          -> LMarker, the fiducial on the back of the hand: centre at
             (0.035, 0, 0.011) in the LWristYaw frame, i.e. 35 mm along the hand
             and 11 mm above the forearm axis, on top of the hand's box; the
             marker frame has the orientation of the wrist frame, so its normal
             (the side the camera must see) is the wrist's +z axis. Marker side
             30 mm.

  Geometry: primitives only (boxes, cylinders, spheres), sized like the real
  links, so that any viewer can draw the robot without mesh files. Fixed
  links (no joints of the model) add the pelvis, the thighs (standing) and the
  right arm at rest, for self-collision and occlusion (docs/bodies.md).
-->
<robot name="nao_v5_left_arm">

  <material name="torso_grey"><color rgba="0.75 0.75 0.78 1"/></material>
  <material name="head_white"><color rgba="0.92 0.92 0.92 1"/></material>
  <material name="camera_black"><color rgba="0.05 0.05 0.05 1"/></material>
  <material name="arm_orange"><color rgba="1.0 0.45 0.0 1"/></material>
  <material name="joint_grey"><color rgba="0.35 0.35 0.38 1"/></material>
  <material name="hand_white"><color rgba="0.95 0.95 0.95 1"/></material>
  <material name="marker_black"><color rgba="0.0 0.0 0.0 1"/></material>

  <!-- ================= torso ================= -->
  <link name="torso">
    <visual>
      <origin xyz="-0.005 0 0.035" rpy="0 0 0"/>
      <geometry><box size="0.085 0.150 0.170"/></geometry>
      <material name="torso_grey"/>
    </visual>
    <collision>
      <origin xyz="-0.005 0 0.035" rpy="0 0 0"/>
      <geometry><box size="0.085 0.150 0.170"/></geometry>
    </collision>
    <inertial>
      <origin xyz="-0.004 0 0.043" rpy="0 0 0"/>
      <mass value="1.05"/>
      <inertia ixx="0.0050" ixy="0" ixz="0" iyy="0.0048" iyz="0" izz="0.0016"/>
    </inertial>
  </link>

  <!-- ================= head ================= -->
  <joint name="HeadYaw" type="revolute">
    <parent link="torso"/>
    <child link="Neck"/>
    <origin xyz="0 0 0.1265" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0857" upper="2.0857" effort="1.547" velocity="8.26"/>
  </joint>
  <link name="Neck">
    <visual>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <geometry><cylinder radius="0.018" length="0.03"/></geometry>
      <material name="joint_grey"/>
    </visual>
    <inertial>
      <mass value="0.06"/>
      <inertia ixx="7.5e-6" ixy="0" ixz="0" iyy="7.6e-6" iyz="0" izz="5.5e-7"/>
    </inertial>
  </link>

  <joint name="HeadPitch" type="revolute">
    <parent link="Neck"/>
    <child link="Head"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.6720" upper="0.5149" effort="1.532" velocity="7.19"/>
  </joint>
  <link name="Head">
    <visual>
      <origin xyz="0.005 0 0.055" rpy="0 0 0"/>
      <geometry><sphere radius="0.062"/></geometry>
      <material name="head_white"/>
    </visual>
    <collision>
      <origin xyz="0.005 0 0.055" rpy="0 0 0"/>
      <geometry><sphere radius="0.062"/></geometry>
    </collision>
    <inertial>
      <origin xyz="-0.001 0 0.053" rpy="0 0 0"/>
      <mass value="0.605"/>
      <inertia ixx="0.0026" ixy="0" ixz="0" iyy="0.0025" iyz="0" izz="0.0010"/>
    </inertial>
  </link>

  <!-- bottom camera: the one that tracks the hand -->
  <joint name="CameraBottom_joint" type="fixed">
    <parent link="Head"/>
    <child link="CameraBottom_frame"/>
    <origin xyz="0.05071 0 0.01774" rpy="0 0.6929 0"/>
  </joint>
  <link name="CameraBottom_frame">
    <visual>
      <origin xyz="-0.004 0 0" rpy="0 0 0"/>
      <geometry><box size="0.012 0.022 0.018"/></geometry>
      <material name="camera_black"/>
    </visual>
  </link>
  <joint name="CameraBottom_optical_joint" type="fixed">
    <parent link="CameraBottom_frame"/>
    <child link="CameraBottom_optical_frame"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>
  <link name="CameraBottom_optical_frame"/>

  <!-- top camera -->
  <joint name="CameraTop_joint" type="fixed">
    <parent link="Head"/>
    <child link="CameraTop_frame"/>
    <origin xyz="0.05871 0 0.06364" rpy="0 0.0209 0"/>
  </joint>
  <link name="CameraTop_frame">
    <visual>
      <origin xyz="-0.004 0 0" rpy="0 0 0"/>
      <geometry><box size="0.012 0.022 0.018"/></geometry>
      <material name="camera_black"/>
    </visual>
  </link>
  <joint name="CameraTop_optical_joint" type="fixed">
    <parent link="CameraTop_frame"/>
    <child link="CameraTop_optical_frame"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>
  <link name="CameraTop_optical_frame"/>

  <!-- ================= left arm ================= -->
  <joint name="LShoulderPitch" type="revolute">
    <parent link="torso"/>
    <child link="LShoulder"/>
    <origin xyz="0 0.098 0.100" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0857" upper="2.0857" effort="1.329" velocity="8.27"/>
  </joint>
  <link name="LShoulder">
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.022" length="0.035"/></geometry>
      <material name="joint_grey"/>
    </visual>
    <inertial>
      <mass value="0.09"/>
      <inertia ixx="1.8e-5" ixy="0" ixz="0" iyy="1.4e-5" iyz="0" izz="1.8e-5"/>
    </inertial>
  </link>

  <joint name="LShoulderRoll" type="revolute">
    <parent link="LShoulder"/>
    <child link="LBicep"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.3142" upper="1.3265" effort="1.329" velocity="7.19"/>
  </joint>
  <link name="LBicep">
    <visual>
      <origin xyz="0.0525 0.0075 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.024" length="0.085"/></geometry>
      <material name="arm_orange"/>
    </visual>
    <collision>
      <origin xyz="0.0525 0.0075 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.024" length="0.085"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.024 0.009 0.003" rpy="0 0 0"/>
      <mass value="0.158"/>
      <inertia ixx="9.4e-5" ixy="0" ixz="0" iyy="3.7e-4" iyz="0" izz="3.4e-4"/>
    </inertial>
  </link>

  <joint name="LElbowYaw" type="revolute">
    <parent link="LBicep"/>
    <child link="LElbow"/>
    <origin xyz="0.105 0.015 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.0857" upper="2.0857" effort="1.547" velocity="8.27"/>
  </joint>
  <link name="LElbow">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.021"/></geometry>
      <material name="joint_grey"/>
    </visual>
    <inertial>
      <mass value="0.065"/>
      <inertia ixx="5.6e-6" ixy="0" ixz="0" iyy="7.6e-6" iyz="0" izz="7.5e-6"/>
    </inertial>
  </link>

  <joint name="LElbowRoll" type="revolute">
    <parent link="LElbow"/>
    <child link="LForeArm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5446" upper="-0.0349" effort="1.532" velocity="7.19"/>
  </joint>
  <link name="LForeArm">
    <visual>
      <origin xyz="0.028 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.021" length="0.056"/></geometry>
      <material name="arm_orange"/>
    </visual>
    <collision>
      <origin xyz="0.028 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.021" length="0.056"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.025 0.002 0" rpy="0 0 0"/>
      <mass value="0.077"/>
      <inertia ixx="2.6e-5" ixy="0" ixz="0" iyy="2.8e-5" iyz="0" izz="2.9e-5"/>
    </inertial>
  </link>

  <joint name="LWristYaw" type="revolute">
    <parent link="LForeArm"/>
    <child link="l_wrist"/>
    <origin xyz="0.05595 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.8238" upper="1.8238" effort="0.408" velocity="24.6"/>
  </joint>
  <link name="l_wrist">
    <visual>
      <origin xyz="0.035 0 -0.005" rpy="0 0 0"/>
      <geometry><box size="0.070 0.035 0.030"/></geometry>
      <material name="hand_white"/>
    </visual>
    <collision>
      <origin xyz="0.035 0 -0.005" rpy="0 0 0"/>
      <geometry><box size="0.070 0.035 0.030"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.034 0 -0.004" rpy="0 0 0"/>
      <mass value="0.185"/>
      <inertia ixx="6.0e-5" ixy="0" ixz="0" iyy="1.0e-4" iyz="0" izz="9.0e-5"/>
    </inertial>
  </link>

  <!-- the hand point: what reaching aims at -->
  <joint name="LHand_joint" type="fixed">
    <parent link="l_wrist"/>
    <child link="LHand"/>
    <origin xyz="0.05775 0 -0.01231" rpy="0 0 0"/>
  </joint>
  <link name="LHand">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.006"/></geometry>
      <material name="joint_grey"/>
    </visual>
  </link>

  <!-- the fiducial marker on the back of the hand (normal = +z of this frame) -->
  <!-- printed marker (babbling.render.marker, docs/babbling.md "Rendered observer: the
       printed marker"): ArUco DICT_4X4_50 id 0, black square 30 mm centred on this
       frame's origin, 1-cell white quiet zone around it; the printed image's x axis
       (right) along +x, its y axis (down) along -y, so seen from +z the top of the
       print is +y; corners in ArUco order (top-left, top-right, bottom-right,
       bottom-left) at (-s/2, s/2, 0), (s/2, s/2, 0), (s/2, -s/2, 0), (-s/2, -s/2, 0). -->
  <joint name="LMarker_joint" type="fixed">
    <parent link="l_wrist"/>
    <child link="LMarker"/>
    <origin xyz="0.035 0 0.011" rpy="0 0 0"/>
  </joint>
  <link name="LMarker">
    <visual>
      <origin xyz="0 0 0.001" rpy="0 0 0"/>
      <geometry><box size="0.030 0.030 0.002"/></geometry>
      <material name="marker_black"/>
    </visual>
  </link>

  <!-- ================= fixed geometry for self-collision and occlusion =================
       Fixed joints only: the model's joints (nq, nv) and every FK stay as they were.
       Sources of every figure: docs/bodies.md ("The Nao's collision geometry"). -->

  <!-- pelvis: from the torso box's bottom (z -0.050) down to the hip axes
       (HipOffsetZ 85 mm), as wide as the two thighs (2 x HipOffsetY 50 mm + 2 x 35 mm) -->
  <joint name="Pelvis_fixed" type="fixed">
    <parent link="torso"/>
    <child link="Pelvis"/>
    <origin xyz="0 0 -0.085" rpy="0 0 0"/>
  </joint>
  <link name="Pelvis">
    <visual>
      <origin xyz="-0.005 0 0.0175" rpy="0 0 0"/>
      <geometry><box size="0.080 0.170 0.035"/></geometry>
      <material name="torso_grey"/>
    </visual>
    <collision>
      <origin xyz="-0.005 0 0.0175" rpy="0 0 0"/>
      <geometry><box size="0.080 0.170 0.035"/></geometry>
    </collision>
  </link>

  <!-- thighs, legs straight (standing, all leg joints 0): from the hip (HipOffsetY 50 mm,
       HipOffsetZ 85 mm) down ThighLength 100 mm to the knee, radius 35 mm -->
  <joint name="LThigh_fixed" type="fixed">
    <parent link="torso"/>
    <child link="LThigh"/>
    <origin xyz="0 0.050 -0.085" rpy="0 0 0"/>
  </joint>
  <link name="LThigh">
    <visual>
      <origin xyz="0 0 -0.050" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.100"/></geometry>
      <material name="torso_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.050" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.100"/></geometry>
    </collision>
  </link>
  <joint name="RThigh_fixed" type="fixed">
    <parent link="torso"/>
    <child link="RThigh"/>
    <origin xyz="0 -0.050 -0.085" rpy="0 0 0"/>
  </joint>
  <link name="RThigh">
    <visual>
      <origin xyz="0 0 -0.050" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.100"/></geometry>
      <material name="torso_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.050" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.100"/></geometry>
    </collision>
  </link>

  <!-- the right arm at rest while the left arm babbles: hanging by the side,
       RShoulderPitch 1.5708 (pi/2, down), RShoulderRoll -0.10 (10 cm out at the hand),
       RElbowYaw 0, RElbowRoll 0.0349 (its straightest limit), RWristYaw 0;
       mirrored left-arm links (ShoulderOffsetY -98 mm, ElbowOffsetY -15 mm) -->
  <joint name="RShoulderPitch_rest" type="fixed">
    <parent link="torso"/>
    <child link="RShoulder_rest"/>
    <origin xyz="0 -0.098 0.100" rpy="0 1.5707963267948966 0"/>
  </joint>
  <link name="RShoulder_rest"/>
  <joint name="RShoulderRoll_rest" type="fixed">
    <parent link="RShoulder_rest"/>
    <child link="RBicep_rest"/>
    <origin xyz="0 0 0" rpy="0 0 -0.10"/>
  </joint>
  <link name="RBicep_rest">
    <visual>
      <origin xyz="0.0525 -0.0075 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.024" length="0.085"/></geometry>
      <material name="arm_orange"/>
    </visual>
    <collision>
      <origin xyz="0.0525 -0.0075 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.024" length="0.085"/></geometry>
    </collision>
  </link>
  <joint name="RElbowRoll_rest" type="fixed">
    <parent link="RBicep_rest"/>
    <child link="RForeArm_rest"/>
    <origin xyz="0.105 -0.015 0" rpy="0 0 0.0349"/>
  </joint>
  <link name="RForeArm_rest">
    <visual>
      <origin xyz="0.028 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.021" length="0.056"/></geometry>
      <material name="arm_orange"/>
    </visual>
    <collision>
      <origin xyz="0.028 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.021" length="0.056"/></geometry>
    </collision>
  </link>
  <joint name="RWristYaw_rest" type="fixed">
    <parent link="RForeArm_rest"/>
    <child link="r_wrist_rest"/>
    <origin xyz="0.05595 0 0" rpy="0 0 0"/>
  </joint>
  <link name="r_wrist_rest">
    <visual>
      <origin xyz="0.035 0 -0.005" rpy="0 0 0"/>
      <geometry><box size="0.070 0.035 0.030"/></geometry>
      <material name="hand_white"/>
    </visual>
    <collision>
      <origin xyz="0.035 0 -0.005" rpy="0 0 0"/>
      <geometry><box size="0.070 0.035 0.030"/></geometry>
    </collision>
  </link>
</robot>
