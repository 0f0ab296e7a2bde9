<?xml version="1.0"?>
<!-- Six-wheel rocker-bogie rover: passive rocker and bogie joints (axis y), steered front and back corners, wheels r = 0.1 m. Spatial: contact angles matter. -->
<robot name="rocker_bogie">
  <link name="base_link">
    <inertial><origin xyz="0 0 0"/><mass value="15.0"/><inertia ixx="0.228125" ixy="0" ixz="0" iyy="0.478125" iyz="0" izz="0.65"/></inertial>
    <visual><geometry><box size="0.6 0.4 0.15"/></geometry></visual>
    <collision><geometry><box size="0.6 0.4 0.15"/></geometry></collision>
  </link>
  <link name="rocker_left_link">
    <inertial><origin xyz="0 0 0"/><mass value="1.2"/><inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0004"/></inertial>
  </link>
  <joint name="rocker_left" type="continuous">
    <origin xyz="0.05 0.25 0" rpy="0 0 0"/>
    <parent link="base_link"/><child link="rocker_left_link"/>
    <axis xyz="0 1 0"/>
    <limit effort="20" velocity="20"/>
  </joint>
  <link name="corner_fl">
    <inertial><origin xyz="0 0 0"/><mass value="0.4"/><inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0004"/></inertial>
  </link>
  <joint name="steer_fl" type="revolute">
    <origin xyz="0.3 0.05 -0.15" rpy="0 0 0"/>
    <parent link="rocker_left_link"/><child link="corner_fl"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.0" upper="1.0" effort="20" velocity="2.0"/>
  </joint>
  <link name="wheel_fl_link">
    <inertial><origin xyz="0 0 0"/><mass value="0.8"/><inertia ixx="0.00242667" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.00242667"/></inertial>
    <visual><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.08"/></geometry></visual>
    <collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.08"/></geometry></collision>
  </link>
  <joint name="wheel_fl" type="continuous">
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
    <parent link="corner_fl"/><child link="wheel_fl_link"/>
    <axis xyz="0 1 0"/>
    <limit effort="20" velocity="20"/>
  </joint>
  <link name="bogie_left_link">
    <inertial><origin xyz="0 0 0"/><mass value="0.8"/><inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0004"/></inertial>
  </link>
  <joint name="bogie_left" type="continuous">
    <origin xyz="-0.15 0.05 -0.1" rpy="0 0 0"/>
    <parent link="rocker_left_link"/><child link="bogie_left_link"/>
    <axis xyz="0 1 0"/>
    <limit effort="20" velocity="20"/>
  </joint>
  <link name="wheel_ml_link">
    <inertial><origin xyz="0 0 0"/><mass value="0.8"/><inertia ixx="0.00242667" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.00242667"/></inertial>
    <visual><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.08"/></geometry></visual>
    <collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.08"/></geometry></collision>
  </link>
  <joint name="wheel_ml" type="continuous">
    <origin xyz="0.12 0 -0.15" rpy="0 0 0"/>
    <parent link="bogie_left_link"/><child link="wheel_ml_link"/>
    <axis xyz="0 1 0"/>
    <limit effort="20" velocity="20"/>
  </joint>
  <link name="corner_bl">
    <inertial><origin xyz="0 0 0"/><mass value="0.4"/><inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0004"/></inertial>
  </link>
  <joint name="steer_bl" type="revolute">
    <origin xyz="-0.2 0 -0.05" rpy="0 0 0"/>
    <parent link="bogie_left_link"/><child link="corner_bl"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.0" upper="1.0" effort="20" velocity="2.0"/>
  </joint>
  <link name="wheel_bl_link">
    <inertial><origin xyz="0 0 0"/><mass value="0.8"/><inertia ixx="0.00242667" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.00242667"/></inertial>
    <visual><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.08"/></geometry></visual>
    <collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.08"/></geometry></collision>
  </link>
  <joint name="wheel_bl" type="continuous">
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
    <parent link="corner_bl"/><child link="wheel_bl_link"/>
    <axis xyz="0 1 0"/>
    <limit effort="20" velocity="20"/>
  </joint>
  <link name="rocker_right_link">
    <inertial><origin xyz="0 0 0"/><mass value="1.2"/><inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0004"/></inertial>
  </link>
  <joint name="rocker_right" type="continuous">
    <origin xyz="0.05 -0.25 0" rpy="0 0 0"/>
    <parent link="base_link"/><child link="rocker_right_link"/>
    <axis xyz="0 1 0"/>
    <limit effort="20" velocity="20"/>
  </joint>
  <link name="corner_fr">
    <inertial><origin xyz="0 0 0"/><mass value="0.4"/><inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0004"/></inertial>
  </link>
  <joint name="steer_fr" type="revolute">
    <origin xyz="0.3 -0.05 -0.15" rpy="0 0 0"/>
    <parent link="rocker_right_link"/><child link="corner_fr"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.0" upper="1.0" effort="20" velocity="2.0"/>
  </joint>
  <link name="wheel_fr_link">
    <inertial><origin xyz="0 0 0"/><mass value="0.8"/><inertia ixx="0.00242667" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.00242667"/></inertial>
    <visual><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.08"/></geometry></visual>
    <collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.08"/></geometry></collision>
  </link>
  <joint name="wheel_fr" type="continuous">
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
    <parent link="corner_fr"/><child link="wheel_fr_link"/>
    <axis xyz="0 1 0"/>
    <limit effort="20" velocity="20"/>
  </joint>
  <link name="bogie_right_link">
    <inertial><origin xyz="0 0 0"/><mass value="0.8"/><inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0004"/></inertial>
  </link>
  <joint name="bogie_right" type="continuous">
    <origin xyz="-0.15 -0.05 -0.1" rpy="0 0 0"/>
    <parent link="rocker_right_link"/><child link="bogie_right_link"/>
    <axis xyz="0 1 0"/>
    <limit effort="20" velocity="20"/>
  </joint>
  <link name="wheel_mr_link">
    <inertial><origin xyz="0 0 0"/><mass value="0.8"/><inertia ixx="0.00242667" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.00242667"/></inertial>
    <visual><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.08"/></geometry></visual>
    <collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.08"/></geometry></collision>
  </link>
  <joint name="wheel_mr" type="continuous">
    <origin xyz="0.12 0 -0.15" rpy="0 0 0"/>
    <parent link="bogie_right_link"/><child link="wheel_mr_link"/>
    <axis xyz="0 1 0"/>
    <limit effort="20" velocity="20"/>
  </joint>
  <link name="corner_br">
    <inertial><origin xyz="0 0 0"/><mass value="0.4"/><inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0004"/></inertial>
  </link>
  <joint name="steer_br" type="revolute">
    <origin xyz="-0.2 0 -0.05" rpy="0 0 0"/>
    <parent link="bogie_right_link"/><child link="corner_br"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.0" upper="1.0" effort="20" velocity="2.0"/>
  </joint>
  <link name="wheel_br_link">
    <inertial><origin xyz="0 0 0"/><mass value="0.8"/><inertia ixx="0.00242667" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.00242667"/></inertial>
    <visual><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.08"/></geometry></visual>
    <collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.08"/></geometry></collision>
  </link>
  <joint name="wheel_br" type="continuous">
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
    <parent link="corner_br"/><child link="wheel_br_link"/>
    <axis xyz="0 1 0"/>
    <limit effort="20" velocity="20"/>
  </joint>
  <transmission name="steer_fl_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="steer_fl"><hardwareInterface>hardware_interface/VelocityJointInterface</hardwareInterface></joint>
    <actuator name="steer_fl_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="wheel_fl_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="wheel_fl"><hardwareInterface>hardware_interface/VelocityJointInterface</hardwareInterface></joint>
    <actuator name="wheel_fl_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="wheel_ml_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="wheel_ml"><hardwareInterface>hardware_interface/VelocityJointInterface</hardwareInterface></joint>
    <actuator name="wheel_ml_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="steer_bl_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="steer_bl"><hardwareInterface>hardware_interface/VelocityJointInterface</hardwareInterface></joint>
    <actuator name="steer_bl_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="wheel_bl_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="wheel_bl"><hardwareInterface>hardware_interface/VelocityJointInterface</hardwareInterface></joint>
    <actuator name="wheel_bl_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="steer_fr_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="steer_fr"><hardwareInterface>hardware_interface/VelocityJointInterface</hardwareInterface></joint>
    <actuator name="steer_fr_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="wheel_fr_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="wheel_fr"><hardwareInterface>hardware_interface/VelocityJointInterface</hardwareInterface></joint>
    <actuator name="wheel_fr_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="wheel_mr_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="wheel_mr"><hardwareInterface>hardware_interface/VelocityJointInterface</hardwareInterface></joint>
    <actuator name="wheel_mr_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="steer_br_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="steer_br"><hardwareInterface>hardware_interface/VelocityJointInterface</hardwareInterface></joint>
    <actuator name="steer_br_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="wheel_br_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="wheel_br"><hardwareInterface>hardware_interface/VelocityJointInterface</hardwareInterface></joint>
    <actuator name="wheel_br_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
</robot>
