<?xml version="1.0"?>
<!-- Car-like tricycle: a centred steered and driven front wheel, two passive fixed rear wheels (r = 0.1 m, wheelbase 0.7 m, track 0.5 m). -->
<robot name="tricycle">
  <link name="base_link">
    <inertial><origin xyz="0 0 0"/><mass value="20.0"/><inertia ixx="0.454167" ixy="0" ixz="0" iyy="1.3875" iyz="0" izz="1.76667"/></inertial>
    <visual><geometry><box size="0.9 0.5 0.15"/></geometry></visual>
    <collision><geometry><box size="0.9 0.5 0.15"/></geometry></collision>
  </link>
  <link name="rear_left_wheel">
    <inertial><origin xyz="0 0 0"/><mass value="1.0"/><inertia ixx="0.00263333" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.00263333"/></inertial>
    <visual><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.04"/></geometry></visual>
    <collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.04"/></geometry></collision>
  </link>
  <joint name="rear_left_wheel_joint" type="continuous">
    <origin xyz="-0.3 0.25 0" rpy="0 0 0"/>
    <parent link="base_link"/><child link="rear_left_wheel"/>
    <axis xyz="0 1 0"/>
    <limit effort="20" velocity="20"/>
  </joint>
  <link name="rear_right_wheel">
    <inertial><origin xyz="0 0 0"/><mass value="1.0"/><inertia ixx="0.00263333" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.00263333"/></inertial>
    <visual><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.04"/></geometry></visual>
    <collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.04"/></geometry></collision>
  </link>
  <joint name="rear_right_wheel_joint" type="continuous">
    <origin xyz="-0.3 -0.25 0" rpy="0 0 0"/>
    <parent link="base_link"/><child link="rear_right_wheel"/>
    <axis xyz="0 1 0"/>
    <limit effort="20" velocity="20"/>
  </joint>
  <link name="front_fork">
    <inertial><origin xyz="0 0 0"/><mass value="0.5"/><inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0004"/></inertial>
  </link>
  <joint name="front_steer" type="revolute">
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <parent link="base_link"/><child link="front_fork"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.2" upper="1.2" effort="20" velocity="2.0"/>
  </joint>
  <link name="front_wheel">
    <inertial><origin xyz="0 0 0"/><mass value="1.0"/><inertia ixx="0.00263333" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.00263333"/></inertial>
    <visual><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.04"/></geometry></visual>
    <collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.1" length="0.04"/></geometry></collision>
  </link>
  <joint name="front_wheel_joint" type="continuous">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="front_fork"/><child link="front_wheel"/>
    <axis xyz="0 1 0"/>
    <limit effort="20" velocity="20"/>
  </joint>
  <transmission name="front_steer_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="front_steer"><hardwareInterface>hardware_interface/VelocityJointInterface</hardwareInterface></joint>
    <actuator name="front_steer_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="front_wheel_joint_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="front_wheel_joint"><hardwareInterface>hardware_interface/VelocityJointInterface</hardwareInterface></joint>
    <actuator name="front_wheel_joint_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
</robot>
