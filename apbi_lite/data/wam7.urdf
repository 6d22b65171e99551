<?xml version="1.0"?>
<!--
  Barrett WAM (7 DOF) with a simplified BarrettHand BH8 holding a glass, for apbi-lite.

  Kinematics: Barrett's published standard-DH table (WAM User Manual D1001, Table 5;
  libbarrett config/wam7w.conf), written as an equivalent URDF chain in which every
  joint turns about its child link's z axis and the URDF angle equals the DH theta
  (the chain layout of jhu-lcsr/barrett_model). Frame "wam_shoulder" is DH frame 0
  (0.346 m above the base plate), frame "wam_flange" is DH frame 7.
  Joint limits: the manual's mechanical stops (Table 6).

  Geometry: primitive shapes only (boxes, cylinders, spheres), sized after the real
  arm; links may carry several <visual> elements, and apbi_lite.robot draws all of
  them from this file. The hand is mounted on the flange turned pi about z; its palm
  surface is 0.08 m and its grasp point 0.12 m out along the flange z. The two spread
  fingers sit at +-0.025 m along the glass axis, finger 3 opposite them; the spread
  stays at 0 (the cylindrical grasp), so it is a fixed joint here. The proximal and
  distal finger joints turn about the glass axis, positive closing.

  Collision: every <visual> has a <collision> twin 3 mm larger all round (boxes 6 mm
  longer per side, cylinders and spheres 3 mm more radius, cylinders 6 mm longer), and
  the grasped glass (r 0.04 m, 0.2 m tall) is a cylinder 2 mm larger; apbi_lite.robot.collision
  checks them with FCL.

  Frame "glass" is the grasped glass: origin on the glass axis at mid-height (the grasp
  point), z along the glass axis (up when the glass stands), x pointing back to the
  wrist (-flange z).
-->
<robot name="wam7_bhand">
  <material name="base_grey"><color rgba="0.35 0.36 0.38 1"/></material>
  <material name="arm_white"><color rgba="0.88 0.88 0.86 1"/></material>
  <material name="joint_dark"><color rgba="0.18 0.19 0.21 1"/></material>
  <material name="hand_grey"><color rgba="0.55 0.56 0.60 1"/></material>
  <material name="finger_dark"><color rgba="0.25 0.25 0.28 1"/></material>

  <link name="wam_base">
    <visual>
      <origin xyz="0 0 0.02"/>
      <geometry><box size="0.30 0.30 0.04"/></geometry>
      <material name="base_grey"/>
    </visual>
 <collision>
   <origin xyz="0 0 0.02"/>
   <geometry><box size="0.306 0.306 0.046"/></geometry>
 </collision>
    <visual>
      <origin xyz="0 0 0.15"/>
      <geometry><cylinder radius="0.11" length="0.22"/></geometry>
      <material name="base_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.15"/>
      <geometry><cylinder radius="0.113" length="0.226"/></geometry>
    </collision>
  </link>

  <!-- DH frame 0: the intersection of joints 1 and 2 -->
  <link name="wam_shoulder"/>
  <joint name="wam_shoulder_mount" type="fixed">
    <parent link="wam_base"/>
    <child link="wam_shoulder"/>
    <origin xyz="0 0 0.346" rpy="0 0 0"/>
  </joint>

  <link name="wam_link1">
    <visual>
      <origin xyz="0 0 -0.04"/>
      <geometry><cylinder radius="0.10" length="0.10"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.04"/>
      <geometry><cylinder radius="0.103" length="0.106"/></geometry>
    </collision>
  </link>
  <joint name="wam_j1" type="revolute">
    <parent link="wam_shoulder"/>
    <child link="wam_link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" effort="60" velocity="2.0"/>
  </joint>

  <link name="wam_link2">
    <visual>
      <geometry><cylinder radius="0.085" length="0.20"/></geometry>
      <material name="arm_white"/>
    </visual>
    <collision>
      <geometry><cylinder radius="0.088" length="0.206"/></geometry>
    </collision>
  </link>
  <joint name="wam_j2" type="revolute">
    <parent link="wam_link1"/>
    <child link="wam_link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0" upper="2.0" effort="60" velocity="2.0"/>
  </joint>

  <!-- upper arm: 0.55 m along the joint-3 axis to the elbow -->
  <link name="wam_link3">
    <visual>
      <origin xyz="0 0 0.26"/>
      <geometry><cylinder radius="0.055" length="0.42"/></geometry>
      <material name="arm_white"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.26"/>
      <geometry><cylinder radius="0.058" length="0.426"/></geometry>
    </collision>
  </link>
  <joint name="wam_j3" type="revolute">
    <parent link="wam_link2"/>
    <child link="wam_link3"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="45" velocity="2.0"/>
  </joint>

  <!-- elbow; the forearm runs 0.3 m along -y of this frame, 0.045 m back in x -->
  <link name="wam_link4">
    <visual>
      <geometry><cylinder radius="0.06" length="0.13"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <collision>
      <geometry><cylinder radius="0.063" length="0.136"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.045 -0.15 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.045" length="0.24"/></geometry>
      <material name="arm_white"/>
    </visual>
    <collision>
      <origin xyz="-0.045 -0.15 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.048" length="0.246"/></geometry>
    </collision>
  </link>
  <joint name="wam_j4" type="revolute">
    <parent link="wam_link3"/>
    <child link="wam_link4"/>
    <origin xyz="0.045 0 0.55" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.9" upper="3.1" effort="30" velocity="2.0"/>
  </joint>

  <!-- wrist: joints 5, 6 and 7 meet at the wrist centre -->
  <link name="wam_link5">
    <visual>
      <geometry><sphere radius="0.05"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <collision>
      <geometry><sphere radius="0.053"/></geometry>
    </collision>
  </link>
  <joint name="wam_j5" type="revolute">
    <parent link="wam_link4"/>
    <child link="wam_link5"/>
    <origin xyz="-0.045 -0.3 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.76" upper="1.24" effort="10" velocity="2.0"/>
  </joint>

  <link name="wam_link6">
    <visual>
      <geometry><cylinder radius="0.035" length="0.11"/></geometry>
      <material name="arm_white"/>
    </visual>
    <collision>
      <geometry><cylinder radius="0.038" length="0.116"/></geometry>
    </collision>
  </link>
  <joint name="wam_j6" type="revolute">
    <parent link="wam_link5"/>
    <child link="wam_link6"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.6" upper="1.6" effort="10" velocity="2.0"/>
  </joint>

  <link name="wam_link7">
    <visual>
      <origin xyz="0 0 0.035"/>
      <geometry><cylinder radius="0.045" length="0.05"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.035"/>
      <geometry><cylinder radius="0.048" length="0.056"/></geometry>
    </collision>
  </link>
  <joint name="wam_j7" type="revolute">
    <parent link="wam_link6"/>
    <child link="wam_link7"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="3.0" effort="5" velocity="2.0"/>
  </joint>

  <!-- DH frame 7: the tool flange, d7 = 0.06 m past the wrist centre -->
  <link name="wam_flange"/>
  <joint name="wam_flange_mount" type="fixed">
    <parent link="wam_link7"/>
    <child link="wam_flange"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>
  </joint>

  <!-- simplified BarrettHand BH8: wrist cylinder, palm, three two-link fingers -->
  <link name="bhand_palm">
    <visual>
      <origin xyz="0 0 0.034"/>
      <geometry><cylinder radius="0.045" length="0.068"/></geometry>
      <material name="hand_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.034"/>
      <geometry><cylinder radius="0.048" length="0.074"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0.074"/>
      <geometry><box size="0.076 0.12 0.012"/></geometry>
      <material name="hand_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.074"/>
      <geometry><box size="0.082 0.126 0.018"/></geometry>
    </collision>
  </link>
  <joint name="bhand_mount" type="fixed">
    <parent link="wam_flange"/>
    <child link="bhand_palm"/>
    <origin xyz="0 0 0" rpy="0 0 3.141592653589793"/>
  </joint>

  <link name="bhand_finger1_proximal">
    <visual>
      <origin xyz="0 0 0.035"/>
      <geometry><box size="0.02 0.015 0.07"/></geometry>
      <material name="finger_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.035"/>
      <geometry><box size="0.026 0.021 0.076"/></geometry>
    </collision>
  </link>
  <joint name="bhand_finger1_j2" type="revolute">
    <parent link="bhand_palm"/>
    <child link="bhand_finger1_proximal"/>
    <origin xyz="0.025 0.065 0.08" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="2.4435" effort="1" velocity="1.0"/>
  </joint>
  <link name="bhand_finger1_distal">
    <visual>
      <origin xyz="0 0 0.025"/>
      <geometry><box size="0.018 0.013 0.05"/></geometry>
      <material name="finger_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.025"/>
      <geometry><box size="0.024 0.019 0.056"/></geometry>
    </collision>
  </link>
  <joint name="bhand_finger1_j3" type="revolute">
    <parent link="bhand_finger1_proximal"/>
    <child link="bhand_finger1_distal"/>
    <origin xyz="0 0 0.07" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.8378" effort="1" velocity="1.0"/>
  </joint>

  <link name="bhand_finger2_proximal">
    <visual>
      <origin xyz="0 0 0.035"/>
      <geometry><box size="0.02 0.015 0.07"/></geometry>
      <material name="finger_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.035"/>
      <geometry><box size="0.026 0.021 0.076"/></geometry>
    </collision>
  </link>
  <joint name="bhand_finger2_j2" type="revolute">
    <parent link="bhand_palm"/>
    <child link="bhand_finger2_proximal"/>
    <origin xyz="-0.025 0.065 0.08" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="2.4435" effort="1" velocity="1.0"/>
  </joint>
  <link name="bhand_finger2_distal">
    <visual>
      <origin xyz="0 0 0.025"/>
      <geometry><box size="0.018 0.013 0.05"/></geometry>
      <material name="finger_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.025"/>
      <geometry><box size="0.024 0.019 0.056"/></geometry>
    </collision>
  </link>
  <joint name="bhand_finger2_j3" type="revolute">
    <parent link="bhand_finger2_proximal"/>
    <child link="bhand_finger2_distal"/>
    <origin xyz="0 0 0.07" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.8378" effort="1" velocity="1.0"/>
  </joint>

  <!-- finger 3 faces the other two: its knuckle frame is turned pi about the palm z -->
  <link name="bhand_finger3_proximal">
    <visual>
      <origin xyz="0 0 0.035"/>
      <geometry><box size="0.02 0.015 0.07"/></geometry>
      <material name="finger_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.035"/>
      <geometry><box size="0.026 0.021 0.076"/></geometry>
    </collision>
  </link>
  <joint name="bhand_finger3_j2" type="revolute">
    <parent link="bhand_palm"/>
    <child link="bhand_finger3_proximal"/>
    <origin xyz="0 -0.065 0.08" rpy="0 0 3.141592653589793"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="2.4435" effort="1" velocity="1.0"/>
  </joint>
  <link name="bhand_finger3_distal">
    <visual>
      <origin xyz="0 0 0.025"/>
      <geometry><box size="0.018 0.013 0.05"/></geometry>
      <material name="finger_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.025"/>
      <geometry><box size="0.024 0.019 0.056"/></geometry>
    </collision>
  </link>
  <joint name="bhand_finger3_j3" type="revolute">
    <parent link="bhand_finger3_proximal"/>
    <child link="bhand_finger3_distal"/>
    <origin xyz="0 0 0.07" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.8378" effort="1" velocity="1.0"/>
  </joint>

  <!-- the grasped glass: on the flange z at the grasp point, its axis along -flange x, so that the
       single finger (3) lies on the lip side and the two spread fingers on the far side -->
  <link name="glass">
    <collision>
      <geometry><cylinder radius="0.042" length="0.204"/></geometry>
    </collision>
  </link>
  <joint name="glass_grasp" type="fixed">
    <parent link="wam_flange"/>
    <child link="glass"/>
    <origin xyz="0 0 0.12" rpy="3.141592653589793 1.5707963267948966 0"/>
  </joint>
</robot>
