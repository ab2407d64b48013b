<?xml version="1.0"?>
<!-- vfgrasp L-bracket 60 x 50 mm legs, 8 mm thick, 30 mm wide, aluminium (2700 kg/m^3).
     Written by assets/objects/make_objects.py (assets/objects/README.md): the inertial is
     integrated from the mesh; origin = centre of mass in the mesh frame, inertia about it. -->
<robot name="l_bracket">
  <link name="l_bracket">
    <inertial>
      <origin xyz="0.0192941176471 0.015 0.0142941176471" rpy="0 0 0"/>
      <mass value="0.066096"/>
      <inertia ixx="1.91711943529e-05" ixy="0" ixz="1.04061176471e-05" iyy="3.68455087059e-05" iyz="0" izz="2.75887143529e-05"/>
    </inertial>
    <visual>
      <geometry><mesh filename="l_bracket.stl" scale="0.001 0.001 0.001"/></geometry>
      <material name="l_bracket_aluminium"><color rgba="0.77 0.78 0.8 1"/></material>
    </visual>
    <collision>
      <geometry><mesh filename="l_bracket.stl" scale="0.001 0.001 0.001"/></geometry>
    </collision>
  </link>
</robot>
