<?xml version="1.0"?>
<!-- The grasped object: triangular prism of Kawamura et al., Table 1.
     Mass and principal inertia as printed (body frame of prism.obj: y = prism axis). -->
<robot name="prism">
  <link name="prism">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.037"/>
      <inertia ixx="1.273e-3" ixy="0" ixz="0" iyy="0.193e-3" iyz="0" izz="1.148e-3"/>
    </inertial>
    <visual>
      <geometry><mesh filename="prism.obj"/></geometry>
      <material name="prism_wood"><color rgba="0.85 0.72 0.52 1"/></material>
    </visual>
    <collision>
      <geometry><mesh filename="prism.obj"/></geometry>
    </collision>
  </link>
</robot>
