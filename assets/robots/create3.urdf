<?xml version="1.0"?>
<!-- iRobot Create 3, written for xnav from ../shared/robot-facts/wheeled.md (C3-urdf, C3-wheel).
     base_link is on the floor under the body's centre. Body cylinder radius 0.164, height 0.06,
     2.3 kg plus a 0.1 kg bumper; two 0.03575 m wheels of 0.2 kg, track 0.233. The body's height
     above the floor follows the description's base_link_z_offset 0.0642 (its centre). -->
<robot name="create3">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.0642"/>
      <mass value="2.4"/>
      <inertia ixx="0.0168" ixy="0" ixz="0" iyy="0.0168" iyz="0" izz="0.0323"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.0642"/>
      <geometry><cylinder radius="0.164" length="0.06"/></geometry>
    </collision>
  </link>
  <link name="left_wheel">
    <inertial><mass value="0.2"/><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial>
    <collision><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.03575" length="0.015"/></geometry></collision>
  </link>
  <link name="right_wheel">
    <inertial><mass value="0.2"/><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial>
    <collision><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.03575" length="0.015"/></geometry></collision>
  </link>
  <joint name="left_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="left_wheel"/>
    <origin xyz="0 0.1165 0.03575"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="right_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="right_wheel"/>
    <origin xyz="0 -0.1165 0.03575"/><axis xyz="0 1 0"/>
  </joint>
</robot>
