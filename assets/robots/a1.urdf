<?xml version="1.0"?>
<!-- xnav's Unitree A1, written from the figures in ../shared/robot-facts/quadrupeds.md (§2, the new set: LG-a1u, MJ-a1; limits and the 33.5 N m, 21 rad/s motors of unitree_ros / Isaac Lab, §2c).
     Leg links: masses and centres of mass as published; moments of inertia approximated (hip a sphere of r 0.046, thigh and calf uniform rods).
     Collision: the base box and the foot spheres (the contacts xnav simulates). -->
<robot name="a1">
  <link name="base">
    <inertial>
      <origin xyz="0.012731 0.002186 0.000515" rpy="0 0 0"/>
      <mass value="4.713"/>
      <inertia ixx="0.0168399" ixy="0" ixz="0" iyy="0.056579" iyz="0" izz="0.0647136"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.267 0.194 0.114"/></geometry>
    </collision>
  </link>
  <joint name="FL_hip_joint" type="revolute">
    <origin xyz="0.183 0.047 0" rpy="0 0 0"/>
    <parent link="base"/>
    <child link="FL_hip"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.802851" upper="0.802851" effort="33.5" velocity="21"/>
  </joint>
  <link name="FL_hip">
    <inertial>
      <origin xyz="-0.003311 0.000635 3.1e-05" rpy="0 0 0"/>
      <mass value="0.696"/>
      <inertia ixx="0.000589094" ixy="0" ixz="0" iyy="0.000589094" iyz="0" izz="0.000589094"/>
    </inertial>
  </link>
  <joint name="FL_thigh_joint" type="revolute">
    <origin xyz="0 0.08505 0" rpy="0 0 0"/>
    <parent link="FL_hip"/>
    <child link="FL_thigh"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0472" upper="4.18879" effort="33.5" velocity="21"/>
  </joint>
  <link name="FL_thigh">
    <inertial>
      <origin xyz="-0.003237 -0.022327 -0.027326" rpy="0 0 0"/>
      <mass value="1.013"/>
      <inertia ixx="0.00337667" ixy="0" ixz="0" iyy="0.00337667" iyz="0" izz="0.0002026"/>
    </inertial>
  </link>
  <joint name="FL_calf_joint" type="revolute">
    <origin xyz="0 0 -0.2" rpy="0 0 0"/>
    <parent link="FL_thigh"/>
    <child link="FL_calf"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.69653" upper="-0.916298" effort="33.5" velocity="21"/>
  </joint>
  <link name="FL_calf">
    <inertial>
      <origin xyz="0.006435 0 -0.107388" rpy="0 0 0"/>
      <mass value="0.166"/>
      <inertia ixx="0.000553333" ixy="0" ixz="0" iyy="0.000553333" iyz="0" izz="3.32e-05"/>
    </inertial>
  </link>
  <joint name="FL_foot_joint" type="fixed">
    <origin xyz="0 0 -0.2" rpy="0 0 0"/>
    <parent link="FL_calf"/>
    <child link="FL_foot"/>
  </joint>
  <link name="FL_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="9.6e-06" ixy="0" ixz="0" iyy="9.6e-06" iyz="0" izz="9.6e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
  </link>
  <joint name="FR_hip_joint" type="revolute">
    <origin xyz="0.183 -0.047 0" rpy="0 0 0"/>
    <parent link="base"/>
    <child link="FR_hip"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.802851" upper="0.802851" effort="33.5" velocity="21"/>
  </joint>
  <link name="FR_hip">
    <inertial>
      <origin xyz="-0.003311 -0.000635 3.1e-05" rpy="0 0 0"/>
      <mass value="0.696"/>
      <inertia ixx="0.000589094" ixy="0" ixz="0" iyy="0.000589094" iyz="0" izz="0.000589094"/>
    </inertial>
  </link>
  <joint name="FR_thigh_joint" type="revolute">
    <origin xyz="0 -0.08505 0" rpy="0 0 0"/>
    <parent link="FR_hip"/>
    <child link="FR_thigh"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0472" upper="4.18879" effort="33.5" velocity="21"/>
  </joint>
  <link name="FR_thigh">
    <inertial>
      <origin xyz="-0.003237 0.022327 -0.027326" rpy="0 0 0"/>
      <mass value="1.013"/>
      <inertia ixx="0.00337667" ixy="0" ixz="0" iyy="0.00337667" iyz="0" izz="0.0002026"/>
    </inertial>
  </link>
  <joint name="FR_calf_joint" type="revolute">
    <origin xyz="0 0 -0.2" rpy="0 0 0"/>
    <parent link="FR_thigh"/>
    <child link="FR_calf"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.69653" upper="-0.916298" effort="33.5" velocity="21"/>
  </joint>
  <link name="FR_calf">
    <inertial>
      <origin xyz="0.006435 0 -0.107388" rpy="0 0 0"/>
      <mass value="0.166"/>
      <inertia ixx="0.000553333" ixy="0" ixz="0" iyy="0.000553333" iyz="0" izz="3.32e-05"/>
    </inertial>
  </link>
  <joint name="FR_foot_joint" type="fixed">
    <origin xyz="0 0 -0.2" rpy="0 0 0"/>
    <parent link="FR_calf"/>
    <child link="FR_foot"/>
  </joint>
  <link name="FR_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="9.6e-06" ixy="0" ixz="0" iyy="9.6e-06" iyz="0" izz="9.6e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
  </link>
  <joint name="RL_hip_joint" type="revolute">
    <origin xyz="-0.183 0.047 0" rpy="0 0 0"/>
    <parent link="base"/>
    <child link="RL_hip"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.802851" upper="0.802851" effort="33.5" velocity="21"/>
  </joint>
  <link name="RL_hip">
    <inertial>
      <origin xyz="0.003311 0.000635 3.1e-05" rpy="0 0 0"/>
      <mass value="0.696"/>
      <inertia ixx="0.000589094" ixy="0" ixz="0" iyy="0.000589094" iyz="0" izz="0.000589094"/>
    </inertial>
  </link>
  <joint name="RL_thigh_joint" type="revolute">
    <origin xyz="0 0.08505 0" rpy="0 0 0"/>
    <parent link="RL_hip"/>
    <child link="RL_thigh"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0472" upper="4.18879" effort="33.5" velocity="21"/>
  </joint>
  <link name="RL_thigh">
    <inertial>
      <origin xyz="-0.003237 -0.022327 -0.027326" rpy="0 0 0"/>
      <mass value="1.013"/>
      <inertia ixx="0.00337667" ixy="0" ixz="0" iyy="0.00337667" iyz="0" izz="0.0002026"/>
    </inertial>
  </link>
  <joint name="RL_calf_joint" type="revolute">
    <origin xyz="0 0 -0.2" rpy="0 0 0"/>
    <parent link="RL_thigh"/>
    <child link="RL_calf"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.69653" upper="-0.916298" effort="33.5" velocity="21"/>
  </joint>
  <link name="RL_calf">
    <inertial>
      <origin xyz="0.006435 0 -0.107388" rpy="0 0 0"/>
      <mass value="0.166"/>
      <inertia ixx="0.000553333" ixy="0" ixz="0" iyy="0.000553333" iyz="0" izz="3.32e-05"/>
    </inertial>
  </link>
  <joint name="RL_foot_joint" type="fixed">
    <origin xyz="0 0 -0.2" rpy="0 0 0"/>
    <parent link="RL_calf"/>
    <child link="RL_foot"/>
  </joint>
  <link name="RL_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="9.6e-06" ixy="0" ixz="0" iyy="9.6e-06" iyz="0" izz="9.6e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
  </link>
  <joint name="RR_hip_joint" type="revolute">
    <origin xyz="-0.183 -0.047 0" rpy="0 0 0"/>
    <parent link="base"/>
    <child link="RR_hip"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.802851" upper="0.802851" effort="33.5" velocity="21"/>
  </joint>
  <link name="RR_hip">
    <inertial>
      <origin xyz="0.003311 -0.000635 3.1e-05" rpy="0 0 0"/>
      <mass value="0.696"/>
      <inertia ixx="0.000589094" ixy="0" ixz="0" iyy="0.000589094" iyz="0" izz="0.000589094"/>
    </inertial>
  </link>
  <joint name="RR_thigh_joint" type="revolute">
    <origin xyz="0 -0.08505 0" rpy="0 0 0"/>
    <parent link="RR_hip"/>
    <child link="RR_thigh"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0472" upper="4.18879" effort="33.5" velocity="21"/>
  </joint>
  <link name="RR_thigh">
    <inertial>
      <origin xyz="-0.003237 0.022327 -0.027326" rpy="0 0 0"/>
      <mass value="1.013"/>
      <inertia ixx="0.00337667" ixy="0" ixz="0" iyy="0.00337667" iyz="0" izz="0.0002026"/>
    </inertial>
  </link>
  <joint name="RR_calf_joint" type="revolute">
    <origin xyz="0 0 -0.2" rpy="0 0 0"/>
    <parent link="RR_thigh"/>
    <child link="RR_calf"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.69653" upper="-0.916298" effort="33.5" velocity="21"/>
  </joint>
  <link name="RR_calf">
    <inertial>
      <origin xyz="0.006435 0 -0.107388" rpy="0 0 0"/>
      <mass value="0.166"/>
      <inertia ixx="0.000553333" ixy="0" ixz="0" iyy="0.000553333" iyz="0" izz="3.32e-05"/>
    </inertial>
  </link>
  <joint name="RR_foot_joint" type="fixed">
    <origin xyz="0 0 -0.2" rpy="0 0 0"/>
    <parent link="RR_calf"/>
    <child link="RR_foot"/>
  </joint>
  <link name="RR_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="9.6e-06" ixy="0" ixz="0" iyy="9.6e-06" iyz="0" izz="9.6e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
  </link>
</robot>
