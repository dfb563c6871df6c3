<?xml version="1.0"?>
<!-- TurtleBot 2 on a Kobuki base, written for xnav from ../shared/robot-facts/wheeled.md
     (KB-urdf, KB-tbk, TB-prop). base_link is on the floor (the description's base_footprint).
     Kobuki cylinder radius 0.176, height 0.10938, 2.4 kg, from 0.0102 above the floor; two 0.035 m
     wheels (0.01 kg placeholders in the description), track 0.230; the Kinect's collision box
     0.07271 x 0.27794 x 0.070 where the RGB camera link sits (-0.087, -0.0135, 0.287 above
     base_link). The stack plates between them are not in the facts and are left out. -->
<robot name="turtlebot2">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.0649"/>
      <mass value="2.4"/>
      <inertia ixx="0.0210" ixy="0" ixz="0" iyy="0.0210" iyz="0" izz="0.0372"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.0649"/>
      <geometry><cylinder radius="0.176" length="0.10938"/></geometry>
    </collision>
  </link>
  <link name="wheel_left_link">
    <inertial><mass value="0.01"/><inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.00001" iyz="0" izz="0.00001"/></inertial>
    <collision><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.035" length="0.0206"/></geometry></collision>
  </link>
  <link name="wheel_right_link">
    <inertial><mass value="0.01"/><inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.00001" iyz="0" izz="0.00001"/></inertial>
    <collision><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.035" length="0.0206"/></geometry></collision>
  </link>
  <link name="kinect_link">
    <collision><geometry><box size="0.07271 0.27794 0.070"/></geometry></collision>
  </link>
  <joint name="wheel_left_joint" type="continuous">
    <parent link="base_link"/><child link="wheel_left_link"/>
    <origin xyz="0 0.115 0.0352"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="wheel_right_joint" type="continuous">
    <parent link="base_link"/><child link="wheel_right_link"/>
    <origin xyz="0 -0.115 0.0352"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="kinect_joint" type="fixed">
    <parent link="base_link"/><child link="kinect_link"/>
    <origin xyz="-0.087 -0.0135 0.2972"/>
  </joint>
</robot>
