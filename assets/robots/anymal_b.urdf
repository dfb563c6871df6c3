<?xml version="1.0"?>
<!-- xnav's ANYbotics ANYmal B, written from the figures in ../shared/robot-facts/quadrupeds.md (§3: AB, LG-anybu; the URDF's ±9.42 rad joint range; Isaac Lab's 80 N m, 7.5 rad/s DC motor, §3c).
     Leg links: masses and centres of mass as published; moments of inertia approximated (hip a sphere of r 0.08, thigh and shank uniform rods); the shank holds the shank and adapter masses, its centre of mass approximated half way to the foot.
     Collision: the base box and the foot spheres (the contacts xnav simulates). -->
<robot name="anymal_b">
  <link name="base">
    <inertial>
      <origin xyz="-0.0019606 -0.0014132 0.0502071" rpy="0 0 0"/>
      <mass value="16.7935"/>
      <inertia ixx="0.217391" ixy="0" ixz="0" iyy="0.639432" iyz="0" izz="0.624141"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.08" rpy="0 0 0"/>
      <geometry><box size="0.531 0.27 0.24"/></geometry>
    </collision>
  </link>
  <joint name="FL_hip_joint" type="revolute">
    <origin xyz="0.277 0.116 0" rpy="0 0 0"/>
    <parent link="base"/>
    <child link="FL_hip"/>
    <axis xyz="1 0 0"/>
    <limit lower="-9.42" upper="9.42" effort="80" velocity="7.5"/>
  </joint>
  <link name="FL_hip">
    <inertial>
      <origin xyz="0.0645163 -0.0037871 -0.000152" rpy="0 0 0"/>
      <mass value="1.42462"/>
      <inertia ixx="0.00364703" ixy="0" ixz="0" iyy="0.00364703" iyz="0" izz="0.00364703"/>
    </inertial>
  </link>
  <joint name="FL_thigh_joint" type="revolute">
    <origin xyz="0.0635 0.041 0" rpy="0 0 0"/>
    <parent link="FL_hip"/>
    <child link="FL_thigh"/>
    <axis xyz="0 1 0"/>
    <limit lower="-9.42" upper="9.42" effort="80" velocity="7.5"/>
  </joint>
  <link name="FL_thigh">
    <inertial>
      <origin xyz="-0.003898 0.054227 -0.214583" rpy="0 0 0"/>
      <mass value="1.63498"/>
      <inertia ixx="0.0085155" ixy="0" ixz="0" iyy="0.0085155" iyz="0" izz="0.000326995"/>
    </inertial>
  </link>
  <joint name="FL_calf_joint" type="revolute">
    <origin xyz="0 0.109 -0.25" rpy="0 0 0"/>
    <parent link="FL_thigh"/>
    <child link="FL_calf"/>
    <axis xyz="0 1 0"/>
    <limit lower="-9.42" upper="9.42" effort="80" velocity="7.5"/>
  </joint>
  <link name="FL_calf">
    <inertial>
      <origin xyz="0.05 -0.01 -0.15" rpy="0 0 0"/>
      <mass value="0.347375"/>
      <inertia ixx="0.00285961" ixy="0" ixz="0" iyy="0.00285961" iyz="0" izz="6.9475e-05"/>
    </inertial>
  </link>
  <joint name="FL_foot_joint" type="fixed">
    <origin xyz="0.1 -0.02 -0.298" rpy="0 0 0"/>
    <parent link="FL_calf"/>
    <child link="FL_foot"/>
  </joint>
  <link name="FL_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.922e-05" ixy="0" ixz="0" iyy="1.922e-05" iyz="0" izz="1.922e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.031"/></geometry>
    </collision>
  </link>
  <joint name="FR_hip_joint" type="revolute">
    <origin xyz="0.277 -0.116 0" rpy="0 0 0"/>
    <parent link="base"/>
    <child link="FR_hip"/>
    <axis xyz="1 0 0"/>
    <limit lower="-9.42" upper="9.42" effort="80" velocity="7.5"/>
  </joint>
  <link name="FR_hip">
    <inertial>
      <origin xyz="0.0645163 0.0037871 -0.000152" rpy="0 0 0"/>
      <mass value="1.42462"/>
      <inertia ixx="0.00364703" ixy="0" ixz="0" iyy="0.00364703" iyz="0" izz="0.00364703"/>
    </inertial>
  </link>
  <joint name="FR_thigh_joint" type="revolute">
    <origin xyz="0.0635 -0.041 0" rpy="0 0 0"/>
    <parent link="FR_hip"/>
    <child link="FR_thigh"/>
    <axis xyz="0 1 0"/>
    <limit lower="-9.42" upper="9.42" effort="80" velocity="7.5"/>
  </joint>
  <link name="FR_thigh">
    <inertial>
      <origin xyz="-0.003898 -0.054227 -0.214583" rpy="0 0 0"/>
      <mass value="1.63498"/>
      <inertia ixx="0.0085155" ixy="0" ixz="0" iyy="0.0085155" iyz="0" izz="0.000326995"/>
    </inertial>
  </link>
  <joint name="FR_calf_joint" type="revolute">
    <origin xyz="0 -0.109 -0.25" rpy="0 0 0"/>
    <parent link="FR_thigh"/>
    <child link="FR_calf"/>
    <axis xyz="0 1 0"/>
    <limit lower="-9.42" upper="9.42" effort="80" velocity="7.5"/>
  </joint>
  <link name="FR_calf">
    <inertial>
      <origin xyz="0.05 0.01 -0.15" rpy="0 0 0"/>
      <mass value="0.347375"/>
      <inertia ixx="0.00285961" ixy="0" ixz="0" iyy="0.00285961" iyz="0" izz="6.9475e-05"/>
    </inertial>
  </link>
  <joint name="FR_foot_joint" type="fixed">
    <origin xyz="0.1 0.02 -0.298" rpy="0 0 0"/>
    <parent link="FR_calf"/>
    <child link="FR_foot"/>
  </joint>
  <link name="FR_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.922e-05" ixy="0" ixz="0" iyy="1.922e-05" iyz="0" izz="1.922e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.031"/></geometry>
    </collision>
  </link>
  <joint name="RL_hip_joint" type="revolute">
    <origin xyz="-0.277 0.116 0" rpy="0 0 0"/>
    <parent link="base"/>
    <child link="RL_hip"/>
    <axis xyz="1 0 0"/>
    <limit lower="-9.42" upper="9.42" effort="80" velocity="7.5"/>
  </joint>
  <link name="RL_hip">
    <inertial>
      <origin xyz="-0.0645163 -0.0037871 -0.000152" rpy="0 0 0"/>
      <mass value="1.42462"/>
      <inertia ixx="0.00364703" ixy="0" ixz="0" iyy="0.00364703" iyz="0" izz="0.00364703"/>
    </inertial>
  </link>
  <joint name="RL_thigh_joint" type="revolute">
    <origin xyz="-0.0635 0.041 0" rpy="0 0 0"/>
    <parent link="RL_hip"/>
    <child link="RL_thigh"/>
    <axis xyz="0 1 0"/>
    <limit lower="-9.42" upper="9.42" effort="80" velocity="7.5"/>
  </joint>
  <link name="RL_thigh">
    <inertial>
      <origin xyz="0.003898 0.054227 -0.214583" rpy="0 0 0"/>
      <mass value="1.63498"/>
      <inertia ixx="0.0085155" ixy="0" ixz="0" iyy="0.0085155" iyz="0" izz="0.000326995"/>
    </inertial>
  </link>
  <joint name="RL_calf_joint" type="revolute">
    <origin xyz="0 0.109 -0.25" rpy="0 0 0"/>
    <parent link="RL_thigh"/>
    <child link="RL_calf"/>
    <axis xyz="0 1 0"/>
    <limit lower="-9.42" upper="9.42" effort="80" velocity="7.5"/>
  </joint>
  <link name="RL_calf">
    <inertial>
      <origin xyz="-0.05 -0.01 -0.15" rpy="0 0 0"/>
      <mass value="0.347375"/>
      <inertia ixx="0.00285961" ixy="0" ixz="0" iyy="0.00285961" iyz="0" izz="6.9475e-05"/>
    </inertial>
  </link>
  <joint name="RL_foot_joint" type="fixed">
    <origin xyz="-0.1 -0.02 -0.298" rpy="0 0 0"/>
    <parent link="RL_calf"/>
    <child link="RL_foot"/>
  </joint>
  <link name="RL_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.922e-05" ixy="0" ixz="0" iyy="1.922e-05" iyz="0" izz="1.922e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.031"/></geometry>
    </collision>
  </link>
  <joint name="RR_hip_joint" type="revolute">
    <origin xyz="-0.277 -0.116 0" rpy="0 0 0"/>
    <parent link="base"/>
    <child link="RR_hip"/>
    <axis xyz="1 0 0"/>
    <limit lower="-9.42" upper="9.42" effort="80" velocity="7.5"/>
  </joint>
  <link name="RR_hip">
    <inertial>
      <origin xyz="-0.0645163 0.0037871 -0.000152" rpy="0 0 0"/>
      <mass value="1.42462"/>
      <inertia ixx="0.00364703" ixy="0" ixz="0" iyy="0.00364703" iyz="0" izz="0.00364703"/>
    </inertial>
  </link>
  <joint name="RR_thigh_joint" type="revolute">
    <origin xyz="-0.0635 -0.041 0" rpy="0 0 0"/>
    <parent link="RR_hip"/>
    <child link="RR_thigh"/>
    <axis xyz="0 1 0"/>
    <limit lower="-9.42" upper="9.42" effort="80" velocity="7.5"/>
  </joint>
  <link name="RR_thigh">
    <inertial>
      <origin xyz="0.003898 -0.054227 -0.214583" rpy="0 0 0"/>
      <mass value="1.63498"/>
      <inertia ixx="0.0085155" ixy="0" ixz="0" iyy="0.0085155" iyz="0" izz="0.000326995"/>
    </inertial>
  </link>
  <joint name="RR_calf_joint" type="revolute">
    <origin xyz="0 -0.109 -0.25" rpy="0 0 0"/>
    <parent link="RR_thigh"/>
    <child link="RR_calf"/>
    <axis xyz="0 1 0"/>
    <limit lower="-9.42" upper="9.42" effort="80" velocity="7.5"/>
  </joint>
  <link name="RR_calf">
    <inertial>
      <origin xyz="-0.05 0.01 -0.15" rpy="0 0 0"/>
      <mass value="0.347375"/>
      <inertia ixx="0.00285961" ixy="0" ixz="0" iyy="0.00285961" iyz="0" izz="6.9475e-05"/>
    </inertial>
  </link>
  <joint name="RR_foot_joint" type="fixed">
    <origin xyz="-0.1 0.02 -0.298" rpy="0 0 0"/>
    <parent link="RR_calf"/>
    <child link="RR_foot"/>
  </joint>
  <link name="RR_foot">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.922e-05" ixy="0" ixz="0" iyy="1.922e-05" iyz="0" izz="1.922e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.031"/></geometry>
    </collision>
  </link>
</robot>
