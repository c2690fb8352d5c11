<?xml version="1.0"?>
<robot name="vs060">
  <gazebo>
    <plugin filename="libgazebo_ros_control.so" name="gazebo_ros_control">
      <robotNamespace>/vs060</robotNamespace>
    </plugin>
  </gazebo>
  <link name="world" />
  <joint name="joint_w" type="fixed">
    <parent link="world" />
    <child link="base_link" />
  </joint>
  <link name="base_link">
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0" />
      <geometry>
        <mesh filename="package://denso_robot_descriptions/vs060_description/base_link.dae" scale="1 1 1" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
      <geometry>
        <mesh filename="g1_link0_geom0.obj" />
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0" />
      <geometry>
        <mesh filename="g1_link0_geom1.obj" />
      </geometry>
    </collision>
    <inertial>
      <mass value="1" />
      <origin rpy="0.000000 0.000000 0.000000" xyz="0.000000 0.000000 0.000000" />
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1" />
    </inertial>
  </link>
  <link name="J1">
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0" />
      <geometry>
        <mesh filename="package://denso_robot_descriptions/vs060_description/J1.dae" scale="1 1 1" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.0 0.0 0.0004999963045120293" rpy="0.0 0.0 0.0" />
      <geometry>
        <mesh filename="g1_link1_geom0.obj" />
      </geometry>
    </collision>
    <inertial>
      <mass value="1" />
      <origin rpy="0.000000 0.000000 0.000000" xyz="0.000000 0.000000 0.000000" />
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1" />
    </inertial>
  </link>
  <joint name="joint_1" type="revolute">
    <parent link="base_link" />
    <child link="J1" />
    <origin rpy="0.000000 0.000000 0.000000" xyz="0.000000 0.000000 0.181500" />
    <axis xyz="-0.000000 -0.000000 1.000000" />
    <limit effort="1" lower="-2.96706" upper="2.96706" velocity="3.92699081698724" />
    <dynamics damping="0" friction="0" />
  </joint>
  <transmission name="trans_1">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="joint_1">
      <hardwareInterface>hardware_interface/PositionJointInterface</hardwareInterface>
    </joint>
    <actuator name="motor_1">
      <hardwareInterface>hardware_interface/PositionJointInterface</hardwareInterface>
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
  <link name="J2">
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0" />
      <geometry>
        <mesh filename="package://denso_robot_descriptions/vs060_description/J2.dae" scale="1 1 1" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.0 0.0 -1.19209286886246e-09" rpy="0.0 0.0 0.0" />
      <geometry>
        <mesh filename="g1_link2_geom0.obj" />
      </geometry>
    </collision>
    <inertial>
      <mass value="1" />
      <origin rpy="0.000000 0.000000 0.000000" xyz="0.000000 0.000000 0.000000" />
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1" />
    </inertial>
  </link>
  <joint name="joint_2" type="revolute">
    <parent link="J1" />
    <child link="J2" />
    <origin rpy="0.000000 0.000000 0.000000" xyz="0.000000 0.000000 0.163500" />
    <axis xyz="-0.000000 1.000000 -0.000000" />
    <limit effort="1" lower="-2.094395" upper="2.094395" velocity="2.61799387799149" />
    <dynamics damping="0" friction="0" />
  </joint>
  <transmission name="trans_2">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="joint_2">
      <hardwareInterface>hardware_interface/PositionJointInterface</hardwareInterface>
    </joint>
    <actuator name="motor_2">
      <hardwareInterface>hardware_interface/PositionJointInterface</hardwareInterface>
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
  <link name="J3">
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0" />
      <geometry>
        <mesh filename="package://denso_robot_descriptions/vs060_description/J3.dae" scale="1 1 1" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.0 0.0 5.9604645663569045e-09" rpy="0.0 0.0 0.0" />
      <geometry>
        <mesh filename="g1_link3_geom0.obj" />
      </geometry>
    </collision>
    <inertial>
      <mass value="1" />
      <origin rpy="0.000000 0.000000 0.000000" xyz="0.000000 0.000000 0.000000" />
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1" />
    </inertial>
  </link>
  <joint name="joint_3" type="revolute">
    <parent link="J2" />
    <child link="J3" />
    <origin rpy="0.000000 0.000000 0.000000" xyz="0.000000 0.000000 0.305000" />
    <axis xyz="-0.000000 1.000000 -0.000000" />
    <limit effort="1" lower="-2.181662" upper="2.70526" velocity="2.85832571599111" />
    <dynamics damping="0" friction="0" />
  </joint>
  <transmission name="trans_3">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="joint_3">
      <hardwareInterface>hardware_interface/PositionJointInterface</hardwareInterface>
    </joint>
    <actuator name="motor_3">
      <hardwareInterface>hardware_interface/PositionJointInterface</hardwareInterface>
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
  <link name="J4">
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0" />
      <geometry>
        <mesh filename="package://denso_robot_descriptions/vs060_description/J4.dae" scale="1 1 1" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="2.6077030135934764e-09 0.0 0.0005000125169755121" rpy="0.0 0.0 0.0" />
      <geometry>
        <mesh filename="g1_link4_geom0.obj" />
      </geometry>
    </collision>
    <collision>
      <origin xyz="2.6077030135934764e-09 0.0 0.0005000125169755121" rpy="0.0 0.0 0.0" />
      <geometry>
        <mesh filename="g1_link4_geom1.obj" />
      </geometry>
    </collision>
    <collision>
      <origin xyz="2.6077030135934764e-09 0.0 0.0005000125169755121" rpy="0.0 0.0 0.0" />
      <geometry>
        <mesh filename="g1_link4_geom2.obj" />
      </geometry>
    </collision>
    <inertial>
      <mass value="1" />
      <origin rpy="0.000000 0.000000 0.000000" xyz="0.000000 0.000000 0.000000" />
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1" />
    </inertial>
  </link>
  <joint name="joint_4" type="revolute">
    <parent link="J3" />
    <child link="J4" />
    <origin rpy="0.000000 0.000000 0.000000" xyz="-0.010000 0.000000 0.164500" />
    <axis xyz="-0.000000 -0.000000 1.000000" />
    <limit effort="1" lower="-4.712389" upper="4.712389" velocity="3.92699081698724" />
    <dynamics damping="0" friction="0" />
  </joint>
  <transmission name="trans_4">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="joint_4">
      <hardwareInterface>hardware_interface/PositionJointInterface</hardwareInterface>
    </joint>
    <actuator name="motor_4">
      <hardwareInterface>hardware_interface/PositionJointInterface</hardwareInterface>
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
  <link name="J5">
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0" />
      <geometry>
        <mesh filename="package://denso_robot_descriptions/vs060_description/J5.dae" scale="1 1 1" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="2.6077030135934764e-09 0.0 1.788139347702611e-08" rpy="0.0 0.0 0.0" />
      <geometry>
        <mesh filename="g1_link5_geom0.obj" />
      </geometry>
    </collision>
    <inertial>
      <mass value="1" />
      <origin rpy="0.000000 0.000000 0.000000" xyz="0.000000 0.000000 0.000000" />
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1" />
    </inertial>
  </link>
  <joint name="joint_5" type="revolute">
    <parent link="J4" />
    <child link="J5" />
    <origin rpy="0.000000 0.000000 0.000000" xyz="0.000000 0.000000 0.135500" />
    <axis xyz="-0.000000 1.000000 -0.000000" />
    <limit effort="1" lower="-2.094395" upper="2.094395" velocity="3.02168853397778" />
    <dynamics damping="0" friction="0" />
  </joint>
  <transmission name="trans_5">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="joint_5">
      <hardwareInterface>hardware_interface/PositionJointInterface</hardwareInterface>
    </joint>
    <actuator name="motor_5">
      <hardwareInterface>hardware_interface/PositionJointInterface</hardwareInterface>
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
  <link name="J6">
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0" />
      <geometry>
        <mesh filename="package://denso_robot_descriptions/vs060_description/J6.dae" scale="1 1 1" />
      </geometry>
    </visual>
    <collision>
      <origin xyz="2.6077030135934764e-09 0.0 1.8179416638730572e-08" rpy="0.0 0.0 0.0" />
      <geometry>
        <mesh filename="g1_link6_geom0.obj" />
      </geometry>
    </collision>
    <inertial>
      <mass value="1" />
      <origin rpy="0.000000 0.000000 0.000000" xyz="0.000000 0.000000 0.000000" />
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1" />
    </inertial>
  </link>
  <joint name="joint_6" type="revolute">
    <parent link="J5" />
    <child link="J6" />
    <origin rpy="0.000000 0.000000 0.000000" xyz="0.000000 0.000000 0.070000" />
    <axis xyz="-0.000000 -0.000000 1.000000" />
    <limit effort="1" lower="-6.283185" upper="6.283185" velocity="6.28318530717959" />
    <dynamics damping="0" friction="0" />
  </joint>
  <transmission name="trans_6">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="joint_6">
      <hardwareInterface>hardware_interface/PositionJointInterface</hardwareInterface>
    </joint>
    <actuator name="motor_6">
      <hardwareInterface>hardware_interface/PositionJointInterface</hardwareInterface>
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
</robot>
