<?xml version="1.0"?>
<!-- vfgrasp box 60 x 40 x 30 mm, wood (700 kg/m^3), checker texture.
     Written by assets/objects/make_objects.py (assets/objects/README.md): the inertial is
     integrated from the mesh; origin = centre of mass in the mesh frame, inertia about it. -->
<robot name="box">
  <link name="box">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.0504"/>
      <inertia ixx="1.05e-05" ixy="0" ixz="0" iyy="1.89e-05" iyz="0" izz="2.184e-05"/>
    </inertial>
    <visual>
      <geometry><mesh filename="box.obj" scale="1 1 1"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="box.obj" scale="1 1 1"/></geometry>
    </collision>
  </link>
</robot>
