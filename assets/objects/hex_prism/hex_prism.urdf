<?xml version="1.0"?>
<!-- vfgrasp hexagonal prism side 20 mm, length 60 mm, nylon (1150 kg/m^3).
     Written by assets/objects/make_objects.py (assets/objects/README.md): the inertial is
     integrated from the mesh; origin = centre of mass in the mesh frame, inertia about it. -->
<robot name="hex_prism">
  <link name="hex_prism">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.0717069034334"/>
      <inertia ixx="2.74876463161e-05" ixy="0" ixz="0" iyy="2.74876463161e-05" iyz="0" izz="1.19511505722e-05"/>
    </inertial>
    <visual>
      <geometry><mesh filename="hex_prism.ply" scale="1 1 1"/></geometry>
      <material name="hex_prism_nylon"><color rgba="0.92 0.9 0.84 1"/></material>
    </visual>
    <collision>
      <geometry><mesh filename="hex_prism.ply" scale="1 1 1"/></geometry>
    </collision>
  </link>
</robot>
