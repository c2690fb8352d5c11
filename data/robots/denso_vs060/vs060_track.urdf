<!-- The Denso VS060 (vs060.urdf, DENSO WAVE's description) on a 2 m linear track: the same links and joints,
     mesh paths relative to this file, the arm's base bolted on the carriage of a prismatic joint. -->
<robot name="vs060_track">
	<gazebo>
		<plugin filename="libgazebo_ros_control.so" name="gazebo_ros_control">
			<robotNamespace>/vs060</robotNamespace>
		</plugin>
	</gazebo>
	<link name="world" />
	<joint name="track_mount" type="fixed">
		<parent link="world" />
		<child link="track_rail" />
	</joint>
	<!-- a 2 m linear track along y: a rail on the floor (top at z = 0.1 m) and a carriage riding on it -->
	<link name="track_rail">
		<visual>
			<origin rpy="0 0 0" xyz="0 0 0.05" />
			<geometry><box size="0.3 2.4 0.1" /></geometry>
		</visual>
		<collision>
			<origin rpy="0 0 0" xyz="0 0 0.05" />
			<geometry><box size="0.3 2.4 0.1" /></geometry>
		</collision>
	</link>
	<joint name="track" type="prismatic">
		<parent link="track_rail" />
		<child link="track_carriage" />
		<origin rpy="0 0 0" xyz="0 0 0.1" />
		<axis xyz="0 1 0" />
		<limit effort="1" lower="-1.0" upper="1.0" velocity="1.0" />
	</joint>
	<link name="track_carriage">
		<visual>
			<origin rpy="0 0 0" xyz="0 0 0.025" />
			<geometry><box size="0.3 0.3 0.05" /></geometry>
		</visual>
		<collision>
			<origin rpy="0 0 0" xyz="0 0 0.025" />
			<geometry><box size="0.3 0.3 0.05" /></geometry>
		</collision>
	</link>
	<joint name="carriage_mount" type="fixed">
		<parent link="track_carriage" />
		<child link="base_link" />
		<origin rpy="0 0 0" xyz="0 0 0.05" />
	</joint>
	<link name="base_link">
		<visual>
			<origin rpy="0 0 0" xyz="0 0 0" />
			<geometry>
				<mesh filename="base_link.dae" scale="1 1 1" />
			</geometry>
		</visual>
		<collision>
			<origin rpy="0 0 0" xyz="0 0 0" />
			<geometry>
				<mesh filename="base_link.dae" scale="1 1 1" />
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
				<mesh filename="J1.dae" scale="1 1 1" />
			</geometry>
		</visual>
		<collision>
			<origin rpy="0 0 0" xyz="0 0 0" />
			<geometry>
				<mesh filename="J1.dae" scale="1 1 1" />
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
				<mesh filename="J2.dae" scale="1 1 1" />
			</geometry>
		</visual>
		<collision>
			<origin rpy="0 0 0" xyz="0 0 0" />
			<geometry>
				<mesh filename="J2.dae" scale="1 1 1" />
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
				<mesh filename="J3.dae" scale="1 1 1" />
			</geometry>
		</visual>
		<collision>
			<origin rpy="0 0 0" xyz="0 0 0" />
			<geometry>
				<mesh filename="J3.dae" scale="1 1 1" />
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
				<mesh filename="J4.dae" scale="1 1 1" />
			</geometry>
		</visual>
		<collision>
			<origin rpy="0 0 0" xyz="0 0 0" />
			<geometry>
				<mesh filename="J4.dae" scale="1 1 1" />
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
				<mesh filename="J5.dae" scale="1 1 1" />
			</geometry>
		</visual>
		<collision>
			<origin rpy="0 0 0" xyz="0 0 0" />
			<geometry>
				<mesh filename="J5.dae" scale="1 1 1" />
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
				<mesh filename="J6.dae" scale="1 1 1" />
			</geometry>
		</visual>
		<collision>
			<origin rpy="0 0 0" xyz="0 0 0" />
			<geometry>
				<mesh filename="J6.dae" scale="1 1 1" />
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