<?xml version="1.0"?>
<!-- Peasgood et al.'s planar gait model (thesis Fig. 3.1, Table A.1 LifeMod parameters) on the two-segment feet of Table B.1 (volumetric pads, flexible midfoot), height 1.696 m, mass 64.74 kg -->
<!-- Written by `gaitlab model`; see urdf/README.md. Pads: sphere collisions named pad_* with <gaitlab:pad> parameters. -->
<robot name="peasgood7-two-segment-foot" xmlns:gaitlab="urn:gaitlab:urdf">
  <link name="world">
  </link>
  <link name="base_x">
  </link>
  <link name="base_z">
  </link>
  <link name="hat">
    <inertial>
      <origin xyz="0 0 0.279" rpy="0 0 0"/>
      <mass value="37.81"/>
      <inertia ixx="2.19" iyy="2.19" izz="0.5475" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.1735" rpy="0 0 0"/>
      <geometry><cylinder radius="0.12" length="0.347"/></geometry>
    </visual>
  </link>
  <joint name="base_x" type="prismatic">
    <parent link="world"/>
    <child link="base_x"/>
    <origin xyz="0 0 0.8930737778" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-100000" upper="100000" effort="0" velocity="20"/>
  </joint>
  <joint name="base_z" type="prismatic">
    <parent link="base_x"/>
    <child link="base_z"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-100000" upper="100000" effort="0" velocity="20"/>
  </joint>
  <joint name="base_pitch" type="continuous">
    <parent link="base_z"/>
    <child link="hat"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit effort="0" velocity="20"/>
  </joint>
  <link name="thigh_l">
    <inertial>
      <origin xyz="0 0 -0.205" rpy="0 0 0"/>
      <mass value="7.876"/>
      <inertia ixx="0.149" iyy="0.149" izz="0.03725" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.22" rpy="0 3.141592654 0"/>
      <geometry><cylinder radius="0.06" length="0.44"/></geometry>
    </visual>
  </link>
  <link name="shank_l">
    <inertial>
      <origin xyz="0 0 -0.166" rpy="0 0 0"/>
      <mass value="3.537"/>
      <inertia ixx="0.04" iyy="0.04" izz="0.01" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.188" rpy="0 3.141592654 0"/>
      <geometry><cylinder radius="0.045" length="0.376"/></geometry>
    </visual>
  </link>
  <link name="hindfoot_l">
    <inertial>
      <origin xyz="0.01388207407 0 -0.02255051852" rpy="0 0 0"/>
      <mass value="1.026"/>
      <inertia ixx="0.005" iyy="0.005" izz="0.00125" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision name="pad_l_heel">
      <origin xyz="-0.006218666667 0 -0.03382577778" rpy="0 0 0"/>
      <geometry><sphere radius="0.043248"/></geometry>
    </collision>
    <gaitlab:pad collision="pad_l_heel" k="37200000" a="0.0648" mu_static="0.6" mu_dynamic="0.5" v_static="0.005" v_dynamic="0.01"/>
    <visual>
      <origin xyz="0.02082311111 0 -0.03382577778" rpy="0 1.570796327 0"/>
      <geometry><cylinder radius="0.02" length="0.05408355556"/></geometry>
    </visual>
  </link>
  <link name="forefoot_l">
    <inertial>
      <origin xyz="0.04371911111 0 -0.005559111111" rpy="0 0 0"/>
      <mass value="1.026"/>
      <inertia ixx="0.005" iyy="0.005" izz="0.00125" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision name="pad_l_forefoot">
      <origin xyz="0.08743822222 0 -0.01111822222" rpy="0 0 0"/>
      <geometry><sphere radius="0.01554666667"/></geometry>
    </collision>
    <gaitlab:pad collision="pad_l_forefoot" k="406000000" a="0.00412" mu_static="0.6" mu_dynamic="0.5" v_static="0.005" v_dynamic="0.01"/>
    <visual>
      <origin xyz="0.04371911111 0 -0.005559111111" rpy="0 1.697272771 0"/>
      <geometry><cylinder radius="0.015" length="0.08814225758"/></geometry>
    </visual>
  </link>
  <joint name="midfoot_l" type="revolute">
    <parent link="hindfoot_l"/>
    <child link="forefoot_l"/>
    <origin xyz="0.04786488889 0 -0.03382577778" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.35" upper="0.35" effort="0" velocity="20"/>
    <dynamics damping="1.03" friction="0"/>
    <gaitlab:spring k="343"/>
  </joint>
  <joint name="hip_l" type="revolute">
    <parent link="hat"/>
    <child link="thigh_l"/>
    <origin xyz="0 0.0848 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.52" upper="2.09" effort="194.22" velocity="20"/>
  </joint>
  <joint name="knee_l" type="revolute">
    <parent link="thigh_l"/>
    <child link="shank_l"/>
    <origin xyz="0 0 -0.44" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.3" upper="0" effort="194.22" velocity="20"/>
  </joint>
  <joint name="ankle_l" type="revolute">
    <parent link="shank_l"/>
    <child link="hindfoot_l"/>
    <origin xyz="0 0 -0.376" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.87" upper="0.52" effort="161.85" velocity="20"/>
  </joint>
  <link name="thigh_r">
    <inertial>
      <origin xyz="0 0 -0.205" rpy="0 0 0"/>
      <mass value="7.876"/>
      <inertia ixx="0.149" iyy="0.149" izz="0.03725" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.22" rpy="0 3.141592654 0"/>
      <geometry><cylinder radius="0.06" length="0.44"/></geometry>
    </visual>
  </link>
  <link name="shank_r">
    <inertial>
      <origin xyz="0 0 -0.166" rpy="0 0 0"/>
      <mass value="3.537"/>
      <inertia ixx="0.04" iyy="0.04" izz="0.01" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.188" rpy="0 3.141592654 0"/>
      <geometry><cylinder radius="0.045" length="0.376"/></geometry>
    </visual>
  </link>
  <link name="hindfoot_r">
    <inertial>
      <origin xyz="0.01388207407 0 -0.02255051852" rpy="0 0 0"/>
      <mass value="1.026"/>
      <inertia ixx="0.005" iyy="0.005" izz="0.00125" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision name="pad_r_heel">
      <origin xyz="-0.006218666667 0 -0.03382577778" rpy="0 0 0"/>
      <geometry><sphere radius="0.043248"/></geometry>
    </collision>
    <gaitlab:pad collision="pad_r_heel" k="37200000" a="0.0648" mu_static="0.6" mu_dynamic="0.5" v_static="0.005" v_dynamic="0.01"/>
    <visual>
      <origin xyz="0.02082311111 0 -0.03382577778" rpy="0 1.570796327 0"/>
      <geometry><cylinder radius="0.02" length="0.05408355556"/></geometry>
    </visual>
  </link>
  <link name="forefoot_r">
    <inertial>
      <origin xyz="0.04371911111 0 -0.005559111111" rpy="0 0 0"/>
      <mass value="1.026"/>
      <inertia ixx="0.005" iyy="0.005" izz="0.00125" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision name="pad_r_forefoot">
      <origin xyz="0.08743822222 0 -0.01111822222" rpy="0 0 0"/>
      <geometry><sphere radius="0.01554666667"/></geometry>
    </collision>
    <gaitlab:pad collision="pad_r_forefoot" k="406000000" a="0.00412" mu_static="0.6" mu_dynamic="0.5" v_static="0.005" v_dynamic="0.01"/>
    <visual>
      <origin xyz="0.04371911111 0 -0.005559111111" rpy="0 1.697272771 0"/>
      <geometry><cylinder radius="0.015" length="0.08814225758"/></geometry>
    </visual>
  </link>
  <joint name="midfoot_r" type="revolute">
    <parent link="hindfoot_r"/>
    <child link="forefoot_r"/>
    <origin xyz="0.04786488889 0 -0.03382577778" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.35" upper="0.35" effort="0" velocity="20"/>
    <dynamics damping="1.03" friction="0"/>
    <gaitlab:spring k="343"/>
  </joint>
  <joint name="hip_r" type="revolute">
    <parent link="hat"/>
    <child link="thigh_r"/>
    <origin xyz="0 -0.0848 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.52" upper="2.09" effort="194.22" velocity="20"/>
  </joint>
  <joint name="knee_r" type="revolute">
    <parent link="thigh_r"/>
    <child link="shank_r"/>
    <origin xyz="0 0 -0.44" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.3" upper="0" effort="194.22" velocity="20"/>
  </joint>
  <joint name="ankle_r" type="revolute">
    <parent link="shank_r"/>
    <child link="hindfoot_r"/>
    <origin xyz="0 0 -0.376" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.87" upper="0.52" effort="161.85" velocity="20"/>
  </joint>
</robot>
