<?xml version="1.0"?>
<!--
  Hand-arm of Kawamura et al. (5-DOF arm, 5-DOF thumb, two 4-DOF fingers), Table 1.
  Kinematic layout "R2" (src/model/README.md, "The hand-arm"): the reconstructed arm and finger
  joint axes, the finger bases fitted so that the Table-3 posture touches the prism at mid-length).

  Joint order (the controller's q): a1..a5, j11..j15 (thumb), j21..j24, j31..j34.
  Every link frame sits at its proximal joint with the link along +z. Links without an inertial
  are massless frames between co-located joints.
  Inertias: Table 1 lists them about the proximal joint (they are solid cylinders of radius 0.2,
  0.16 m (arm), 0.5 m (palm disc), 0.06, 0.04 m (fingers) about the joint). URDF wants them about
  the centre of mass, so the transverse entries here are I_table - m l_g^2; I_zz is unchanged.
  Collision geometry: only the fingertip spheres (r = 0.07 m); the paper's model has no other
  contact. Visual geometry: the cylinders the inertias describe.
-->
<robot name="hand_arm">
  <material name="arm_grey"><color rgba="0.55 0.57 0.60 1"/></material>
  <material name="palm_dark"><color rgba="0.30 0.32 0.36 1"/></material>
  <material name="thumb_blue"><color rgba="0.25 0.45 0.80 1"/></material>
  <material name="finger2_green"><color rgba="0.25 0.65 0.35 1"/></material>
  <material name="finger3_red"><color rgba="0.80 0.30 0.25 1"/></material>
  <material name="tip_rubber"><color rgba="0.92 0.88 0.80 1"/></material>

  <link name="base_link"/>

  <!-- Arm: a1 yaw about -z, a2 shoulder pitch (x), a3 elbow pitch (x), a4 wrist pitch (x),
       a5 wrist roll (z). -->
  <joint name="a1" type="continuous">
    <parent link="base_link"/><child link="arm_yaw"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 -1"/>
  </joint>
  <link name="arm_yaw"/>
  <joint name="a2" type="continuous">
    <parent link="arm_yaw"/><child link="arm_link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
  </joint>
  <link name="arm_link1">
    <inertial>
      <origin xyz="0 0 0.65" rpy="0 0 0"/><mass value="1.3"/>
      <inertia ixx="0.19605" ixy="0" ixz="0" iyy="0.19605" iyz="0" izz="0.026"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.65" rpy="0 0 0"/>
      <geometry><cylinder radius="0.2" length="1.3"/></geometry><material name="arm_grey"/>
    </visual>
  </link>
  <joint name="a3" type="continuous">
    <parent link="arm_link1"/><child link="arm_link2"/>
    <origin xyz="0 0 1.3" rpy="0 0 0"/><axis xyz="1 0 0"/>
  </joint>
  <link name="arm_link2">
    <inertial>
      <origin xyz="0 0 0.5" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="0.0897" ixy="0" ixz="0" iyy="0.0897" iyz="0" izz="0.0128"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.5" rpy="0 0 0"/>
      <geometry><cylinder radius="0.16" length="1.0"/></geometry><material name="arm_grey"/>
    </visual>
  </link>
  <joint name="a4" type="continuous">
    <parent link="arm_link2"/><child link="wrist"/>
    <origin xyz="0 0 1.0" rpy="0 0 0"/><axis xyz="1 0 0"/>
  </joint>
  <link name="wrist"/>
  <joint name="a5" type="continuous">
    <parent link="wrist"/><child link="palm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
  </joint>
  <link name="palm">
    <inertial>
      <origin xyz="0 0 0.0875" rpy="0 0 0"/><mass value="0.4"/>
      <inertia ixx="0.0260375" ixy="0" ixz="0" iyy="0.0260375" iyz="0" izz="0.05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0875" rpy="0 0 0"/>
      <geometry><cylinder radius="0.5" length="0.175"/></geometry><material name="palm_dark"/>
    </visual>
  </link>

  <!-- Thumb (finger 1): j11 twist (z), j12 abduction (y), j13..j15 flexion about -x.
       Base in the palm frame (origin at the palm's distal face): (0.4629, -0.2622, -0.1644). -->
  <joint name="j11" type="continuous">
    <parent link="palm"/><child link="thumb_twist"/>
    <origin xyz="0.4629 -0.2622 0.0106" rpy="0 0 0"/><axis xyz="0 0 1"/>
  </joint>
  <link name="thumb_twist"/>
  <joint name="j12" type="continuous">
    <parent link="thumb_twist"/><child link="thumb_abduct"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
  </joint>
  <link name="thumb_abduct"/>
  <joint name="j13" type="continuous">
    <parent link="thumb_abduct"/><child link="thumb_link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="-1 0 0"/>
  </joint>
  <link name="thumb_link1">
    <inertial>
      <origin xyz="0 0 0.15" rpy="0 0 0"/><mass value="0.25"/>
      <inertia ixx="2.1e-3" ixy="0" ixz="0" iyy="2.1e-3" iyz="0" izz="0.45e-3"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.3"/></geometry><material name="thumb_blue"/>
    </visual>
  </link>
  <joint name="j14" type="continuous">
    <parent link="thumb_link1"/><child link="thumb_link2"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/><axis xyz="-1 0 0"/>
  </joint>
  <link name="thumb_link2">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/><mass value="0.15"/>
      <inertia ixx="0.56e-3" ixy="0" ixz="0" iyy="0.56e-3" iyz="0" izz="0.12e-3"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.2"/></geometry><material name="thumb_blue"/>
    </visual>
  </link>
  <joint name="j15" type="continuous">
    <parent link="thumb_link2"/><child link="thumb_link3"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/><axis xyz="-1 0 0"/>
  </joint>
  <link name="thumb_link3">
    <inertial>
      <origin xyz="0 0 0.07" rpy="0 0 0"/><mass value="0.1"/>
      <inertia ixx="0.048e-3" ixy="0" ixz="0" iyy="0.048e-3" iyz="0" izz="0.031e-3"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.07" rpy="0 0 0"/>
      <geometry><cylinder radius="0.025" length="0.14"/></geometry><material name="thumb_blue"/>
    </visual>
  </link>
  <joint name="thumb_tip_joint" type="fixed">
    <parent link="thumb_link3"/><child link="thumb_tip"/>
    <origin xyz="0 0 0.14" rpy="0 0 0"/>
  </joint>
  <link name="thumb_tip">
    <visual><geometry><sphere radius="0.07"/></geometry><material name="tip_rubber"/></visual>
    <collision><geometry><sphere radius="0.07"/></geometry></collision>
  </link>

  <!-- Finger 2: j21 twist (z), j22..j24 flexion about +x. Base (0.4600, 0.0409, -0.2082). -->
  <joint name="j21" type="continuous">
    <parent link="palm"/><child link="finger2_twist"/>
    <origin xyz="0.4600 0.0409 -0.0332" rpy="0 0 0"/><axis xyz="0 0 1"/>
  </joint>
  <link name="finger2_twist"/>
  <joint name="j22" type="continuous">
    <parent link="finger2_twist"/><child link="finger2_link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
  </joint>
  <link name="finger2_link1">
    <inertial>
      <origin xyz="0 0 0.15" rpy="0 0 0"/><mass value="0.25"/>
      <inertia ixx="2.1e-3" ixy="0" ixz="0" iyy="2.1e-3" iyz="0" izz="0.45e-3"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.3"/></geometry><material name="finger2_green"/>
    </visual>
  </link>
  <joint name="j23" type="continuous">
    <parent link="finger2_link1"/><child link="finger2_link2"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/><axis xyz="1 0 0"/>
  </joint>
  <link name="finger2_link2">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/><mass value="0.15"/>
      <inertia ixx="0.56e-3" ixy="0" ixz="0" iyy="0.56e-3" iyz="0" izz="0.12e-3"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.2"/></geometry><material name="finger2_green"/>
    </visual>
  </link>
  <joint name="j24" type="continuous">
    <parent link="finger2_link2"/><child link="finger2_link3"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/><axis xyz="1 0 0"/>
  </joint>
  <link name="finger2_link3">
    <inertial>
      <origin xyz="0 0 0.07" rpy="0 0 0"/><mass value="0.1"/>
      <inertia ixx="0.048e-3" ixy="0" ixz="0" iyy="0.048e-3" iyz="0" izz="0.031e-3"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.07" rpy="0 0 0"/>
      <geometry><cylinder radius="0.025" length="0.14"/></geometry><material name="finger2_green"/>
    </visual>
  </link>
  <joint name="finger2_tip_joint" type="fixed">
    <parent link="finger2_link3"/><child link="finger2_tip"/>
    <origin xyz="0 0 0.14" rpy="0 0 0"/>
  </joint>
  <link name="finger2_tip">
    <visual><geometry><sphere radius="0.07"/></geometry><material name="tip_rubber"/></visual>
    <collision><geometry><sphere radius="0.07"/></geometry></collision>
  </link>

  <!-- Finger 3: as finger 2. Base (0.4262, -0.0683, -0.2268). -->
  <joint name="j31" type="continuous">
    <parent link="palm"/><child link="finger3_twist"/>
    <origin xyz="0.4262 -0.0683 -0.0518" rpy="0 0 0"/><axis xyz="0 0 1"/>
  </joint>
  <link name="finger3_twist"/>
  <joint name="j32" type="continuous">
    <parent link="finger3_twist"/><child link="finger3_link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
  </joint>
  <link name="finger3_link1">
    <inertial>
      <origin xyz="0 0 0.15" rpy="0 0 0"/><mass value="0.25"/>
      <inertia ixx="2.1e-3" ixy="0" ixz="0" iyy="2.1e-3" iyz="0" izz="0.45e-3"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.15" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.3"/></geometry><material name="finger3_red"/>
    </visual>
  </link>
  <joint name="j33" type="continuous">
    <parent link="finger3_link1"/><child link="finger3_link2"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/><axis xyz="1 0 0"/>
  </joint>
  <link name="finger3_link2">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/><mass value="0.15"/>
      <inertia ixx="0.56e-3" ixy="0" ixz="0" iyy="0.56e-3" iyz="0" izz="0.12e-3"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.2"/></geometry><material name="finger3_red"/>
    </visual>
  </link>
  <joint name="j34" type="continuous">
    <parent link="finger3_link2"/><child link="finger3_link3"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/><axis xyz="1 0 0"/>
  </joint>
  <link name="finger3_link3">
    <inertial>
      <origin xyz="0 0 0.07" rpy="0 0 0"/><mass value="0.1"/>
      <inertia ixx="0.048e-3" ixy="0" ixz="0" iyy="0.048e-3" iyz="0" izz="0.031e-3"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.07" rpy="0 0 0"/>
      <geometry><cylinder radius="0.025" length="0.14"/></geometry><material name="finger3_red"/>
    </visual>
  </link>
  <joint name="finger3_tip_joint" type="fixed">
    <parent link="finger3_link3"/><child link="finger3_tip"/>
    <origin xyz="0 0 0.14" rpy="0 0 0"/>
  </joint>
  <link name="finger3_tip">
    <visual><geometry><sphere radius="0.07"/></geometry><material name="tip_rubber"/></visual>
    <collision><geometry><sphere radius="0.07"/></geometry></collision>
  </link>
</robot>
