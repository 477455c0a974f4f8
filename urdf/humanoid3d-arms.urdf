<?xml version="1.0"?>
<!-- 3D humanoid gait model: de Leva (1996) male segment tables, Table B.1 feet and pads, height 1.8 m, mass 80 kg -->
<!-- Written by `gaitlab model`; see urdf/README.md. Pads: sphere collisions named pad_* with <gaitlab:pad> parameters. -->
<robot name="humanoid3d" xmlns:gaitlab="urn:gaitlab:urdf">
  <link name="pelvis">
    <inertial>
      <origin xyz="0 0 0.05852269385" rpy="0 0 0"/>
      <mass value="8.936"/>
      <inertia ixx="0.07669374818" iyy="0.06156202959" izz="0.0698692263" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.07531878231" rpy="0 0 0"/>
      <geometry><cylinder radius="0.13" length="0.1506375646"/></geometry>
    </visual>
  </link>
  <link name="torso">
    <inertial>
      <origin xyz="0 0 0.233117877" rpy="0 0 0"/>
      <mass value="25.832"/>
      <inertia ixx="0.6781042473" iyy="0.5004773529" izz="0.3150077736" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.2365537048" rpy="0 0 0"/>
      <geometry><cylinder radius="0.14" length="0.4731074095"/></geometry>
    </visual>
  </link>
  <link name="lumbar_yaw_link">
  </link>
  <link name="lumbar_roll_link">
  </link>
  <link name="head">
    <inertial>
      <origin xyz="0 0 0.1255155405" rpy="0 0 0"/>
      <mass value="5.552"/>
      <inertia ixx="0.03214676031" iyy="0.0347434597" izz="0.02385244866" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.12" rpy="0 0 0"/>
      <geometry><sphere radius="0.1"/></geometry>
    </visual>
  </link>
  <joint name="lumbar_yaw" type="revolute">
    <parent link="pelvis"/>
    <child link="lumbar_yaw_link"/>
    <origin xyz="0 0 0.1506375646" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.6" upper="0.6" effort="80" velocity="20"/>
  </joint>
  <joint name="lumbar_roll" type="revolute">
    <parent link="lumbar_yaw_link"/>
    <child link="lumbar_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="160" velocity="20"/>
  </joint>
  <joint name="lumbar_pitch" type="revolute">
    <parent link="lumbar_roll_link"/>
    <child link="torso"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.2" upper="0.5" effort="240" velocity="20"/>
  </joint>
  <joint name="neck" type="fixed">
    <parent link="torso"/>
    <child link="head"/>
    <origin xyz="0 0 0.4731074095" rpy="0 0 0"/>
  </joint>
  <link name="upper_arm_l">
    <inertial>
      <origin xyz="0 0 -0.1681074279" rpy="0 0 0"/>
      <mass value="2.168"/>
      <inertia ixx="0.01493723315" iyy="0.01330714839" izz="0.00459086597" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.1456232051" rpy="0 3.141592654 0"/>
      <geometry><cylinder radius="0.04" length="0.2912464101"/></geometry>
    </visual>
  </link>
  <link name="forearm_l">
    <inertial>
      <origin xyz="0 0 -0.1271629799" rpy="0 0 0"/>
      <mass value="1.296"/>
      <inertia ixx="0.007630486671" iyy="0.007034379943" izz="0.001466576814" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.1390063182" rpy="0 3.141592654 0"/>
      <geometry><cylinder radius="0.035" length="0.2780126364"/></geometry>
    </visual>
  </link>
  <link name="hand_l">
    <inertial>
      <origin xyz="0 0 -0.07040574383" rpy="0 0 0"/>
      <mass value="0.488"/>
      <inertia ixx="0.001528625532" iyy="0.001020038472" izz="0.0006232618822" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.04456059736" rpy="0 3.141592654 0"/>
      <geometry><cylinder radius="0.03" length="0.08912119472"/></geometry>
    </visual>
  </link>
  <joint name="shoulder_l" type="revolute">
    <parent link="torso"/>
    <child link="upper_arm_l"/>
    <origin xyz="0 0.18 0.423046525" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1" upper="1.5" effort="80" velocity="20"/>
  </joint>
  <joint name="elbow_l" type="fixed">
    <parent link="upper_arm_l"/>
    <child link="forearm_l"/>
    <origin xyz="0 0 -0.2912464101" rpy="0 0 0"/>
  </joint>
  <joint name="wrist_l" type="fixed">
    <parent link="forearm_l"/>
    <child link="hand_l"/>
    <origin xyz="0 0 -0.2780126364" rpy="0 0 0"/>
  </joint>
  <link name="hip_yaw_link_l">
  </link>
  <link name="hip_roll_link_l">
  </link>
  <link name="thigh_l">
    <inertial>
      <origin xyz="0 0 -0.1787499253" rpy="0 0 0"/>
      <mass value="11.328"/>
      <inertia ixx="0.23363019" iyy="0.23363019" izz="0.0479192159" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.2182538771" rpy="0 3.141592654 0"/>
      <geometry><cylinder radius="0.06" length="0.4365077542"/></geometry>
    </visual>
  </link>
  <link name="shank_l">
    <inertial>
      <origin xyz="0 0 -0.1972070075" rpy="0 0 0"/>
      <mass value="3.464"/>
      <inertia ixx="0.04393921091" iyy="0.04220608066" izz="0.007256131654" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.2243538196" rpy="0 3.141592654 0"/>
      <geometry><cylinder radius="0.045" length="0.4487076393"/></geometry>
    </visual>
  </link>
  <link name="talus_l">
  </link>
  <link name="hindfoot_l">
    <inertial>
      <origin xyz="0.01473333333 0 -0.02393333333" rpy="0 0 0"/>
      <mass value="0.548"/>
      <inertia ixx="0.0005999946886" iyy="0.002342265946" izz="0.002577331503" ixy="0" ixz="0" iyz="0"/>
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
      <mass value="0.548"/>
      <inertia ixx="0.0005999946886" iyy="0.002342265946" izz="0.002577331503" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision name="pad_l_forefoot_medial">
      <origin xyz="0.0928 -0.035 -0.0118" rpy="0 0 0"/>
      <geometry><sphere radius="0.0165"/></geometry>
    </collision>
    <gaitlab:pad collision="pad_l_forefoot_medial" k="406000000" a="0.00412" mu_static="0.6" mu_dynamic="0.5" v_static="0.005" v_dynamic="0.01"/>
    <collision name="pad_l_forefoot_lateral">
      <origin xyz="0.0928 0.035 -0.0118" rpy="0 0 0"/>
      <geometry><sphere radius="0.0165"/></geometry>
    </collision>
    <gaitlab:pad collision="pad_l_forefoot_lateral" k="406000000" a="0.00412" mu_static="0.6" mu_dynamic="0.5" v_static="0.005" v_dynamic="0.01"/>
    <visual>
      <origin xyz="0.0464 0 -0.0059" rpy="0 1.697272771 0"/>
      <geometry><cylinder radius="0.015" length="0.09354720733"/></geometry>
    </visual>
  </link>
  <joint name="hip_yaw_l" type="revolute">
    <parent link="pelvis"/>
    <child link="hip_yaw_link_l"/>
    <origin xyz="0 0.09 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.6" upper="0.6" effort="80" velocity="20"/>
  </joint>
  <joint name="hip_roll_l" type="revolute">
    <parent link="hip_yaw_link_l"/>
    <child link="hip_roll_link_l"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.6" upper="0.6" effort="160" velocity="20"/>
  </joint>
  <joint name="hip_pitch_l" type="revolute">
    <parent link="hip_roll_link_l"/>
    <child link="thigh_l"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.52" upper="2.09" effort="240" velocity="20"/>
  </joint>
  <joint name="knee_l" type="revolute">
    <parent link="thigh_l"/>
    <child link="shank_l"/>
    <origin xyz="0 0 -0.4365077542" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.3" upper="0" effort="240" velocity="20"/>
  </joint>
  <joint name="ankle_pitch_l" type="revolute">
    <parent link="shank_l"/>
    <child link="talus_l"/>
    <origin xyz="0 0 -0.4487076393" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.87" upper="0.52" effort="200" velocity="20"/>
  </joint>
  <joint name="ankle_roll_l" type="revolute">
    <parent link="talus_l"/>
    <child link="hindfoot_l"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.4" upper="0.4" effort="80" velocity="20"/>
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
  <link name="upper_arm_r">
    <inertial>
      <origin xyz="0 0 -0.1681074279" rpy="0 0 0"/>
      <mass value="2.168"/>
      <inertia ixx="0.01493723315" iyy="0.01330714839" izz="0.00459086597" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.1456232051" rpy="0 3.141592654 0"/>
      <geometry><cylinder radius="0.04" length="0.2912464101"/></geometry>
    </visual>
  </link>
  <link name="forearm_r">
    <inertial>
      <origin xyz="0 0 -0.1271629799" rpy="0 0 0"/>
      <mass value="1.296"/>
      <inertia ixx="0.007630486671" iyy="0.007034379943" izz="0.001466576814" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.1390063182" rpy="0 3.141592654 0"/>
      <geometry><cylinder radius="0.035" length="0.2780126364"/></geometry>
    </visual>
  </link>
  <link name="hand_r">
    <inertial>
      <origin xyz="0 0 -0.07040574383" rpy="0 0 0"/>
      <mass value="0.488"/>
      <inertia ixx="0.001528625532" iyy="0.001020038472" izz="0.0006232618822" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.04456059736" rpy="0 3.141592654 0"/>
      <geometry><cylinder radius="0.03" length="0.08912119472"/></geometry>
    </visual>
  </link>
  <joint name="shoulder_r" type="revolute">
    <parent link="torso"/>
    <child link="upper_arm_r"/>
    <origin xyz="0 -0.18 0.423046525" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1" upper="1.5" effort="80" velocity="20"/>
  </joint>
  <joint name="elbow_r" type="fixed">
    <parent link="upper_arm_r"/>
    <child link="forearm_r"/>
    <origin xyz="0 0 -0.2912464101" rpy="0 0 0"/>
  </joint>
  <joint name="wrist_r" type="fixed">
    <parent link="forearm_r"/>
    <child link="hand_r"/>
    <origin xyz="0 0 -0.2780126364" rpy="0 0 0"/>
  </joint>
  <link name="hip_yaw_link_r">
  </link>
  <link name="hip_roll_link_r">
  </link>
  <link name="thigh_r">
    <inertial>
      <origin xyz="0 0 -0.1787499253" rpy="0 0 0"/>
      <mass value="11.328"/>
      <inertia ixx="0.23363019" iyy="0.23363019" izz="0.0479192159" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.2182538771" rpy="0 3.141592654 0"/>
      <geometry><cylinder radius="0.06" length="0.4365077542"/></geometry>
    </visual>
  </link>
  <link name="shank_r">
    <inertial>
      <origin xyz="0 0 -0.1972070075" rpy="0 0 0"/>
      <mass value="3.464"/>
      <inertia ixx="0.04393921091" iyy="0.04220608066" izz="0.007256131654" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.2243538196" rpy="0 3.141592654 0"/>
      <geometry><cylinder radius="0.045" length="0.4487076393"/></geometry>
    </visual>
  </link>
  <link name="talus_r">
  </link>
  <link name="hindfoot_r">
    <inertial>
      <origin xyz="0.01473333333 0 -0.02393333333" rpy="0 0 0"/>
      <mass value="0.548"/>
      <inertia ixx="0.0005999946886" iyy="0.002342265946" izz="0.002577331503" ixy="0" ixz="0" iyz="0"/>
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
      <mass value="0.548"/>
      <inertia ixx="0.0005999946886" iyy="0.002342265946" izz="0.002577331503" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <collision name="pad_r_forefoot_medial">
      <origin xyz="0.0928 0.035 -0.0118" rpy="0 0 0"/>
      <geometry><sphere radius="0.0165"/></geometry>
    </collision>
    <gaitlab:pad collision="pad_r_forefoot_medial" k="406000000" a="0.00412" mu_static="0.6" mu_dynamic="0.5" v_static="0.005" v_dynamic="0.01"/>
    <collision name="pad_r_forefoot_lateral">
      <origin xyz="0.0928 -0.035 -0.0118" rpy="0 0 0"/>
      <geometry><sphere radius="0.0165"/></geometry>
    </collision>
    <gaitlab:pad collision="pad_r_forefoot_lateral" k="406000000" a="0.00412" mu_static="0.6" mu_dynamic="0.5" v_static="0.005" v_dynamic="0.01"/>
    <visual>
      <origin xyz="0.0464 0 -0.0059" rpy="0 1.697272771 0"/>
      <geometry><cylinder radius="0.015" length="0.09354720733"/></geometry>
    </visual>
  </link>
  <joint name="hip_yaw_r" type="revolute">
    <parent link="pelvis"/>
    <child link="hip_yaw_link_r"/>
    <origin xyz="0 -0.09 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.6" upper="0.6" effort="80" velocity="20"/>
  </joint>
  <joint name="hip_roll_r" type="revolute">
    <parent link="hip_yaw_link_r"/>
    <child link="hip_roll_link_r"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.6" upper="0.6" effort="160" velocity="20"/>
  </joint>
  <joint name="hip_pitch_r" type="revolute">
    <parent link="hip_roll_link_r"/>
    <child link="thigh_r"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.52" upper="2.09" effort="240" velocity="20"/>
  </joint>
  <joint name="knee_r" type="revolute">
    <parent link="thigh_r"/>
    <child link="shank_r"/>
    <origin xyz="0 0 -0.4365077542" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.3" upper="0" effort="240" velocity="20"/>
  </joint>
  <joint name="ankle_pitch_r" type="revolute">
    <parent link="shank_r"/>
    <child link="talus_r"/>
    <origin xyz="0 0 -0.4487076393" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.87" upper="0.52" effort="200" velocity="20"/>
  </joint>
  <joint name="ankle_roll_r" type="revolute">
    <parent link="talus_r"/>
    <child link="hindfoot_r"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.4" upper="0.4" effort="80" velocity="20"/>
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
