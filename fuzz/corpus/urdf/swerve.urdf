<?xml version="1.0"?>
<!-- Four-wheel independently steered (swerve) base: centred steering modules at (+-0.25, +-0.25) m, wheels r = 0.05 m 0.05 m below the module. All joints actuated. -->
<robot name="swerve">
  <link name="base_link">
    <inertial><origin xyz="0 0 0"/><mass value="25.0"/><inertia ixx="0.78" ixy="0" ixz="0" iyy="0.78" iyz="0" izz="1.5"/></inertial>
    <visual><geometry><box size="0.6 0.6 0.12"/></geometry></visual>
    <collision><geometry><box size="0.6 0.6 0.12"/></geometry></collision>
  </link>
  <link name="module_fl">
    <inertial><origin xyz="0 0 0"/><mass value="0.8"/><inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0004"/></inertial>
  </link>
  <joint name="steer_fl" type="continuous">
    <origin xyz="0.25 0.25 0" rpy="0 0 0"/>
    <parent link="base_link"/><child link="module_fl"/>
    <axis xyz="0 0 1"/>
    <limit effort="20" velocity="20"/>
  </joint>
  <link name="wheel_fl_link">
    <inertial><origin xyz="0 0 0"/><mass value="0.6"/><inertia ixx="0.000455" ixy="0" ixz="0" iyy="0.00075" iyz="0" izz="0.000455"/></inertial>
    <visual><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.05" length="0.04"/></geometry></visual>
    <collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.05" length="0.04"/></geometry></collision>
  </link>
  <joint name="wheel_fl" type="continuous">
    <origin xyz="0 0 -0.05" rpy="0 0 0"/>
    <parent link="module_fl"/><child link="wheel_fl_link"/>
    <axis xyz="0 1 0"/>
    <limit effort="20" velocity="20"/>
  </joint>
  <link name="module_fr">
    <inertial><origin xyz="0 0 0"/><mass value="0.8"/><inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0004"/></inertial>
  </link>
  <joint name="steer_fr" type="continuous">
    <origin xyz="0.25 -0.25 0" rpy="0 0 0"/>
    <parent link="base_link"/><child link="module_fr"/>
    <axis xyz="0 0 1"/>
    <limit effort="20" velocity="20"/>
  </joint>
  <link name="wheel_fr_link">
    <inertial><origin xyz="0 0 0"/><mass value="0.6"/><inertia ixx="0.000455" ixy="0" ixz="0" iyy="0.00075" iyz="0" izz="0.000455"/></inertial>
    <visual><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.05" length="0.04"/></geometry></visual>
    <collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.05" length="0.04"/></geometry></collision>
  </link>
  <joint name="wheel_fr" type="continuous">
    <origin xyz="0 0 -0.05" rpy="0 0 0"/>
    <parent link="module_fr"/><child link="wheel_fr_link"/>
    <axis xyz="0 1 0"/>
    <limit effort="20" velocity="20"/>
  </joint>
  <link name="module_bl">
    <inertial><origin xyz="0 0 0"/><mass value="0.8"/><inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0004"/></inertial>
  </link>
  <joint name="steer_bl" type="continuous">
    <origin xyz="-0.25 0.25 0" rpy="0 0 0"/>
    <parent link="base_link"/><child link="module_bl"/>
    <axis xyz="0 0 1"/>
    <limit effort="20" velocity="20"/>
  </joint>
  <link name="wheel_bl_link">
    <inertial><origin xyz="0 0 0"/><mass value="0.6"/><inertia ixx="0.000455" ixy="0" ixz="0" iyy="0.00075" iyz="0" izz="0.000455"/></inertial>
    <visual><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.05" length="0.04"/></geometry></visual>
    <collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.05" length="0.04"/></geometry></collision>
  </link>
  <joint name="wheel_bl" type="continuous">
    <origin xyz="0 0 -0.05" rpy="0 0 0"/>
    <parent link="module_bl"/><child link="wheel_bl_link"/>
    <axis xyz="0 1 0"/>
    <limit effort="20" velocity="20"/>
  </joint>
  <link name="module_br">
    <inertial><origin xyz="0 0 0"/><mass value="0.8"/><inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0004"/></inertial>
  </link>
  <joint name="steer_br" type="continuous">
    <origin xyz="-0.25 -0.25 0" rpy="0 0 0"/>
    <parent link="base_link"/><child link="module_br"/>
    <axis xyz="0 0 1"/>
    <limit effort="20" velocity="20"/>
  </joint>
  <link name="wheel_br_link">
    <inertial><origin xyz="0 0 0"/><mass value="0.6"/><inertia ixx="0.000455" ixy="0" ixz="0" iyy="0.00075" iyz="0" izz="0.000455"/></inertial>
    <visual><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.05" length="0.04"/></geometry></visual>
    <collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.05" length="0.04"/></geometry></collision>
  </link>
  <joint name="wheel_br" type="continuous">
    <origin xyz="0 0 -0.05" rpy="0 0 0"/>
    <parent link="module_br"/><child link="wheel_br_link"/>
    <axis xyz="0 1 0"/>
    <limit effort="20" velocity="20"/>
  </joint>
</robot>
