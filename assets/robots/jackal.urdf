<?xml version="1.0"?>
<!-- Clearpath Jackal, written for xnav from ../shared/robot-facts/wheeled.md (JK-urdf).
     base_link is on the floor under the chassis centre (the description's base_footprint).
     Chassis box 0.420 x 0.310 x 0.184, 16.523 kg; four 0.098 m wheels of 0.477 kg, wheelbase
     0.262, track 0.37559; axles 0.100 above the floor. The chassis box's height above the floor
     is an estimate (its bottom put at the base_link height of 0.0655). -->
<robot name="jackal">
  <link name="base_link">
    <inertial>
      <origin xyz="0.012 0.002 0.1325"/>
      <mass value="16.524"/>
      <inertia ixx="0.3136" ixy="0" ixz="0" iyy="0.3922" iyz="0" izz="0.4485"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.1575"/>
      <geometry><box size="0.420 0.310 0.184"/></geometry>
    </collision>
  </link>
  <link name="front_left_wheel">
    <inertial><mass value="0.477"/><inertia ixx="0.0013" ixy="0" ixz="0" iyy="0.0024" iyz="0" izz="0.0013"/></inertial>
    <collision><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.098" length="0.040"/></geometry></collision>
  </link>
  <link name="front_right_wheel">
    <inertial><mass value="0.477"/><inertia ixx="0.0013" ixy="0" ixz="0" iyy="0.0024" iyz="0" izz="0.0013"/></inertial>
    <collision><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.098" length="0.040"/></geometry></collision>
  </link>
  <link name="rear_left_wheel">
    <inertial><mass value="0.477"/><inertia ixx="0.0013" ixy="0" ixz="0" iyy="0.0024" iyz="0" izz="0.0013"/></inertial>
    <collision><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.098" length="0.040"/></geometry></collision>
  </link>
  <link name="rear_right_wheel">
    <inertial><mass value="0.477"/><inertia ixx="0.0013" ixy="0" ixz="0" iyy="0.0024" iyz="0" izz="0.0013"/></inertial>
    <collision><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.098" length="0.040"/></geometry></collision>
  </link>
  <joint name="front_left_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="front_left_wheel"/>
    <origin xyz="0.131 0.18780 0.100"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="front_right_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="front_right_wheel"/>
    <origin xyz="0.131 -0.18780 0.100"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="rear_left_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="rear_left_wheel"/>
    <origin xyz="-0.131 0.18780 0.100"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="rear_right_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="rear_right_wheel"/>
    <origin xyz="-0.131 -0.18780 0.100"/><axis xyz="0 1 0"/>
  </joint>
</robot>
