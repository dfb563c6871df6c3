<?xml version="1.0"?>
<!-- Clearpath Dingo-D, written for xnav from ../shared/robot-facts/wheeled.md (DG-d).
     base_link is on the floor under the chassis centre. Chassis 10.0 kg; two 0.049 m drive wheels
     of 0.111 kg at x 0.0989838, track 0.45232; a 0.1 kg rear caster at x -0.244.
     The description's collision is a mesh, so the chassis box is an ESTIMATE: 0.580 long (front
     bumper mount at x 0.274, caster at x -0.244, plus margin), 0.400 wide, 0.100 high from 0.0145. -->
<robot name="dingo">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.0645"/>
      <mass value="10.0"/>
      <inertia ixx="0.2216" ixy="0" ixz="0" iyy="0.2458" iyz="0" izz="0.4474"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.0645"/>
      <geometry><box size="0.580 0.400 0.100"/></geometry>
    </collision>
  </link>
  <link name="left_wheel">
    <inertial><mass value="0.111"/><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial>
    <collision><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.049" length="0.02032"/></geometry></collision>
  </link>
  <link name="right_wheel">
    <inertial><mass value="0.111"/><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial>
    <collision><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.049" length="0.02032"/></geometry></collision>
  </link>
  <link name="caster">
    <inertial><mass value="0.1"/><inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.00001" iyz="0" izz="0.00001"/></inertial>
  </link>
  <joint name="left_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="left_wheel"/>
    <origin xyz="0.0989838 0.22616 0.049"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="right_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="right_wheel"/>
    <origin xyz="0.0989838 -0.22616 0.049"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="caster_joint" type="fixed">
    <parent link="base_link"/><child link="caster"/>
    <origin xyz="-0.244 0 0.03"/>
  </joint>
</robot>
