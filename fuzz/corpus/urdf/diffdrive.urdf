<?xml version="1.0"?>
<!-- Differential drive: two driven wheels (r = 0.08 m, track 0.4 m) and a passive swivel castor with 0.03 m trail. Chassis origin at axle height. -->
<robot name="diffdrive">
  <link name="base_link">
    <inertial><origin xyz="0 0 0"/><mass value="8.0"/><inertia ixx="0.0666667" ixy="0" ixz="0" iyy="0.113333" iyz="0" izz="0.166667"/></inertial>
    <visual><geometry><box size="0.4 0.3 0.1"/></geometry></visual>
    <collision><geometry><box size="0.4 0.3 0.1"/></geometry></collision>
  </link>
  <link name="left_wheel">
    <inertial><origin xyz="0 0 0"/><mass value="0.5"/><inertia ixx="0.0008375" ixy="0" ixz="0" iyy="0.0016" iyz="0" izz="0.0008375"/></inertial>
    <visual><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.08" length="0.03"/></geometry></visual>
    <collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.08" length="0.03"/></geometry></collision>
  </link>
  <joint name="left_wheel_joint" type="continuous">
    <origin xyz="0 0.2 0" rpy="0 0 0"/>
    <parent link="base_link"/><child link="left_wheel"/>
    <axis xyz="0 1 0"/>
    <limit effort="20" velocity="20"/>
  </joint>
  <link name="right_wheel">
    <inertial><origin xyz="0 0 0"/><mass value="0.5"/><inertia ixx="0.0008375" ixy="0" ixz="0" iyy="0.0016" iyz="0" izz="0.0008375"/></inertial>
    <visual><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.08" length="0.03"/></geometry></visual>
    <collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.08" length="0.03"/></geometry></collision>
  </link>
  <joint name="right_wheel_joint" type="continuous">
    <origin xyz="0 -0.2 0" rpy="0 0 0"/>
    <parent link="base_link"/><child link="right_wheel"/>
    <axis xyz="0 1 0"/>
    <limit effort="20" velocity="20"/>
  </joint>
  <link name="caster_fork">
    <inertial><origin xyz="0 0 0"/><mass value="0.1"/><inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0004"/></inertial>
  </link>
  <joint name="caster_swivel" type="continuous">
    <origin xyz="-0.25 0 -0.02" rpy="0 0 0"/>
    <parent link="base_link"/><child link="caster_fork"/>
    <axis xyz="0 0 1"/>
    <limit effort="20" velocity="20"/>
  </joint>
  <link name="caster_wheel">
    <inertial><origin xyz="0 0 0"/><mass value="0.05"/><inertia ixx="1.29167e-05" ixy="0" ixz="0" iyy="2.25e-05" iyz="0" izz="1.29167e-05"/></inertial>
    <visual><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.03" length="0.02"/></geometry></visual>
    <collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.03" length="0.02"/></geometry></collision>
  </link>
  <joint name="caster_wheel_joint" type="continuous">
    <origin xyz="-0.03 0 -0.03" rpy="0 0 0"/>
    <parent link="caster_fork"/><child link="caster_wheel"/>
    <axis xyz="0 1 0"/>
    <limit effort="20" velocity="20"/>
  </joint>
  <transmission name="left_wheel_joint_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="left_wheel_joint"><hardwareInterface>hardware_interface/VelocityJointInterface</hardwareInterface></joint>
    <actuator name="left_wheel_joint_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <transmission name="right_wheel_joint_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="right_wheel_joint"><hardwareInterface>hardware_interface/VelocityJointInterface</hardwareInterface></joint>
    <actuator name="right_wheel_joint_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
</robot>
