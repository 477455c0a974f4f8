<?xml version="1.0"?>
<!-- 11-dof sagittal gait model (thesis Fig. 5.7): Winter segment values (Table A.1), two-segment feet and pads (Table B.1), height 1.8 m, mass 80 kg -->
<!-- Written by `gaitlab model`; see urdf/README.md. Pads: sphere collisions named pad_* with <gaitlab:pad> parameters. -->
<robot name="sagittal11" xmlns:gaitlab="urn:gaitlab:urdf">
  <link name="world">
  </link>
  <link name="base_x">
  </link>
  <link name="base_z">
  </link>
  <link name="hat">
    <inertial>
      <origin xyz="0 0 0.342144" rpy="0 0 0"/>
      <mass value="54.24"/>
      <inertia ixx="3.586022578" iyy="3.586022578" izz="0.8965056444" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.2592" rpy="0 0 0"/>
      <geometry><cylinder radius="0.12" length="0.5184"/></geometry>
    </visual>
  </link>
  <joint name="base_x" type="prismatic">
    <parent link="world"/>
    <child link="base_x"/>
    <origin xyz="0 0 0.9656" rpy="0 0 0"/>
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
      <origin xyz="0 0 -0.190953" rpy="0 0 0"/>
      <mass value="8"/>
      <inertia ixx="0.162320066" iyy="0.162320066" izz="0.0405800165" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.2205" rpy="0 3.141592654 0"/>
      <geometry><cylinder radius="0.06" length="0.441"/></geometry>
    </visual>
  </link>
  <link name="shank_l">
    <inertial>
      <origin xyz="0 0 -0.1917324" rpy="0 0 0"/>
      <mass value="3.72"/>
      <inertia ixx="0.06652303427" iyy="0.06652303427" izz="0.01663075857" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.2214" rpy="0 3.141592654 0"/>
      <geometry><cylinder radius="0.045" length="0.4428"/></geometry>
    </visual>
  </link>
  <link name="hindfoot_l">
    <inertial>
      <origin xyz="0.01473333333 0 -0.02393333333" rpy="0 0 0"/>
      <mass value="0.58"/>
      <inertia ixx="0.006333745" iyy="0.006333745" izz="0.00158343625" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision name="pad_l_heel">
      <origin xyz="-0.0066 0 -0.0359" rpy="0 0 0"/>
      <geometry><sphere radius="0.0459"/></geometry>
    </collision>
    <gaitlab:pad collision="pad_l_heel" k="37200000" a="0.0648" mu_static="0.6" mu_dynamic="0.5" v_static="0.005" v_dynamic="0.01"/>
    <visual>
      <origin xyz="0.0221 0 -0.0359" rpy="0 1.570796327 0"/>
      <geometry><cylinder radius="0.02" length="0.0574"/></geometry>
    </visual>
  </link>
  <link name="forefoot_l">
    <inertial>
      <origin xyz="0.0464 0 -0.0059" rpy="0 0 0"/>
      <mass value="0.58"/>
      <inertia ixx="0.006333745" iyy="0.006333745" izz="0.00158343625" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision name="pad_l_forefoot">
      <origin xyz="0.0928 0 -0.0118" rpy="0 0 0"/>
      <geometry><sphere radius="0.0165"/></geometry>
    </collision>
    <gaitlab:pad collision="pad_l_forefoot" k="406000000" a="0.00412" mu_static="0.6" mu_dynamic="0.5" v_static="0.005" v_dynamic="0.01"/>
    <visual>
      <origin xyz="0.0464 0 -0.0059" rpy="0 1.697272771 0"/>
      <geometry><cylinder radius="0.015" length="0.09354720733"/></geometry>
    </visual>
  </link>
  <joint name="hip_l" type="revolute">
    <parent link="hat"/>
    <child link="thigh_l"/>
    <origin xyz="0 0.09 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.52" upper="2.09" effort="240" velocity="20"/>
  </joint>
  <joint name="knee_l" type="revolute">
    <parent link="thigh_l"/>
    <child link="shank_l"/>
    <origin xyz="0 0 -0.441" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.3" upper="0" effort="240" velocity="20"/>
  </joint>
  <joint name="ankle_l" type="revolute">
    <parent link="shank_l"/>
    <child link="hindfoot_l"/>
    <origin xyz="0 0 -0.4428" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.87" upper="0.52" effort="200" velocity="20"/>
  </joint>
  <joint name="midfoot_l" type="revolute">
    <parent link="hindfoot_l"/>
    <child link="forefoot_l"/>
    <origin xyz="0.0508 0 -0.0359" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.35" upper="0.35" effort="0" velocity="20"/>
    <dynamics damping="1.03" friction="0"/>
    <gaitlab:spring k="343"/>
  </joint>
  <link name="thigh_r">
    <inertial>
      <origin xyz="0 0 -0.190953" rpy="0 0 0"/>
      <mass value="8"/>
      <inertia ixx="0.162320066" iyy="0.162320066" izz="0.0405800165" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.2205" rpy="0 3.141592654 0"/>
      <geometry><cylinder radius="0.06" length="0.441"/></geometry>
    </visual>
  </link>
  <link name="shank_r">
    <inertial>
      <origin xyz="0 0 -0.1917324" rpy="0 0 0"/>
      <mass value="3.72"/>
      <inertia ixx="0.06652303427" iyy="0.06652303427" izz="0.01663075857" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.2214" rpy="0 3.141592654 0"/>
      <geometry><cylinder radius="0.045" length="0.4428"/></geometry>
    </visual>
  </link>
  <link name="hindfoot_r">
    <inertial>
      <origin xyz="0.01473333333 0 -0.02393333333" rpy="0 0 0"/>
      <mass value="0.58"/>
      <inertia ixx="0.006333745" iyy="0.006333745" izz="0.00158343625" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision name="pad_r_heel">
      <origin xyz="-0.0066 0 -0.0359" rpy="0 0 0"/>
      <geometry><sphere radius="0.0459"/></geometry>
    </collision>
    <gaitlab:pad collision="pad_r_heel" k="37200000" a="0.0648" mu_static="0.6" mu_dynamic="0.5" v_static="0.005" v_dynamic="0.01"/>
    <visual>
      <origin xyz="0.0221 0 -0.0359" rpy="0 1.570796327 0"/>
      <geometry><cylinder radius="0.02" length="0.0574"/></geometry>
    </visual>
  </link>
  <link name="forefoot_r">
    <inertial>
      <origin xyz="0.0464 0 -0.0059" rpy="0 0 0"/>
      <mass value="0.58"/>
      <inertia ixx="0.006333745" iyy="0.006333745" izz="0.00158343625" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision name="pad_r_forefoot">
      <origin xyz="0.0928 0 -0.0118" rpy="0 0 0"/>
      <geometry><sphere radius="0.0165"/></geometry>
    </collision>
    <gaitlab:pad collision="pad_r_forefoot" k="406000000" a="0.00412" mu_static="0.6" mu_dynamic="0.5" v_static="0.005" v_dynamic="0.01"/>
    <visual>
      <origin xyz="0.0464 0 -0.0059" rpy="0 1.697272771 0"/>
      <geometry><cylinder radius="0.015" length="0.09354720733"/></geometry>
    </visual>
  </link>
  <joint name="hip_r" type="revolute">
    <parent link="hat"/>
    <child link="thigh_r"/>
    <origin xyz="0 -0.09 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.52" upper="2.09" effort="240" velocity="20"/>
  </joint>
  <joint name="knee_r" type="revolute">
    <parent link="thigh_r"/>
    <child link="shank_r"/>
    <origin xyz="0 0 -0.441" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.3" upper="0" effort="240" velocity="20"/>
  </joint>
  <joint name="ankle_r" type="revolute">
    <parent link="shank_r"/>
    <child link="hindfoot_r"/>
    <origin xyz="0 0 -0.4428" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.87" upper="0.52" effort="200" velocity="20"/>
  </joint>
  <joint name="midfoot_r" type="revolute">
    <parent link="hindfoot_r"/>
    <child link="forefoot_r"/>
    <origin xyz="0.0508 0 -0.0359" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.35" upper="0.35" effort="0" velocity="20"/>
    <dynamics damping="1.03" friction="0"/>
    <gaitlab:spring k="343"/>
  </joint>
</robot>
