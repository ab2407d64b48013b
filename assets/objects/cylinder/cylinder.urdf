<?xml version="1.0"?>
<!-- vfgrasp cylinder r 25 mm, h 80 mm, 64 facets, plastic (1000 kg/m^3), label texture.
     Written by assets/objects/make_objects.py (assets/objects/README.md): the inertial is
     integrated from the mesh; origin = centre of mass in the mesh frame, inertia about it. -->
<robot name="cylinder">
  <link name="cylinder">
    <inertial>
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <mass value="0.156827424527"/>
      <inertia ixx="0.000108106246553" ixy="0" ixz="0" iyy="0.000108106246553" iyz="0" izz="4.89299069445e-05"/>
    </inertial>
    <visual>
      <geometry><mesh filename="cylinder.obj" scale="1 1 1"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="cylinder.obj" scale="1 1 1"/></geometry>
    </collision>
  </link>
</robot>
