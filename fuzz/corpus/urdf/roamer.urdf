<?xml version="1.0"?>
<!-- ROAMeR (Fu and Krovi): the same robot as roamer.yaml, written as plain URDF.
     Legs are mounted at theta0 = 0, 2pi/3, 4pi/3 about the chassis centre at l0 = 0.2 m;
     hip (posture) joint, caster steering joint l1 = 0.3 m further out, wheel centre
     l2 = 0.05 m behind the steering axis and h = 0.1 m below the hip plane, r = 0.05 m. -->
<robot name="roamer">
  <link name="chassis">
    <inertial><origin xyz="0 0 0"/><mass value="7.0"/><inertia ixx="0.110833" ixy="0" ixz="0" iyy="0.110833" iyz="0" izz="0.21875"/></inertial>
    <visual><geometry><cylinder radius="0.25" length="0.05"/></geometry></visual>
    <collision><geometry><cylinder radius="0.25" length="0.05"/></geometry></collision>
  </link>
  <link name="mount_1"/>
  <joint name="mount_1" type="fixed">
    <origin xyz="0.2 0.0 0" rpy="0 0 0.0"/>
    <parent link="chassis"/><child link="mount_1"/>
  </joint>
  <link name="leg_1">
    <inertial><origin xyz="0.15 0 0"/><mass value="0.237"/><inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.0017775" iyz="0" izz="0.0017775"/></inertial>
    <visual><origin xyz="0.15 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.01" length="0.3"/></geometry></visual>
  </link>
  <joint name="hip_1" type="revolute">
    <origin xyz="0 0 0"/>
    <parent link="mount_1"/><child link="leg_1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.2" upper="2.2" effort="10" velocity="3.0"/>
  </joint>
  <link name="caster_1"/>
  <joint name="steer_1" type="continuous">
    <origin xyz="0.3 0 0"/>
    <parent link="leg_1"/><child link="caster_1"/>
    <axis xyz="0 0 1"/>
    <limit effort="10" velocity="30.0"/>
  </joint>
  <link name="wheel_1">
    <inertial><origin xyz="0 0 0"/><mass value="0.206"/><inertia ixx="0.0001356" ixy="0" ixz="0" iyy="0.0001356" iyz="0" izz="0.0002575"/></inertial>
    <visual><geometry><cylinder radius="0.05" length="0.02"/></geometry></visual>
    <collision><geometry><cylinder radius="0.05" length="0.02"/></geometry></collision>
  </link>
  <joint name="wheel_1" type="continuous">
    <origin xyz="0.05 0 -0.1" rpy="1.5707963267948966 0 0"/>
    <parent link="caster_1"/><child link="wheel_1"/>
    <axis xyz="0 0 1"/>
    <limit effort="10" velocity="60.0"/>
  </joint>
  <link name="mount_2"/>
  <joint name="mount_2" type="fixed">
    <origin xyz="-0.09999999999999996 0.17320508075688776 0" rpy="0 0 2.0943951023931953"/>
    <parent link="chassis"/><child link="mount_2"/>
  </joint>
  <link name="leg_2">
    <inertial><origin xyz="0.15 0 0"/><mass value="0.237"/><inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.0017775" iyz="0" izz="0.0017775"/></inertial>
    <visual><origin xyz="0.15 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.01" length="0.3"/></geometry></visual>
  </link>
  <joint name="hip_2" type="revolute">
    <origin xyz="0 0 0"/>
    <parent link="mount_2"/><child link="leg_2"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.2" upper="2.2" effort="10" velocity="3.0"/>
  </joint>
  <link name="caster_2"/>
  <joint name="steer_2" type="continuous">
    <origin xyz="0.3 0 0"/>
    <parent link="leg_2"/><child link="caster_2"/>
    <axis xyz="0 0 1"/>
    <limit effort="10" velocity="30.0"/>
  </joint>
  <link name="wheel_2">
    <inertial><origin xyz="0 0 0"/><mass value="0.206"/><inertia ixx="0.0001356" ixy="0" ixz="0" iyy="0.0001356" iyz="0" izz="0.0002575"/></inertial>
    <visual><geometry><cylinder radius="0.05" length="0.02"/></geometry></visual>
    <collision><geometry><cylinder radius="0.05" length="0.02"/></geometry></collision>
  </link>
  <joint name="wheel_2" type="continuous">
    <origin xyz="0.05 0 -0.1" rpy="1.5707963267948966 0 0"/>
    <parent link="caster_2"/><child link="wheel_2"/>
    <axis xyz="0 0 1"/>
    <limit effort="10" velocity="60.0"/>
  </joint>
  <link name="mount_3"/>
  <joint name="mount_3" type="fixed">
    <origin xyz="-0.10000000000000009 -0.17320508075688767 0" rpy="0 0 4.1887902047863905"/>
    <parent link="chassis"/><child link="mount_3"/>
  </joint>
  <link name="leg_3">
    <inertial><origin xyz="0.15 0 0"/><mass value="0.237"/><inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.0017775" iyz="0" izz="0.0017775"/></inertial>
    <visual><origin xyz="0.15 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.01" length="0.3"/></geometry></visual>
  </link>
  <joint name="hip_3" type="revolute">
    <origin xyz="0 0 0"/>
    <parent link="mount_3"/><child link="leg_3"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.2" upper="2.2" effort="10" velocity="3.0"/>
  </joint>
  <link name="caster_3"/>
  <joint name="steer_3" type="continuous">
    <origin xyz="0.3 0 0"/>
    <parent link="leg_3"/><child link="caster_3"/>
    <axis xyz="0 0 1"/>
    <limit effort="10" velocity="30.0"/>
  </joint>
  <link name="wheel_3">
    <inertial><origin xyz="0 0 0"/><mass value="0.206"/><inertia ixx="0.0001356" ixy="0" ixz="0" iyy="0.0001356" iyz="0" izz="0.0002575"/></inertial>
    <visual><geometry><cylinder radius="0.05" length="0.02"/></geometry></visual>
    <collision><geometry><cylinder radius="0.05" length="0.02"/></geometry></collision>
  </link>
  <joint name="wheel_3" type="continuous">
    <origin xyz="0.05 0 -0.1" rpy="1.5707963267948966 0 0"/>
    <parent link="caster_3"/><child link="wheel_3"/>
    <axis xyz="0 0 1"/>
    <limit effort="10" velocity="60.0"/>
  </joint>
</robot>
