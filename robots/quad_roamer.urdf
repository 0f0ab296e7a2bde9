<?xml version="1.0"?>
<!-- A four-legged ROAMeR-like base: four legs mounted at 0, 90, 180 and 270 degrees about the
     chassis centre at l0 = 0.25 m, each a hip yaw joint (limited to +-1.2 rad, tighter than a
     circle needs when the hips are left to act as castors), a steering joint l1 = 0.3 m further
     out whose axis passes through the wheel contact (a centred steerable wheel), and a drive
     wheel of radius r = 0.05 m, h = 0.1 m below the hip plane. -->
<robot name="quad_roamer">
  <link name="chassis">
    <inertial><origin xyz="0 0 0"/><mass value="8.0"/><inertia ixx="0.168333" ixy="0" ixz="0" iyy="0.168333" iyz="0" izz="0.333333"/></inertial>
    <visual><geometry><box size="0.5 0.5 0.05"/></geometry></visual>
    <collision><geometry><box size="0.5 0.5 0.05"/></geometry></collision>
  </link>
  <link name="mount_f"/>
  <joint name="mount_f" type="fixed">
    <origin xyz="0.25 0 0" rpy="0 0 0.0"/>
    <parent link="chassis"/><child link="mount_f"/>
  </joint>
  <link name="leg_f">
    <inertial><origin xyz="0.15 0 0"/><mass value="0.237"/><inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.0017775" iyz="0" izz="0.0017775"/></inertial>
    <visual><origin xyz="0.15 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.01" length="0.3"/></geometry></visual>
  </link>
  <joint name="hip_f" type="revolute">
    <origin xyz="0 0 0"/>
    <parent link="mount_f"/><child link="leg_f"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.2" upper="1.2" effort="10" velocity="3.0"/>
  </joint>
  <link name="fork_f"/>
  <joint name="steer_f" type="continuous">
    <origin xyz="0.3 0 0"/>
    <parent link="leg_f"/><child link="fork_f"/>
    <axis xyz="0 0 1"/>
    <limit effort="10" velocity="30.0"/>
  </joint>
  <link name="wheel_f">
    <inertial><origin xyz="0 0 0"/><mass value="0.206"/><inertia ixx="0.0001356" ixy="0" ixz="0" iyy="0.0001356" iyz="0" izz="0.0002575"/></inertial>
    <visual><geometry><cylinder radius="0.05" length="0.02"/></geometry></visual>
    <collision><geometry><cylinder radius="0.05" length="0.02"/></geometry></collision>
  </link>
  <joint name="wheel_f" type="continuous">
    <origin xyz="0 0 -0.1" rpy="1.5707963267948966 0 0"/>
    <parent link="fork_f"/><child link="wheel_f"/>
    <axis xyz="0 0 1"/>
    <limit effort="10" velocity="60.0"/>
  </joint>
  <link name="mount_l"/>
  <joint name="mount_l" type="fixed">
    <origin xyz="0 0.25 0" rpy="0 0 1.5707963267948966"/>
    <parent link="chassis"/><child link="mount_l"/>
  </joint>
  <link name="leg_l">
    <inertial><origin xyz="0.15 0 0"/><mass value="0.237"/><inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.0017775" iyz="0" izz="0.0017775"/></inertial>
    <visual><origin xyz="0.15 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.01" length="0.3"/></geometry></visual>
  </link>
  <joint name="hip_l" type="revolute">
    <origin xyz="0 0 0"/>
    <parent link="mount_l"/><child link="leg_l"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.2" upper="1.2" effort="10" velocity="3.0"/>
  </joint>
  <link name="fork_l"/>
  <joint name="steer_l" type="continuous">
    <origin xyz="0.3 0 0"/>
    <parent link="leg_l"/><child link="fork_l"/>
    <axis xyz="0 0 1"/>
    <limit effort="10" velocity="30.0"/>
  </joint>
  <link name="wheel_l">
    <inertial><origin xyz="0 0 0"/><mass value="0.206"/><inertia ixx="0.0001356" ixy="0" ixz="0" iyy="0.0001356" iyz="0" izz="0.0002575"/></inertial>
    <visual><geometry><cylinder radius="0.05" length="0.02"/></geometry></visual>
    <collision><geometry><cylinder radius="0.05" length="0.02"/></geometry></collision>
  </link>
  <joint name="wheel_l" type="continuous">
    <origin xyz="0 0 -0.1" rpy="1.5707963267948966 0 0"/>
    <parent link="fork_l"/><child link="wheel_l"/>
    <axis xyz="0 0 1"/>
    <limit effort="10" velocity="60.0"/>
  </joint>
  <link name="mount_b"/>
  <joint name="mount_b" type="fixed">
    <origin xyz="-0.25 0 0" rpy="0 0 3.141592653589793"/>
    <parent link="chassis"/><child link="mount_b"/>
  </joint>
  <link name="leg_b">
    <inertial><origin xyz="0.15 0 0"/><mass value="0.237"/><inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.0017775" iyz="0" izz="0.0017775"/></inertial>
    <visual><origin xyz="0.15 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.01" length="0.3"/></geometry></visual>
  </link>
  <joint name="hip_b" type="revolute">
    <origin xyz="0 0 0"/>
    <parent link="mount_b"/><child link="leg_b"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.2" upper="1.2" effort="10" velocity="3.0"/>
  </joint>
  <link name="fork_b"/>
  <joint name="steer_b" type="continuous">
    <origin xyz="0.3 0 0"/>
    <parent link="leg_b"/><child link="fork_b"/>
    <axis xyz="0 0 1"/>
    <limit effort="10" velocity="30.0"/>
  </joint>
  <link name="wheel_b">
    <inertial><origin xyz="0 0 0"/><mass value="0.206"/><inertia ixx="0.0001356" ixy="0" ixz="0" iyy="0.0001356" iyz="0" izz="0.0002575"/></inertial>
    <visual><geometry><cylinder radius="0.05" length="0.02"/></geometry></visual>
    <collision><geometry><cylinder radius="0.05" length="0.02"/></geometry></collision>
  </link>
  <joint name="wheel_b" type="continuous">
    <origin xyz="0 0 -0.1" rpy="1.5707963267948966 0 0"/>
    <parent link="fork_b"/><child link="wheel_b"/>
    <axis xyz="0 0 1"/>
    <limit effort="10" velocity="60.0"/>
  </joint>
  <link name="mount_r"/>
  <joint name="mount_r" type="fixed">
    <origin xyz="0 -0.25 0" rpy="0 0 4.71238898038469"/>
    <parent link="chassis"/><child link="mount_r"/>
  </joint>
  <link name="leg_r">
    <inertial><origin xyz="0.15 0 0"/><mass value="0.237"/><inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.0017775" iyz="0" izz="0.0017775"/></inertial>
    <visual><origin xyz="0.15 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.01" length="0.3"/></geometry></visual>
  </link>
  <joint name="hip_r" type="revolute">
    <origin xyz="0 0 0"/>
    <parent link="mount_r"/><child link="leg_r"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.2" upper="1.2" effort="10" velocity="3.0"/>
  </joint>
  <link name="fork_r"/>
  <joint name="steer_r" type="continuous">
    <origin xyz="0.3 0 0"/>
    <parent link="leg_r"/><child link="fork_r"/>
    <axis xyz="0 0 1"/>
    <limit effort="10" velocity="30.0"/>
  </joint>
  <link name="wheel_r">
    <inertial><origin xyz="0 0 0"/><mass value="0.206"/><inertia ixx="0.0001356" ixy="0" ixz="0" iyy="0.0001356" iyz="0" izz="0.0002575"/></inertial>
    <visual><geometry><cylinder radius="0.05" length="0.02"/></geometry></visual>
    <collision><geometry><cylinder radius="0.05" length="0.02"/></geometry></collision>
  </link>
  <joint name="wheel_r" type="continuous">
    <origin xyz="0 0 -0.1" rpy="1.5707963267948966 0 0"/>
    <parent link="fork_r"/><child link="wheel_r"/>
    <axis xyz="0 0 1"/>
    <limit effort="10" velocity="60.0"/>
  </joint>
</robot>
